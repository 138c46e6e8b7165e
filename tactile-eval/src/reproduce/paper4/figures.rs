//! Per-stage figures of paper 4's shape experiment (issue 13): for a kept placement and a
//! stage, the true outline, the labelled region (threshold rule), the predicted region
//! (RBF SVM), the stage's outer frame, its Douglas–Peucker vertices and its significant
//! points marked sharp or fine.

use std::path::{Path, PathBuf};

use tactile_features::{ShapeParams, estimate_shape, outer_frame};

use super::experiment::KeptPlacement;
use super::ref_shape;
use crate::Result;
use crate::report;

/// Pixel classes of a grid-stage figure: 0 air, 1 labelled only, 2 predicted only, 3 both.
const GRID_LEGEND: &str = "cells: grey air, 1 labels only, 2 SVM only, 3 both";

/// Draw the figure of `stage` for a kept placement at `t_percent`; returns the file name
/// (inside `dir`), or `None` when the stage has no map for this placement.
///
/// # Errors
/// Plot and I/O errors of [`report::outline_plot_svg`].
pub fn stage_figure(
    kept: &KeptPlacement,
    stage: &str,
    params: &ShapeParams,
    dir: &Path,
    force: bool,
) -> Result<Option<PathBuf>> {
    let Some((_, mask, scan)) = kept.maps.iter().find(|(s, _, _)| s == stage) else {
        return Ok(None);
    };
    if mask.dim() != (scan.rows(), scan.cols()) {
        return Ok(None);
    }
    let find = |name: &str| kept.maps.iter().find(|(s, _, _)| s == name);
    let pixels: Vec<(f64, f64, u8)> = if stage == "per_taxel" {
        (0..scan.rows() * scan.cols())
            .map(|i| {
                let (r, c) = (i / scan.cols(), i % scan.cols());
                (scan.x_mm[c], scan.y_mm[r], u8::from(mask[[r, c]]))
            })
            .collect()
    } else {
        let labels = find("labels").map(|m| &m.1);
        let svm = find("svm_rbf").map(|m| &m.1);
        (0..scan.rows() * scan.cols())
            .map(|i| {
                let (r, c) = (i / scan.cols(), i % scan.cols());
                let l = labels.is_some_and(|m| m[[r, c]]);
                let s = svm.is_some_and(|m| m[[r, c]]);
                (scan.x_mm[c], scan.y_mm[r], u8::from(l) + 2 * u8::from(s))
            })
            .collect()
    };
    let mut polylines: Vec<report::Polyline> = Vec::new();
    if let Some(o) = &kept.test.object {
        polylines.push((
            "true outline".into(),
            o.vertices_mm.iter().map(|v| (v[0], v[1])).collect(),
            true,
        ));
    }
    let mut points: Vec<report::NamedPoints> = Vec::new();
    let verdict = match estimate_shape(mask, scan, params) {
        Ok(e) => {
            if let Ok(f) = outer_frame(mask, &scan.x_mm, &scan.y_mm) {
                polylines.push((
                    format!("outer frame of `{stage}`"),
                    f.points_mm.iter().map(|p| (p[0], p[1])).collect(),
                    true,
                ));
            }
            polylines.push((
                format!("Douglas–Peucker, T = {}", params.t_percent),
                e.simplified
                    .iter()
                    .map(|&i| (e.outline[i][0], e.outline[i][1]))
                    .collect(),
                true,
            ));
            for (name, want) in [("sharp points", true), ("fine points", false)] {
                points.push((
                    name.into(),
                    e.significant
                        .iter()
                        .zip(&e.sharp)
                        .filter(|(_, s)| **s == want)
                        .map(|(p, _)| (p[0], p[1]))
                        .collect(),
                ));
            }
            format!("{:?}", e.shape)
        }
        Err(e) => format!("no estimate ({e})"),
    };
    let file = PathBuf::from(format!(
        "stage_{}_{}_{}_seed{}.svg",
        kept.scan,
        ref_shape(kept.kind),
        stage,
        kept.seed
    ));
    let legend = if stage == "per_taxel" {
        "cells: per-taxel object cells"
    } else {
        GRID_LEGEND
    };
    report::outline_plot_svg(
        dir.join(&file),
        &format!(
            "{} {} (seed {}), stage {stage}: {verdict} — {legend}",
            kept.scan,
            ref_shape(kept.kind),
            kept.seed
        ),
        &pixels,
        &polylines,
        &points,
        force,
    )?;
    Ok(Some(file))
}
