//! Development tool for paper 3's protocol: train a few Table 3.1 datasets with other
//! epochs, learning rates or sizes, on the DEVELOPMENT seed only
//! (`tactile_eval::reproduce::paper3::DEVELOPMENT_SEED`), to choose `Protocol::paper` /
//! `Protocol::quick`. Reported numbers come from other seeds.
//!
//! ```text
//! cargo run --release -p tactile-eval --example paper3_tune -- \
//!     [--epochs N] [--lr X] [--sgd-lr X] [--hidden N] [--decimate N] [--quick] dataset...
//! ```

use tactile_eval::reproduce::paper3::{self, DEVELOPMENT_SEED, Protocol, simulate, table_3_1};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut p = Protocol::paper();
    let mut only = Vec::new();
    while let Some(a) = args.next() {
        let mut val = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--quick" => {
                p = Protocol {
                    only: p.only.clone(),
                    ..Protocol::quick()
                }
            }
            "--epochs" => {
                let e: usize = val()?.parse()?;
                p.epochs_classes = e;
                p.epochs_intervals = e;
                p.epochs_regression = e;
            }
            "--lr" => p.adam_lr = val()?.parse()?,
            "--sgd-lr" => p.sgd_lr = val()?.parse()?,
            "--hidden" => {
                p.hidden = val()?.parse()?;
                p.dense = p.hidden;
            }
            "--decimate" => p.decimate = val()?.parse()?,
            name => only.push(name.to_string()),
        }
    }
    p.only = only;
    p.check()?;
    let seed = DEVELOPMENT_SEED;
    let lib = simulate(&p, seed)?;
    let datasets = table_3_1(&lib, &p, None, seed);
    let outcomes = paper3::run_all(&lib, &datasets, &p, seed)?;
    for o in outcomes {
        println!(
            "{:18} val {:>7} train {:7.2} loss {:.4} ({:.0} s)",
            o.name,
            o.accuracy_percent
                .or(o.mae_hpa)
                .map_or("-".into(), |v| format!("{v:.2}")),
            o.train_score,
            o.final_loss,
            o.seconds
        );
    }
    Ok(())
}
