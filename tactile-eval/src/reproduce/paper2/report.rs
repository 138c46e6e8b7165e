//! Paper 2's run and its report: Table 1 for the three hands beside the paper's, the
//! leakage check, the rate against the palpations per descriptor, confusion matrices and
//! Figure 4 maps.

use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;

use super::{
    Channel, Evaluation, FoldRule, Hand, HandData, Protocol, assign_folds, evaluate, simulate,
};
use crate::metrics::{ConfusionMatrix, mean_std};
use crate::reproduce::{ReproduceOptions, Summary, load_reference, prepare_output};
use crate::{EvalError, Result, report};

/// Run the reproduction (module docs of [`super`]) with [`Protocol::paper`] (or
/// [`Protocol::quick`] under `--quick`).
///
/// # Errors
/// As [`run_protocol`].
pub fn run(opts: &ReproduceOptions) -> Result<Summary> {
    let protocol = if opts.quick {
        Protocol::quick()
    } else {
        Protocol::paper()
    };
    run_protocol(opts, &protocol)
}

/// What `results.json` holds for one hand.
#[derive(Debug, Serialize)]
struct HandResults<'a> {
    hand: Hand,
    label: &'static str,
    objects: Vec<String>,
    grasps: usize,
    pads: Vec<String>,
    joints: Vec<String>,
    simulation_seconds: f64,
    main: &'a Evaluation,
    shuffled: Option<&'a Evaluation>,
    curve: Vec<&'a Evaluation>,
    paper_percent: Option<serde_json::Value>,
}

/// The results of one hand.
struct HandRun {
    hand: Hand,
    data: HandData,
    main: Evaluation,
    shuffled: Option<Evaluation>,
    curve: Vec<Evaluation>,
}

fn pct(v: f64) -> f64 {
    100.0 * v
}

fn fmt_paper(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.2}"))
}

/// The paper's rate for `hand` and `channel` (Table 1), if the reference file has it.
fn paper_rate(refv: Option<&serde_json::Value>, hand: Hand, channel: Channel) -> Option<f64> {
    refv?["recognition_rate_percent"][hand.reference_key()][channel.name()].as_f64()
}

/// The most confused pairs (true → predicted, row percent), largest first.
fn top_confusions(cm: &ConfusionMatrix, n: usize) -> Vec<(String, String, f64)> {
    let rp = cm.row_percent();
    let mut pairs = Vec::new();
    for (i, row) in rp.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if i != j && v > 0.0 {
                pairs.push((cm.class_names[i].clone(), cm.class_names[j].clone(), v));
            }
        }
    }
    pairs.sort_by(|a, b| b.2.total_cmp(&a.2));
    pairs.truncate(n);
    pairs
}

