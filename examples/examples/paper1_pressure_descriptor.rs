//! Paper 1 end to end on the simulated strain-gauge gripper: acquire 100 objects × 4
//! rotations, build the pressure descriptor, cross-validate the five classifiers with the
//! paper's protocol and grouped by physical object, and print the accuracies beside the
//! paper's; then write the full report (`out/paper1/report.md`, `results.json`, SVGs).
//!
//! ```text
//! cargo run --release -p tactile-examples --example paper1_pressure_descriptor -- [OUT_DIR] [SEED]
//! ```

use tactile_core::PluginConfig;
use tactile_eval::reproduce::{ReproduceOptions, load_reference, paper1};
use tactile_eval::split::Splitter;
use tactile_eval::{cv, default_registry};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let out_dir = args.next().unwrap_or_else(|| "out".into());
    let seed: u64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(0);

    // 1. the device: 400 palpations of the simulated catalog
    let recs = paper1::acquire(seed)?;
    // 2. the descriptor: the paper's 400 instances of 10 pressure levels, grouped by object
    let data = paper1::per_palpation_dataset(&recs)?;
    println!(
        "{} palpations x {} levels, {} classes",
        data.n_samples(),
        data.n_features(),
        data.labels.n_classes()
    );

    // 3. five classifiers, two protocols
    let reg = default_registry()?;
    let reference = load_reference("paper1_pressure_descriptor.json").ok();
    let plain = Splitter::Stratified {
        k: 10,
        shuffle: true,
        seed,
    }
    .split(&data.labels)?;
    let grouped = Splitter::GroupedStratified {
        k: 10,
        shuffle: true,
        seed,
    }
    .split(&data.labels)?;
    println!(
        "{:<14} {:>8} {:>10} {:>10}",
        "classifier", "paper %", "10-fold %", "grouped %"
    );
    for (name, cfg, key) in [
        (
            "decision_tree",
            PluginConfig::named("decision_tree"),
            "decision_tree",
        ),
        (
            "gaussian_nb",
            PluginConfig::named("gaussian_nb"),
            "naive_bayes",
        ),
        (
            "mlp",
            PluginConfig::with_params("mlp", serde_json::json!({"seed": seed})),
            "neural_network",
        ),
        (
            "knn",
            PluginConfig::with_params("knn", serde_json::json!({"k": 5})),
            "knn",
        ),
        ("svm", PluginConfig::named("svm_rbf"), "svm"),
    ] {
        let clf = reg.classifiers.build(&cfg)?;
        let a = cv::cross_validate(clf.as_ref(), &data, &plain)?;
        let b = cv::cross_validate(clf.as_ref(), &data, &grouped)?;
        let acc =
            |o: &cv::CvOutcome| tactile_eval::metrics::accuracy(&data.labels.y, &o.predictions);
        let paper = reference
            .as_ref()
            .and_then(|r| r["accuracy_percent"][key].as_f64());
        println!(
            "{name:<14} {:>8} {:>10.2} {:>10.2}",
            paper.map_or("-".into(), |p| format!("{p:.2}")),
            100.0 * acc(&a)?,
            100.0 * acc(&b)?
        );
    }

    println!(
        "(the MLP above is one training run per fold, scikit-learn's default; the report \
         below keeps the best of 3 restarts per fold, the paper's \"several random restarts\", \
         so its MLP column can differ slightly)"
    );

    // 4. the full report
    let summary = paper1::run(&ReproduceOptions {
        out_dir: out_dir.into(),
        seed,
        quick: false,
        force: true,
    })?;
    println!("\n{}", summary.text);
    for f in summary
        .files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "md" || e == "json"))
    {
        println!("wrote {}", f.display());
    }
    Ok(())
}
