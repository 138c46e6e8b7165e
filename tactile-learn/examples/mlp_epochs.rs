//! Development tool: MLP training at fixed work, for CPU-time measurements that a loaded
//! machine does not distort (`perf stat -e task-clock` counts this process only).
//!
//! `cargo run --release -p tactile-learn --example mlp_epochs -- [D] [HIDDEN] [EPOCHS] [FITS]`
//! (defaults 40 100 300 10: the peers' synthetic table, 360 training rows). Prints the
//! wall time per epoch and a checksum of the fitted scores (to compare two builds' numbers).

use ndarray::Axis;
use std::time::Instant;
use tactile_core::{Classifier, ParamGuard};
use tactile_learn::mlp::MlpParams;
use tactile_learn::preprocessing::StandardScaler;
use tactile_learn::synthetic::make_synthetic;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let arg = |i: usize, default: usize| args.get(i).copied().unwrap_or(default);
    let (d, hidden, epochs, fits) = (arg(0, 40), arg(1, 100), arg(2, 300), arg(3, 10));
    let (x, y) = make_synthetic(400, d, 10, 0);
    let xtr = x.view().split_at(Axis(0), 360).0;
    let z = StandardScaler::fit(xtr)?.transform(xtr)?;
    let mlp = MlpParams {
        hidden,
        max_iter: epochs,
        tol: 0.0,
        n_iter_no_change: usize::MAX,
        ..MlpParams::default()
    }
    .check()?;
    let mut checksum = 0.0;
    let start = Instant::now();
    for _ in 0..fits {
        let model = mlp.fit(z.view(), &y[..360])?;
        let s = model.scores(z.view())?;
        checksum += s.values.iter().map(|v| v * v).sum::<f64>();
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "d {d} hidden {hidden}: {:.4} ms per epoch (wall), checksum {checksum:.15e}",
        secs * 1e3 / (fits * epochs) as f64
    );
    Ok(())
}
