//! Paper 4 end to end on the simulated TakkTile fingertip and R-12 arm: scan a square,
//! label its pixels with the paper's threshold rule, train the RBF SVM on one scan and test
//! it on another, estimate the shape with Douglas–Peucker for each T and from the per-taxel
//! map, then write the full
//! reproduction (`out/paper4/report.md`, `results.json`, SVGs) and print Table 2 beside the
//! paper's.
//!
//! ```text
//! cargo run --release -p tactile-examples --example paper4_takktile_shapes -- [OUT_DIR] [SEED]
//! ```

use tactile_core::PluginConfig;
use tactile_eval::reproduce::{ReproduceOptions, paper4};
use tactile_eval::{cv, default_registry};
use tactile_features::{BaselineParams, ShapeParams, ThresholdRule, estimate_shape, per_taxel_map};
use tactile_hw::takktile::{ObjectKind, ScanConfig, TakkTileSpec, simulate_scans};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let out_dir = args.next().unwrap_or_else(|| "out".into());
    let seed: u64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(0);

    // two coarse scans of the square, each with its own placement and orientation
    let scans = simulate_scans(
        &[ObjectKind::Square],
        2,
        &ScanConfig::coarse(),
        &TakkTileSpec::paper_units(),
        seed,
    )?;
    let rule = ThresholdRule::from_scan(&scans[0].scan, &BaselineParams::default())?;
    let train = paper4::pixel_dataset(&scans[0].scan, &rule)?;
    let test = paper4::pixel_dataset(&scans[1].scan, &rule)?;
    let reg = default_registry()?;
    let svm = reg.classifiers.build(&PluginConfig::named("svm_rbf"))?;
    let out = cv::train_test(svm.as_ref(), &train, &test)?;
    let acc = tactile_eval::metrics::accuracy(&test.labels.y, &out.predictions)?;
    println!(
        "square: RBF SVM pixel accuracy {:.2} % on a second scan ({:.3} s)",
        100.0 * acc,
        out.wall_seconds
    );
    let (rows, cols) = (scans[1].scan.rows(), scans[1].scan.cols());
    let mask =
        ndarray::Array2::from_shape_fn((rows, cols), |(r, c)| out.predictions[r * cols + c] == 1);
    for t in paper4::T_VALUES {
        match estimate_shape(
            &mask,
            &scans[1].scan,
            &ShapeParams {
                t_percent: t,
                ..ShapeParams::default()
            },
        ) {
            Ok(e) => println!(
                "  T = {t:>4}: {:?} ({} sharp edges, {} DP vertices)",
                e.shape,
                e.sharp_edges,
                e.simplified.len()
            ),
            Err(e) => println!("  T = {t:>4}: no shape ({e})"),
        }
    }

    // beyond the paper: every taxel's reading at its own offset, a finer image than the taps
    let spec = TakkTileSpec::paper_units();
    let fine = per_taxel_map(&scans[1].scan, &spec.taxel_offsets_mm(), &rule)?;
    let e = estimate_shape(&fine.mask, &fine.scan, &ShapeParams::default())?;
    println!(
        "  per-taxel map ({} x {} cells instead of {rows} x {cols}), T = 5: {:?}",
        fine.mask.nrows(),
        fine.mask.ncols(),
        e.shape
    );

    // the full reproduction: 25 placements per object and scan, every stage, every T
    let summary = paper4::run(&ReproduceOptions {
        out_dir: out_dir.into(),
        seed,
        quick: false,
        force: true,
    })?;
    println!("\n{}", summary.text);
    Ok(())
}