/// Run `protocol`; write `results.json`, `report.md` and the SVGs into
/// `<out_dir>/paper2/`.
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when outputs exist and `force` is off; a bad protocol;
/// simulator, descriptor, classifier or I/O errors.
pub fn run_protocol(opts: &ReproduceOptions, protocol: &Protocol) -> Result<Summary> {
    protocol.check()?;
    let (dir, json, md_path) = prepare_output(opts, "paper2")?;
    let reference = load_reference("paper2_bag_of_keypoints.json");
    let refv = reference.as_ref().ok();
    let reg = crate::default_registry()?;
    let t0 = Instant::now();
    let seed = opts.seed;
    let mut runs = Vec::new();
    for &hand in &protocol.hands {
        let data = simulate(hand, protocol, seed)?;
        let folds = assign_folds(&data, protocol.folds, FoldRule::BySeries, seed)?;
        let main = evaluate(
            &data,
            &folds,
            FoldRule::BySeries,
            protocol,
            protocol.palpations,
            &Channel::ALL,
            protocol.som_map,
            &reg,
            seed,
        )?;
        let shuffled = if protocol.shuffled_check {
            let sf = assign_folds(&data, protocol.folds, FoldRule::Shuffled, seed)?;
            Some(evaluate(
                &data,
                &sf,
                FoldRule::Shuffled,
                protocol,
                protocol.palpations,
                &[Channel::Total],
                false,
                &reg,
                seed,
            )?)
        } else {
            None
        };
        let mut curve = Vec::new();
        for &k in &protocol.curve {
            if k == protocol.palpations {
                continue;
            }
            curve.push(evaluate(
                &data,
                &folds,
                FoldRule::BySeries,
                protocol,
                k,
                &[Channel::Total],
                false,
                &reg,
                seed,
            )?);
        }
        runs.push(HandRun {
            hand,
            data,
            main,
            shuffled,
            curve,
        });
    }
    let seconds = t0.elapsed().as_secs_f64();
    let mut files = Vec::new();

    // ---- SVGs
    let mut curve_series = Vec::new();
    for r in &runs {
        let hand = r.hand;
        let names = r.data.class_names.clone();
        if let Some(total) = r.main.channel(Channel::Total) {
            let cm = ConfusionMatrix::new(&total.y_true, &total.y_pred, &names)?;
            let f = format!("confusion_{}.svg", hand.stem());
            report::confusion_heatmap_svg(
                dir.join(&f),
                &format!(
                    "{}: total, K = {} (rows: true object, row %)",
                    hand.label(),
                    protocol.palpations
                ),
                &names,
                &cm.row_percent(),
                opts.force,
            )?;
            files.push(dir.join(f));
        }
        if let Some(m) = &r.main.map {
            let f = format!("som_map_{}.svg", hand.stem());
            let u = ndarray::Array2::from_shape_vec((m.rows, m.cols), m.u_matrix.clone()).map_err(
                |e| EvalError::Core(tactile_core::Error::param("u_matrix", 0, e.to_string())),
            )?;
            report::som_hits_svg(
                dir.join(&f),
                &format!(
                    "{}: fold 0 training descriptors on a {}x{} SOM",
                    hand.label(),
                    m.rows,
                    m.cols
                ),
                m.rows,
                m.cols,
                Some(u.view()),
                &m.hits,
                &names,
                opts.force,
            )?;
            files.push(dir.join(f));
        }
        let mut pts: Vec<(f64, f64)> = std::iter::once(&r.main)
            .chain(&r.curve)
            .filter_map(|e| {
                e.channel(Channel::Total)
                    .map(|c| (e.palpations as f64, pct(c.accuracy())))
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        if pts.len() > 1 {
            curve_series.push((hand.label().to_string(), pts));
        }
    }
    if !curve_series.is_empty() {
        let f = "rate_vs_palpations.svg";
        report::line_plot_svg(
            dir.join(f),
            "Recognition rate (total) against palpations per descriptor",
            "palpations per descriptor K",
            "recognition rate %",
            &curve_series,
            opts.force,
        )?;
        files.push(dir.join(f));
    }

    // ---- results.json
    let hands: Vec<HandResults<'_>> = runs
        .iter()
        .map(|r| HandResults {
            hand: r.hand,
            label: r.hand.label(),
            objects: r.data.class_names.clone(),
            grasps: r.data.palpations.len(),
            pads: r.data.pad_names.clone(),
            joints: r.data.joint_names.clone(),
            simulation_seconds: r.data.sim_seconds,
            main: &r.main,
            shuffled: r.shuffled.as_ref(),
            curve: r.curve.iter().collect(),
            paper_percent: refv
                .map(|v| v["recognition_rate_percent"][r.hand.reference_key()].clone()),
        })
        .collect();
    #[derive(Serialize)]
    struct Results<'a> {
        paper: u8,
        seed: u64,
        quick: bool,
        protocol: &'a Protocol,
        hands: Vec<HandResults<'a>>,
        seconds: f64,
    }
    let results = Results {
        paper: 2,
        seed,
        quick: opts.quick,
        protocol,
        hands,
        seconds,
    };
    report::write_pretty_json(&json, &results, opts.force)?;
    files.push(json.clone());

    // ---- report.md and the terminal table
    let table = table1(&runs, refv);
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Paper 2 reproduction: bag of keypoints on three hands (simulated)\n\n\
         One pipeline (`tactile_eval::reproduce::paper2::evaluate`), three `HandSim`s \
         (`tactile_hw::{{wrt102, sdh2, frh4}}`), seed {seed}{}. {} grasps per object in series of {}, \
         {}-fold cross-validation with the folds **by grasp series**, descriptors of K = {} palpations \
         (at most {} shared by two descriptors), 10 x 10 SOMs, PCA by the intrinsic-dimensionality rule, \
         one ANN with {} hidden neurons per channel. The numbers are whatever the simulators and the pipeline \
         gave; nothing was tuned on them.\n",
        if opts.quick { " (`--quick`)" } else { "" },
        protocol.samples_per_object,
        protocol.grasps_per_series,
        protocol.folds,
        protocol.palpations,
        protocol.max_shared,
        super::HIDDEN
    );
    let _ = writeln!(
        md,
        "## Table 1: recognition rates (%), ours / paper\n\n{table}\n\
         RR Total is the paper's late fusion: one ANN on the kinesthetic and tactile descriptors \
         concatenated. The last column (ours only) fuses the classifiers instead: the mean of the \
         kinesthetic and the tactile ANN's class probabilities (the sum rule), chosen before looking \
         at any result.\n"
    );
    let _ = writeln!(
        md,
        "Fold accuracies (total): {}\n",
        runs.iter()
            .filter_map(|r| r.main.channel(Channel::Total).map(|c| {
                let (m, s) = mean_std(&c.fold_accuracy);
                format!("{} {:.1} ± {:.1}", r.hand.label(), pct(m), pct(s))
            }))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        md,
        "## Descriptors and features\n\n| hand | objects | grasps | pads | joints | train / test descriptors per object and fold | PCA dims per pad (fold 0) |\n|---|---:|---:|---|---:|---|---|"
    );
    for r in &runs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:?} / {:?} | {:?} |",
            r.hand.label(),
            r.data.class_names.len(),
            r.data.palpations.len(),
            r.data.pad_names.len(),
            r.data.joint_names.len(),
            r.main.train_sets_per_object,
            r.main.test_sets_per_object,
            r.main.pca_dims.first().cloned().unwrap_or_default()
        );
    }
    let _ = writeln!(
        md,
        "\nPaper: 945 training and 105 test descriptors per object and fold, 9 PCA dimensions \"the same for all hands\".\n"
    );
    if runs.iter().any(|r| r.shuffled.is_some()) {
        let _ = writeln!(
            md,
            "## Leakage check: folds by grasp series vs shuffled samples (total, %)\n\n\
             The paper does not say how its folds were drawn. By series, the 15 test grasps of an object are one series \
             (one person, one sitting); shuffled, grasps of every series are on both sides.\n\n\
             | hand | by series | series on both sides | shuffled | series on both sides |\n|---|---:|---:|---:|---:|"
        );
        for r in &runs {
            if let (Some(sh), Some(a)) = (&r.shuffled, r.main.channel(Channel::Total)) {
                let b = sh
                    .channel(Channel::Total)
                    .map_or(f64::NAN, |c| c.accuracy());
                let _ = writeln!(
                    md,
                    "| {} | {:.2} | {} | {:.2} | {} |",
                    r.hand.label(),
                    pct(a.accuracy()),
                    r.main.series_on_both_sides,
                    pct(b),
                    sh.series_on_both_sides
                );
            }
        }
        let _ = writeln!(md);
    }
    if !curve_series.is_empty() {
        let _ = writeln!(
            md,
            "## Recognition rate (total, %) against palpations per descriptor\n\n\
             Not in the paper (it motivates it in §1 and §2.4). Same rule for every K: at most {} palpations shared \
             by two descriptors, at most {} / {} descriptors per object and fold (a seeded subset when the rule allows more). \
             ![rate](rate_vs_palpations.svg)\n",
            protocol.max_shared, protocol.train_cap, protocol.test_cap
        );
        let mut ks: Vec<usize> = runs
            .iter()
            .flat_map(|r| {
                std::iter::once(&r.main)
                    .chain(&r.curve)
                    .map(|e| e.palpations)
            })
            .collect();
        ks.sort_unstable();
        ks.dedup();
        let _ = writeln!(
            md,
            "| hand | {} |\n|---|{}",
            ks.iter()
                .map(|k| format!("K = {k}"))
                .collect::<Vec<_>>()
                .join(" | "),
            "---:|".repeat(ks.len())
        );
        for r in &runs {
            let cells: Vec<String> = ks
                .iter()
                .map(|&k| {
                    std::iter::once(&r.main)
                        .chain(&r.curve)
                        .find(|e| e.palpations == k)
                        .and_then(|e| e.channel(Channel::Total))
                        .map_or("–".into(), |c| format!("{:.1}", pct(c.accuracy())))
                })
                .collect();
            let _ = writeln!(md, "| {} | {} |", r.hand.label(), cells.join(" | "));
        }
        let _ = writeln!(
            md,
            "\nTest descriptors per object and fold: {}\n",
            runs.first()
                .map(|r| std::iter::once(&r.main)
                    .chain(&r.curve)
                    .map(|e| format!(
                        "K = {}: {}",
                        e.palpations,
                        e.test_sets_per_object.first().copied().unwrap_or(0)
                    ))
                    .collect::<Vec<_>>()
                    .join(", "))
                .unwrap_or_default()
        );
    }
    let _ = writeln!(md, "## Confusions (total)\n");
    let noted: Vec<String> = refv
        .and_then(|v| v["confusions_noted"].as_array().cloned())
        .unwrap_or_default()
        .iter()
        .filter_map(|v| v.as_str().map(str::to_string))
        .collect();
    if !noted.is_empty() {
        let _ = writeln!(md, "The paper notes: {}.\n", noted.join("; "));
    }
    for r in &runs {
        let names = r.data.class_names.clone();
        if let Some(total) = r.main.channel(Channel::Total) {
            let cm = ConfusionMatrix::new(&total.y_true, &total.y_pred, &names)?;
            let top = top_confusions(&cm, 4);
            let _ = writeln!(
                md,
                "- {} ([matrix](confusion_{}.svg){}): {}",
                r.hand.label(),
                r.hand.stem(),
                if r.main.map.is_some() {
                    format!(", [Figure 4 map](som_map_{}.svg)", r.hand.stem())
                } else {
                    String::new()
                },
                if top.is_empty() {
                    "no confusion".into()
                } else {
                    top.iter()
                        .map(|(a, b, v)| format!("{a} → {b} {v:.1} %"))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            );
        }
    }
    let _ = writeln!(md, "\n## Time\n");
    for r in &runs {
        let _ = writeln!(
            md,
            "- {}: simulation {:.1} s, main evaluation {:.1} s",
            r.hand.label(),
            r.data.sim_seconds,
            r.main.seconds
        );
    }
    let _ = writeln!(md, "- whole run: {seconds:.1} s");
    report::write_markdown(&md_path, &md, opts.force)?;
    files.push(md_path);

    let mut text = String::new();
    let _ = writeln!(
        text,
        "Paper 2 (seed {seed}{}): recognition rates %, ours / paper (folds by grasp series)\n{table}\
         written to {}",
        if opts.quick { ", quick" } else { "" },
        dir.display()
    );
    Ok(Summary {
        paper: 2,
        files,
        text,
    })
}

/// Table 1 side by side, as Markdown.
fn table1(runs: &[HandRun], refv: Option<&serde_json::Value>) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "| Manipulator | Objects | RR Total | RR Kin. | RR Tact. | score fusion (not in the paper) |\n|---|---:|---:|---:|---:|---:|"
    );
    for r in runs {
        let hand = r.hand;
        let cells: Vec<String> = Channel::ALL
            .iter()
            .map(|&ch| {
                let ours = r
                    .main
                    .channel(ch)
                    .map_or("–".into(), |c| format!("{:.2}", pct(c.accuracy())));
                format!("{ours} / {}", fmt_paper(paper_rate(refv, hand, ch)))
            })
            .collect();
        let fusion = r
            .main
            .channel(Channel::ScoreFusion)
            .map_or("–".into(), |c| format!("{:.2}", pct(c.accuracy())));
        let _ = writeln!(
            t,
            "| {} | {} | {} | {fusion} |",
            hand.label(),
            r.data.class_names.len(),
            cells.join(" | ")
        );
    }
    t
}
