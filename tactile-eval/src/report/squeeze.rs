//! The plots of one squeeze (paper 3, the Barrett Hand thesis §3.2.3) as SVG: every taxel
//! of each pad against time (plot 1), the active taxels of each pad after first contact,
//! calibrated (plot 2), average pressure of every pad against time (plot 3), average
//! pressure of the active taxels after first contact (plot 4), joint coordinates (plot 5)
//! and joint torques (plot 6) against time, the torques with the pads' average active
//! pressure against time (plot 7) and — given the fingers' distance to the palm (lateral
//! configuration) — against the compression (plot 8), the compression against time (plot 9,
//! eq. 3.1), and the map of the active taxels on each pad's geometry (plot 10,
//! [`active_taxel_map`]). Time in seconds from the recording's first frame.
//!
//! Plots 7 and 8 draw torques (N·m) and pressures (the pads' unit) on one axis: the
//! shared line-plot helper has one y axis, and both are of order 0.1–10 on the Barrett Hand.
//! The per-taxel plots keep at most [`MAX_POINTS`] points per taxel (every k-th frame) so a
//! 10 s squeeze stays a small SVG.

use std::path::{Path, PathBuf};

use ndarray::Array2;
use plotters::prelude::*;
use tactile_core::{PadSpec, Recording};
use tactile_features::grasp_series::{
    ACTIVE_RATIO, BASELINE_WINDOW, active_cells, baseline, compression,
};

use super::line_plot_svg;
use crate::{EvalError, Result};

/// Most points per taxel in the per-taxel plots (1, 2).
pub const MAX_POINTS: usize = 400;

/// Per pad: the `T × cells` values, the baseline before `t0` and the active cells (§3.2.1,
/// no cell ignored).
struct PadActivity {
    x: Array2<f64>,
    base: Vec<f64>,
    on: Vec<bool>,
}

fn pad_activity(rec: &Recording, p: usize, t0: usize) -> Result<PadActivity> {
    let n = rec.frames.len();
    let cells = rec.frames[0].pads[p].values.len();
    let x = Array2::from_shape_fn((n, cells), |(i, c)| rec.frames[i].pads[p].values[c]);
    let idx: Vec<usize> = (0..cells).collect();
    let base = baseline(x.view(), &idx, t0, BASELINE_WINDOW)?;
    let on = active_cells(x.view(), &idx, &base, t0, ACTIVE_RATIO, &[])?;
    Ok(PadActivity { x, base, on })
}

