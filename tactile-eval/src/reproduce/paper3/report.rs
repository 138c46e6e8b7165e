//! `tactile reproduce paper3`: simulate, build Table 3.1, train every dataset, write
//! `results.json`, `report.md`, confusion SVGs and the squeeze plots of §3.2.3 into
//! `<out_dir>/paper3/`.

use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;
use tactile_core::Gripper;
use tactile_hw::barrett::kinematics::palm_distance_mm;
use tactile_hw::barrett::materials::{FoamSample, foams};
use tactile_hw::barrett::{BarrettSim, BarrettSpec};

use super::{
    DEVELOPMENT_SEED, Dataset, Finding, Library, Onset, Outcome, Protocol, Task, action_selection,
    run_all, simulate, squeeze, table_3_1,
};
use crate::reproduce::{ReproduceOptions, Summary, load_reference, prepare_output};
use crate::{EvalError, Result, report};

/// Run paper 3's reproduction ([`Protocol::quick`] with `opts.quick`, else
/// [`Protocol::paper`]).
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

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.2}"))
}

fn actions(a: &[(u8, f64)]) -> String {
    if a.is_empty() {
        return "(none: training set)".into();
    }
    a.iter()
        .map(|(c, s)| format!("({c}, {s})"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The main table: one row per dataset.
fn table(datasets: &[Dataset], outcomes: &[Outcome]) -> String {
    let mut t = String::from(
        "| dataset | task | channels | train → validation actions | n train / val | ours | thesis | train score | fit s |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (d, o) in datasets.iter().zip(outcomes) {
        let (ours, unit) = match d.task {
            Task::Regression => (o.mae_hpa, "MAE hPa"),
            _ => (o.accuracy_percent, "%"),
        };
        let task = match d.task {
            Task::Classes => "classes".to_string(),
            Task::Intervals(p) => format!("{p:?} intervals").to_lowercase(),
            Task::Regression => "CV40 regression".into(),
        };
        let _ = writeln!(
            t,
            "| {} | {task} ({unit}) | {} | {} → {} | {} / {} | **{}** | {} | {:.2} | {:.0} |",
            d.name,
            d.channels.name(),
            actions(&d.train_actions),
            actions(&d.val_actions),
            o.n_train,
            o.n_val,
            fmt_opt(ours),
            fmt_opt(d.paper),
            o.train_score,
            o.seconds
        );
    }
    t
}

fn confusion_md(o: &Outcome) -> String {
    let mut t = format!(
        "| true \\ predicted | {} |\n|---|{}\n",
        o.classes.join(" | "),
        "---|".repeat(o.classes.len())
    );
    for (r, row) in o.rows.iter().zip(&o.confusion) {
        let _ = writeln!(
            t,
            "| {r} | {} |",
            row.iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    t
}

fn per_item_md(o: &Outcome) -> String {
    let mut t = String::from(
        "| foam | label hPa | simulated material hPa | mean prediction | sd | n |\n|---|---|---|---|---|---|\n",
    );
    for (n, label, truth, mu, sd, k) in &o.per_item {
        let _ = writeln!(
            t,
            "| {n}{} | {label:.0} | {truth:.0} | {mu:.1} | {sd:.1} | {k} |",
            if (label - truth).abs() > 1e-9 {
                " (mislabelled)"
            } else {
                ""
            }
        );
    }
    t
}

fn findings_md(f: &[Finding]) -> String {
    let mut t =
        String::from("| question | our numbers | our answer | the thesis |\n|---|---|---|---|\n");
    for x in f {
        let _ = writeln!(
            t,
            "| {} | {} | **{}** | {} |",
            x.question, x.evidence, x.answer, x.thesis
        );
    }
    t
}

/// Squeeze plots of two recordings the thesis plots (Fig. 3.2–3.6, 4.3/4.4): GV5030 in
/// (1, 0.3) and V4515 in (3, 0.3) (compression available in the lateral configuration).
fn squeeze_figures(
    dir: &std::path::Path,
    opts: &ReproduceOptions,
    lib: &Library,
) -> Result<Vec<std::path::PathBuf>> {
    let spec = BarrettSpec::default();
    let mut files = Vec::new();
    for (name, c, s, stem) in [
        ("GV5030", 1u8, 0.3, "squeeze_GV5030_opposite_0.3"),
        ("V4515", 3u8, 0.3, "squeeze_V4515_lateral_0.3"),
    ] {
        let Some(k) = foams().iter().position(|f| f.name == name) else {
            continue;
        };
        let sample: FoamSample = lib.samples[k].clone();
        let mut sim =
            BarrettSim::new(spec.clone(), opts.seed ^ 0x05EE_DF16).map_err(EvalError::Core)?;
        sim.place(sample);
        let rec = sim
            .execute(&squeeze(c, s).to_action())
            .map_err(EvalError::Core)?;
        let t0 = sim.last_contact_step();
        let d: Option<Vec<f64>> = if c == 3 {
            Some(
                rec.frames
                    .iter()
                    .map(|f| palm_distance_mm(&spec, &f.joint_positions))
                    .collect::<tactile_core::Result<Vec<f64>>>()
                    .map_err(EvalError::Core)?,
            )
        } else {
            None
        };
        files.extend(report::squeeze_plots(
            dir,
            stem,
            &rec,
            t0,
            d.as_deref(),
            opts.force,
        )?);
        if let Some(t0) = t0 {
            let f = dir.join(format!("{stem}_active_map.svg"));
            report::squeeze::active_taxel_map(&f, &rec, t0, sim.pads(), opts.force)?;
            files.push(f);
        }
    }
    Ok(files)
}

/// Run `protocol`; write `results.json`, `report.md` and the SVGs into
/// `<out_dir>/paper3/`.
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when outputs exist and `force` is off; a bad protocol;
/// simulator or LSTM errors; I/O errors.
pub fn run_protocol(opts: &ReproduceOptions, protocol: &Protocol) -> Result<Summary> {
    protocol.check()?;
    let (dir, json, md_path) = prepare_output(opts, "paper3")?;
    let reference = load_reference("paper3_barrett_lstm.json");
    let refv = reference.as_ref().ok();
    let t0 = Instant::now();
    let seed = opts.seed;
    let lib = simulate(protocol, seed)?;
    let datasets = table_3_1(&lib, protocol, refv, seed);
    let outcomes = run_all(&lib, &datasets, protocol, seed)?;
    let findings = action_selection(&outcomes);
    // the same datasets on sequences cut at the detector's onset
    let detected = if protocol.detected_onset_check.is_empty() {
        None
    } else {
        let pd = Protocol {
            onset: Onset::Detected,
            only: protocol.detected_onset_check.clone(),
            detected_onset_check: Vec::new(),
            ..protocol.clone()
        };
        let lib_d = simulate(&pd, seed)?;
        let ds_d = table_3_1(&lib_d, &pd, refv, seed);
        let out_d = run_all(&lib_d, &ds_d, &pd, seed)?;
        let err: Vec<f64> = lib_d
            .measurements
            .iter()
            .map(|m| m.onset_used as f64 - m.true_onset as f64)
            .collect();
        Some((out_d, err))
    };
    let mut files = Vec::new();

    for o in &outcomes {
        if matches!(o.task, Task::Classes) && o.n_val > 0 && o.classes.len() == o.rows.len() {
            let cm = crate::metrics::ConfusionMatrix {
                class_names: o.classes.clone(),
                counts: o.confusion.clone(),
            };
            let f = dir.join(format!("confusion_{}.svg", o.name));
            report::confusion_heatmap_svg(
                &f,
                &format!(
                    "{}: {:.2} % (simulated Barrett, LSTM)",
                    o.name,
                    o.accuracy_percent.unwrap_or(f64::NAN)
                ),
                &o.classes,
                &cm.row_percent(),
                opts.force,
            )?;
            files.push(f);
        }
    }
    files.extend(squeeze_figures(&dir, opts, &lib)?);
    let seconds = t0.elapsed().as_secs_f64();

    let lengths: Vec<f64> = lib
        .measurements
        .iter()
        .map(|m| m.sequence.nrows() as f64)
        .collect();
    let (len_mu, len_sd) = crate::metrics::mean_std(&lengths);
    let len_max = lengths.iter().copied().fold(0.0, f64::max);
    let len_min = lengths.iter().copied().fold(f64::INFINITY, f64::min);

    #[derive(Serialize)]
    struct Results<'a> {
        paper: u8,
        seed: u64,
        development_seed: u64,
        quick: bool,
        protocol: &'a Protocol,
        measurements: usize,
        simulation_seconds: f64,
        sequence_steps_mean: f64,
        datasets: &'a [Dataset],
        outcomes: &'a [Outcome],
        action_selection: &'a [Finding],
        detected_onset: Option<&'a [Outcome]>,
        foam_samples: Vec<(&'static str, f64, f64)>,
        seconds: f64,
    }
    let results = Results {
        paper: 3,
        seed,
        development_seed: DEVELOPMENT_SEED,
        quick: opts.quick,
        protocol,
        measurements: lib.measurements.len(),
        simulation_seconds: lib.seconds,
        sequence_steps_mean: len_mu,
        datasets: &datasets,
        outcomes: &outcomes,
        action_selection: &findings,
        detected_onset: detected.as_ref().map(|d| d.0.as_slice()),
        foam_samples: lib
            .samples
            .iter()
            .map(|s| (s.foam.name, s.cv40_kpa, s.density_kg_m3))
            .collect(),
        seconds,
    };
    report::write_pretty_json(&json, &results, opts.force)?;
    files.push(json.clone());

    let main_table = table(&datasets, &outcomes);
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Paper 3 reproduction: Barrett Hand squeezes, LSTM for classes, intervals and regression (simulated)\n\n\
         `tactile_eval::reproduce::paper3`, seed {seed}{} (the epochs, learning rates and sizes were chosen on \
         the development seed {DEVELOPMENT_SEED} only). {} simulated squeezes ({:.1} s): the nine objects of \
         Table 2.5 with (1, 0.3), (1, 0.6), (1, 1.2), (3, 0.3), (3, 0.6) and the twenty foams of Table 2.6 with \
         (1, 0.3) and (3, 0.3), {} squeezes each; one physical sample per foam within the datasheet's ±15 %. \
         Sequences start at the true first contact (the thesis picked it by hand), raw channels (96 taxels, \
         8 joints, 3 fingertip torques), every {} messages averaged into one step (the taxels' 25 Hz): \
         {:.0} ± {:.0} steps (min {:.0}, max {:.0}). LSTM({}) → Dense({}) → output, batch {}; Adam with AMSGrad \
         (lr {}) for {} epochs (objects, foams), {} epochs (intervals, class-weighted); SGD with momentum 0.9 \
         (lr {}) and SmoothL1 for {} epochs (regression). Every number is the model after the last epoch: \
         the thesis instead kept the epoch with the best validation accuracy, which selects on the test set. \
         Nothing was tuned on these results.\n",
        if opts.quick { " (`--quick`)" } else { "" },
        lib.measurements.len(),
        lib.seconds,
        protocol.measurements,
        protocol.decimate,
        len_mu,
        len_sd,
        len_min,
        len_max,
        protocol.hidden,
        protocol.dense,
        protocol.batch_size,
        protocol.adam_lr,
        protocol.epochs_classes,
        protocol.epochs_intervals,
        protocol.sgd_lr,
        protocol.epochs_regression,
    );
    let _ = writeln!(
        md,
        "## Table 3.1's datasets, ours beside the thesis\n\n{main_table}\n\
         Accuracy in % on the validation set; MAE in hPa of the labelled CV40 (validation set, or the \
         training set where Table 3.1 has none: `experiment*`). `s` = training and validation switched. \
         The thesis reports no number for objects2 (Fig. 4.8) and for stiffbin2–4 and densebin (Fig. 4.14, \
         4.15: confusion matrices only).\n"
    );
    let _ = writeln!(
        md,
        "## Action selection (§4.6), from our numbers\n\n{}\n",
        findings_md(&findings)
    );
    if let Some((out_d, err)) = &detected {
        let mut abs: Vec<f64> = err.iter().map(|e| e.abs()).collect();
        abs.sort_by(f64::total_cmp);
        let q = |f: f64| {
            abs.get((abs.len().saturating_sub(1) as f64 * f).round() as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        let early = err.iter().filter(|e| **e < -10.0).count();
        let _ = writeln!(
            md,
            "## The automatic contact detector instead of the hand pick\n\n\
             `tactile_features::grasp_series::detect_contact` on each recording (with the action's \
             speed): |detected − true| median {:.0} frames ({:.0} ms), 90th percentile {:.0} frames, \
             {} of {} more than 10 frames early. The same datasets trained on sequences cut there:\n\n\
             | dataset | true onset | detected onset |\n|---|---:|---:|",
            q(0.5),
            q(0.5) * 5.0,
            q(0.9),
            early,
            err.len()
        );
        for o in out_d {
            let main = outcomes.iter().find(|m| m.name == o.name);
            let v = |o: &Outcome| o.accuracy_percent.or(o.mae_hpa);
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                o.name,
                fmt_opt(main.and_then(v)),
                fmt_opt(v(o))
            );
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "## Choices left open by Table 3.1 (seeded)\n");
    for d in &datasets {
        if !d.unseen.is_empty() {
            let _ = writeln!(
                md,
                "- {}: never-before-seen foams {}",
                d.name,
                d.unseen.join(", ")
            );
        }
    }
    let _ = writeln!(
        md,
        "- the same-action datasets (foams, action1-03, action3-03, stiffbin, densebin): {} validation \
         squeezes per class drawn at random among its {} (split evenly over the actions)\n",
        protocol.validation_per_class, protocol.measurements
    );
    for o in &outcomes {
        match o.task {
            Task::Intervals(_) => {
                let _ = writeln!(
                    md,
                    "### {}: {} %\n\nRows: validation foams (ordered by labelled CV40), columns: predicted interval.\n\n{}",
                    o.name,
                    fmt_opt(o.accuracy_percent),
                    confusion_md(o)
                );
            }
            Task::Regression => {
                let _ = writeln!(
                    md,
                    "### {}: MAE {} hPa{}\n\n{}",
                    o.name,
                    fmt_opt(o.mae_hpa),
                    if o.n_val == 0 {
                        " (training set)"
                    } else {
                        " (validation foams)"
                    },
                    per_item_md(o)
                );
            }
            Task::Classes => {}
        }
    }
    let _ = writeln!(
        md,
        "Confusion matrices of the class datasets: `confusion_<dataset>.svg`. Squeeze plots (§3.2.3's ten plot \
         types; compression only in the lateral configuration): `squeeze_*.svg`.\n\nTotal {seconds:.1} s on this machine.\n"
    );
    report::write_markdown(&md_path, &md, opts.force)?;
    files.push(md_path);
    let text = format!(
        "Paper 3 (simulated Barrett Hand, LSTM), seed {seed}{}:\n{main_table}\n{}\nwritten to {}\n",
        if opts.quick { ", quick" } else { "" },
        findings_md(&findings),
        dir.display()
    );
    Ok(Summary {
        paper: 3,
        files,
        text,
    })
}