/// Write the squeeze plots of `rec` into `dir`: `{stem}_taxels_{pad}.svg` (one per pad),
/// `{stem}_pressure.svg`, `{stem}_joints.svg`, `{stem}_torques.svg`, and — when `t0` (the
/// first-contact frame) is given — `{stem}_active_taxels_{pad}.svg` (pads with an active
/// taxel), `{stem}_active_pressure.svg`, `{stem}_torque_pressure.svg`; with
/// `palm_distance_mm` (one value per frame, e.g.
/// `tactile_hw::barrett::kinematics::palm_distance_mm` of each frame's joints) and `t0`,
/// `{stem}_compression.svg` and `{stem}_torque_pressure_compression.svg`. Returns the files
/// written. The active-taxel map needs the pads' geometry: [`active_taxel_map`].
///
/// ```
/// # use tactile_core::{Action, Frame, PadReading, Recording, Unit};
/// let frames = (0..300).map(|t| Frame {
///     time_s: t as f64 / 200.0,
///     pads: vec![PadReading { pad: "palm".into(), unit: Unit::NewtonsPerCm2,
///         values: vec![1.0 + if t > 150 { (t - 150) as f64 * 0.01 } else { 0.0 }; 4] }],
///     joint_positions: vec![t as f64 * 0.01],
///     joint_torques: vec![0.0],
/// }).collect();
/// let rec = Recording { device: "demo".into(), object: None,
///     action: Action { primitive: "squeeze".into(), configuration: vec![3.0], speed: 0.3 },
///     trial: 0, frames };
/// let dir = tempfile::tempdir().unwrap();
/// let d: Vec<f64> = (0..300).map(|t| 50.0 - t as f64 * 0.1).collect();
/// let files = tactile_eval::report::squeeze_plots(dir.path(), "s", &rec, Some(150), Some(&d), false).unwrap();
/// // plots 1, 3, 5, 6, then 2, 4, 7, 9, 8
/// assert_eq!(files.len(), 9);
/// ```
///
/// # Errors
/// [`EvalError::Plot`] for a recording without frames or frames of different shapes;
/// [`EvalError::Core`] for `t0` out of range (or no sample before it) or a distance series
/// of another length; [`EvalError::WouldOverwrite`], [`EvalError::Io`].
pub fn squeeze_plots(
    dir: &Path,
    stem: &str,
    rec: &Recording,
    t0: Option<usize>,
    palm_distance_mm: Option<&[f64]>,
    force: bool,
) -> Result<Vec<PathBuf>> {
    let n = rec.frames.len();
    let plot_err = |reason: String| EvalError::Plot {
        path: dir.join(stem),
        reason,
    };
    let first = rec
        .frames
        .first()
        .ok_or_else(|| plot_err("the recording has no frame".into()))?;
    let (n_pads, n_joints, n_torques) = (
        first.pads.len(),
        first.joint_positions.len(),
        first.joint_torques.len(),
    );
    if let Some((i, _)) = rec.frames.iter().enumerate().find(|(_, f)| {
        f.pads.len() != n_pads
            || f.joint_positions.len() != n_joints
            || f.joint_torques.len() != n_torques
            || f.pads
                .iter()
                .zip(&first.pads)
                .any(|(a, b)| a.values.len() != b.values.len())
    }) {
        return Err(plot_err(format!(
            "frame {i} has another shape than frame 0"
        )));
    }
    // every check before the first file is written: a bad call leaves no partial plots
    if let Some(t0) = t0
        && (t0 == 0 || t0 >= n)
    {
        return Err(EvalError::Core(tactile_core::Error::param(
            "t0",
            t0,
            format!("the first contact must be a frame after the first of the {n}"),
        )));
    }
    if let Some(d) = palm_distance_mm
        && d.len() != n
    {
        return Err(EvalError::Core(tactile_core::Error::shape(
            "palm distance series",
            n,
            d.len(),
        )));
    }
    let t: Vec<f64> = rec.frames.iter().map(|f| f.time_s - first.time_s).collect();
    let series = |name: String, v: Vec<f64>| (name, t.iter().copied().zip(v).collect::<Vec<_>>());
    let mut files = Vec::new();
    let mut write =
        |file: String, title: &str, y: &str, s: Vec<(String, Vec<(f64, f64)>)>| -> Result<()> {
            if s.is_empty() {
                return Ok(());
            }
            let path = dir.join(file);
            line_plot_svg(&path, title, "time (s)", y, &s, force)?;
            files.push(path);
            Ok(())
        };
    let stride = n.div_ceil(MAX_POINTS).max(1);
    for p in 0..n_pads {
        let name = &first.pads[p].pad;
        let taxels: Vec<_> = (0..first.pads[p].values.len())
            .map(|c| {
                let pts = (0..n)
                    .step_by(stride)
                    .map(|i| (t[i], rec.frames[i].pads[p].values[c]))
                    .collect();
                (format!("taxel {c}"), pts)
            })
            .collect();
        write(
            format!("{stem}_taxels_{name}.svg"),
            &format!("pressure of every taxel: {name}"),
            "pressure",
            taxels,
        )?;
    }
    let pressure: Vec<_> = (0..n_pads)
        .map(|p| {
            let v = rec
                .frames
                .iter()
                .map(|f| {
                    f.pads[p].values.iter().sum::<f64>() / f.pads[p].values.len().max(1) as f64
                })
                .collect();
            series(first.pads[p].pad.clone(), v)
        })
        .collect();
    write(
        format!("{stem}_pressure.svg"),
        "average pressure of all taxels",
        "pressure",
        pressure,
    )?;
    let joints: Vec<_> = (0..n_joints)
        .map(|j| {
            series(
                format!("joint {j}"),
                rec.frames.iter().map(|f| f.joint_positions[j]).collect(),
            )
        })
        .collect();
    write(
        format!("{stem}_joints.svg"),
        "joint coordinates",
        "position",
        joints,
    )?;
    let torques: Vec<_> = (0..n_torques)
        .map(|j| {
            series(
                format!("joint {j}"),
                rec.frames.iter().map(|f| f.joint_torques[j]).collect(),
            )
        })
        .collect();
    write(
        format!("{stem}_torques.svg"),
        "joint torques",
        "torque",
        torques,
    )?;
    if let Some(t0) = t0 {
        let mut active = Vec::new();
        for p in 0..n_pads {
            let PadActivity { x, base, on } = pad_activity(rec, p, t0)?;
            let k = on.iter().filter(|&&a| a).count();
            if k == 0 {
                continue;
            }
            let name = &first.pads[p].pad;
            let each: Vec<_> = (0..on.len())
                .filter(|&c| on[c])
                .map(|c| {
                    let pts = (t0..n)
                        .step_by(stride)
                        .map(|i| (t[i], x[[i, c]] - base[c]))
                        .collect();
                    (format!("taxel {c}"), pts)
                })
                .collect();
            write(
                format!("{stem}_active_taxels_{name}.svg"),
                &format!("calibrated pressure of the active taxels after first contact: {name}"),
                "pressure",
                each,
            )?;
            let pts: Vec<(f64, f64)> = (t0..n)
                .map(|i| {
                    let s: f64 = (0..on.len())
                        .filter(|&c| on[c])
                        .map(|c| x[[i, c]] - base[c])
                        .sum();
                    (t[i], s / k as f64)
                })
                .collect();
            active.push((format!("{name} ({k} active)"), pts));
        }
        // plot 7: the torques after first contact with the pads' average active pressure
        let mut both: Vec<(String, Vec<(f64, f64)>)> = (0..n_torques)
            .map(|j| {
                let pts = (t0..n)
                    .map(|i| (t[i], rec.frames[i].joint_torques[j]))
                    .collect();
                (format!("torque {j} (N·m)"), pts)
            })
            .collect();
        both.extend(
            active
                .iter()
                .map(|(name, pts)| (format!("pressure {name}"), pts.clone())),
        );
        write(
            format!("{stem}_active_pressure.svg"),
            "average calibrated pressure of the active taxels (after first contact)",
            "pressure",
            active,
        )?;
        write(
            format!("{stem}_torque_pressure.svg"),
            "joint torques and average active-taxel pressure (after first contact)",
            "torque (N·m) / pressure",
            both.clone(),
        )?;
        if let Some(d) = palm_distance_mm {
            let c = compression(d, t0)?;
            let pts = t[t0..].iter().copied().zip(c.iter().copied()).collect();
            write(
                format!("{stem}_compression.svg"),
                "compression of the object c(t) = |d(t) - d(t0)|",
                "compression (mm)",
                vec![("compression".to_string(), pts)],
            )?;
            // plot 8: the same series against the compression (both start at t0)
            let vs_c: Vec<_> = both
                .into_iter()
                .map(|(name, pts)| {
                    let pts = pts.iter().zip(&c).map(|(&(_, y), &ci)| (ci, y)).collect();
                    (name, pts)
                })
                .collect();
            let path = dir.join(format!("{stem}_torque_pressure_compression.svg"));
            line_plot_svg(
                &path,
                "joint torques and average active-taxel pressure against the compression",
                "compression (mm)",
                "torque (N·m) / pressure",
                &vs_c,
                force,
            )?;
            files.push(path);
        }
    }
    Ok(files)
}

/// Plot 10 of §3.2.3: every pad's taxels at their positions (squares of the cell's area),
/// active ones (§3.2.1: above 130 % of the baseline of the last 100 frames before `t0`)
/// filled red, inactive ones outlined grey, one panel per pad, written to `path`.
/// `pads` are the device's pad specs in the recording's pad order
/// ([`tactile_core::Gripper::pads`]). Returns the number of active taxels per pad.
///
/// # Errors
/// [`EvalError::Plot`] for a recording without frames, a pad count or cell count that
/// differs from `pads`; [`EvalError::Core`] for `t0` out of range (or no frame before it);
/// [`EvalError::WouldOverwrite`], [`EvalError::Io`].
pub fn active_taxel_map(
    path: &Path,
    rec: &Recording,
    t0: usize,
    pads: &[PadSpec],
    force: bool,
) -> Result<Vec<usize>> {
    let plot_err = |reason: String| EvalError::Plot {
        path: path.to_path_buf(),
        reason,
    };
    let first = rec
        .frames
        .first()
        .ok_or_else(|| plot_err("the recording has no frame".into()))?;
    if pads.is_empty() || first.pads.len() != pads.len() {
        return Err(plot_err(format!(
            "{} pad specs for {} pads in the recording",
            pads.len(),
            first.pads.len()
        )));
    }
    if let Some((i, f)) = rec.frames.iter().enumerate().find(|(_, f)| {
        f.pads.len() != pads.len()
            || f.pads
                .iter()
                .zip(pads)
                .any(|(r, s)| r.values.len() != s.layout.cells.len())
    }) {
        return Err(plot_err(format!(
            "frame {i} has pads of {:?} cells, the specs {:?}",
            f.pads.iter().map(|r| r.values.len()).collect::<Vec<_>>(),
            pads.iter()
                .map(|s| s.layout.cells.len())
                .collect::<Vec<_>>()
        )));
    }
    if t0 == 0 || t0 >= rec.frames.len() {
        return Err(EvalError::Core(tactile_core::Error::param(
            "t0",
            t0,
            format!(
                "the first contact must be a frame after the first of the {}",
                rec.frames.len()
            ),
        )));
    }
    let active = (0..pads.len())
        .map(|p| pad_activity(rec, p, t0).map(|a| a.on))
        .collect::<Result<Vec<_>>>()?;
    if !force && path.exists() {
        return Err(EvalError::WouldOverwrite {
            path: path.to_path_buf(),
        });
    }
    let mut buf = String::new();
    {
        let panel = 260u32;
        let root = SVGBackend::with_string(&mut buf, (panel * pads.len() as u32, panel + 40))
            .into_drawing_area();
        let draw = || -> std::result::Result<(), String> {
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let root = root
                .titled("active taxels after first contact", ("sans-serif", 18))
                .map_err(|e| e.to_string())?;
            for ((area, spec), on) in root
                .split_evenly((1, pads.len()))
                .iter()
                .zip(pads)
                .zip(&active)
            {
                let cells = &spec.layout.cells;
                let half = |c: &tactile_core::Taxel| c.area_mm2.max(0.0).sqrt() / 2.0;
                let (mut x0, mut x1, mut y0, mut y1) = (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                );
                for c in cells {
                    let h = half(c);
                    x0 = x0.min(c.x_mm - h);
                    x1 = x1.max(c.x_mm + h);
                    y0 = y0.min(c.y_mm - h);
                    y1 = y1.max(c.y_mm + h);
                }
                // a square view so cells keep their shape
                let span = (x1 - x0).max(y1 - y0).max(1e-9) * 1.1;
                let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
                let k = on.iter().filter(|&&a| a).count();
                let mut chart = ChartBuilder::on(area)
                    .caption(format!("{} ({k} active)", spec.name), ("sans-serif", 14))
                    .margin(8)
                    .build_cartesian_2d(
                        cx - span / 2.0..cx + span / 2.0,
                        cy - span / 2.0..cy + span / 2.0,
                    )
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(cells.iter().zip(on).map(|(c, &a)| {
                        let h = half(c);
                        let style = if a {
                            RED.filled()
                        } else {
                            RGBColor(160, 160, 160).stroke_width(1)
                        };
                        Rectangle::new([(c.x_mm - h, c.y_mm - h), (c.x_mm + h, c.y_mm + h)], style)
                    }))
                    .map_err(|e| e.to_string())?;
            }
            root.present().map_err(|e| e.to_string())
        };
        draw().map_err(plot_err)?;
    }
    super::write_new(path, buf.as_bytes(), force)?;
    Ok(active
        .iter()
        .map(|a| a.iter().filter(|&&v| v).count())
        .collect())
}
