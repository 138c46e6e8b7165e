//! [`SensorHealth`]: flag dead, stuck and reversed taxels and drift from recordings alone.
//!
//! No ground truth is needed: every taxel is compared with its neighbours on the pad (its
//! four nearest taxels in the layout), which see nearly the same contact. Over all frames
//! of the recordings given (in order) the check computes, per taxel ([`TaxelStats`]):
//!
//! - how much it varies (`own_std`) and how much its neighbours' mean varies
//!   (`neighbour_std`), both in units of the pad's noise (`max(noise_std, resolution)`);
//! - the correlation of the taxel with its neighbours' mean;
//! - the shift of its rest level (10th percentile) from the first to the last third of the
//!   frames, and the same for its neighbours (median), in fractions of the range.
//!
//! and classifies it ([`HealthThresholds::classify`]), first rule that holds:
//!
//! 1. constant (`own_std ≤ constant_max`) while the neighbours are active
//!    (`neighbour_std ≥ activity_min`, and at least `surrounded_min` frames in which three
//!    neighbours are pressed above their rest level): **dead** if the constant is the pad's zero
//!    (`spec.quantize(0)`), **stuck** otherwise;
//! 2. correlation `≤ −reversed_corr` with active neighbours (as in 1): **reversed**;
//! 3. rest shift minus the neighbours' `≥ drift_min` in magnitude: **drift**.
//!
//! A taxel whose neighbours never move cannot be judged (an untouched corner reads as
//! constant as a dead taxel does) and is not flagged. Pads of one taxel (the strain-gauge
//! bridge) have no neighbours and are never flagged. Gain drift without an offset leaves
//! the rest level in place and is only seen through contact, so rule 3 misses it.
//!
//! The default thresholds were chosen on development seeds 0–7 and the precision and
//! recall per fault kind are measured on seeds 100–119 against the injected truth
//! ([`crate::fault::report::health_runs`], [`crate::fault::report::tune`],
//! [`crate::fault::report::score`]; `cargo run -p tactile-hw --release --example
//! fault_table -- --health`; the numbers are in the crate README).
//!
//! Known limits, visible in those numbers: on pads that read exactly 0 at rest (Weiss
//! WTS and DSA counts below their threshold) a taxel stuck at its rest reading *is* a
//! taxel reading 0, so it is flagged dead (a miss for "stuck"), and a working taxel at the
//! rim of a contact can read 0 while three neighbours are pressed (false "dead" flags,
//! most with the WRT102's few grasp frames). The Barrett simulator's own reversed palm
//! cell (its documented imperfection) is found and counted as a true positive.

use serde::{Deserialize, Serialize};
use tactile_core::{Error, PadSpec, Recording, Result};

use crate::fault::FaultKind;

/// Per-taxel statistics of [`SensorHealth::stats`] (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaxelStats {
    /// Pad index.
    pub pad: usize,
    /// Taxel index in the pad's layout.
    pub taxel: usize,
    /// Standard deviation of the taxel over the frames, in noise units.
    pub own_std: f64,
    /// Standard deviation of the neighbours' mean, in noise units.
    pub neighbour_std: f64,
    /// Frames in which at least three of the neighbours (all, when fewer) read 3 noise
    /// units or more above their rest level (10th percentile): the taxel is surrounded by
    /// contact and, working, would see it too.
    pub surrounded: usize,
    /// Pearson correlation of the taxel with its neighbours' mean (0 when either is
    /// constant).
    pub correlation: f64,
    /// The taxel's value when it is constant (its first value otherwise).
    pub first_value: f64,
    /// True when `first_value` is the pad's zero (`spec.quantize(0)`).
    pub at_zero: bool,
    /// Rest-level shift (10th percentile, last third minus first third), fraction of the
    /// range.
    pub rest_shift: f64,
    /// Median rest-level shift of the neighbours, fraction of the range.
    pub neighbour_rest_shift: f64,
}

/// Thresholds of [`HealthThresholds::classify`] (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HealthThresholds {
    /// Neighbours are active when their mean varies by at least this many noise units.
    pub activity_min: f64,
    /// A taxel is constant when it varies by at most this many noise units.
    pub constant_max: f64,
    /// Dead, stuck and reversed need at least this many surrounded frames
    /// ([`TaxelStats::surrounded`]).
    pub surrounded_min: usize,
    /// Reversed when the correlation with the neighbours is at most minus this.
    pub reversed_corr: f64,
    /// Drift when the rest level moves by at least this fraction of the range more than
    /// the neighbours'.
    pub drift_min: f64,
}

impl Default for HealthThresholds {
    /// Chosen by [`crate::fault::report::tune`] on the development seeds 0–7 (a test
    /// checks it still picks these); scored on seeds 100–119 in the crate README.
    fn default() -> Self {
        Self {
            activity_min: 0.5,
            surrounded_min: 1,
            constant_max: 0.1,
            reversed_corr: 0.3,
            drift_min: 0.01,
        }
    }
}

impl HealthThresholds {
    /// The fault a taxel's statistics point to, if any.
    pub fn classify(&self, s: &TaxelStats) -> Option<FaultKind> {
        let active = s.neighbour_std >= self.activity_min && s.surrounded >= self.surrounded_min;
        if active && s.own_std <= self.constant_max {
            return Some(if s.at_zero {
                FaultKind::Dead
            } else {
                FaultKind::Stuck
            });
        }
        if active && s.correlation <= -self.reversed_corr {
            return Some(FaultKind::Reversed);
        }
        if (s.rest_shift - s.neighbour_rest_shift).abs() >= self.drift_min {
            return Some(FaultKind::Drift);
        }
        None
    }
}

/// One flagged taxel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaxelFlag {
    /// Pad index.
    pub pad: usize,
    /// Taxel index.
    pub taxel: usize,
    /// What the check found.
    pub kind: FaultKind,
}

/// The health check of a device's pads from its recordings.
///
/// ```
/// use tactile_core::{Frame, PadReading, TaxelLayout, PadSpec, SensorSpec, Unit, Recording, Action};
/// use tactile_hw::fault::FaultKind;
/// use tactile_hw::health::SensorHealth;
/// let spec = SensorSpec { model: "m".into(), unit: Unit::Raw, range_min: 0.0, range_max: 100.0,
///     resolution: 1.0, rate_hz: 100.0, noise_std: 0.0 };
/// let pad = PadSpec { name: "p".into(), layout: TaxelLayout::grid(1, 3, 1.0, 1.0, None)?, spec };
/// // a press rising on taxels 0 and 2 while taxel 1 stays at 0
/// let frames = (0..20).map(|t| Frame { time_s: t as f64, pads: vec![PadReading { pad: "p".into(),
///     unit: Unit::Raw, values: vec![t as f64, 0.0, t as f64 + 1.0] }], ..Frame::default() }).collect();
/// let rec = Recording { device: "d".into(), object: None, action: Action::default(), trial: 0, frames };
/// let flags = SensorHealth::default().check(&[pad], &[rec])?;
/// assert_eq!(flags.len(), 1);
/// assert_eq!((flags[0].taxel, flags[0].kind), (1, FaultKind::Dead));
/// # Ok::<(), tactile_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorHealth {
    /// The thresholds.
    pub thresholds: HealthThresholds,
}

fn std(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

fn corr(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n < 2 {
        return 0.0;
    }
    let ma = a[..n].iter().sum::<f64>() / n as f64;
    let mb = b[..n].iter().sum::<f64>() / n as f64;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (x, y) = (a[i] - ma, b[i] - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    if saa <= 0.0 || sbb <= 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

fn p10(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[(s.len() - 1) / 10]
}

fn rest_shift(v: &[f64], span: f64) -> f64 {
    let third = v.len() / 3;
    if third == 0 || span <= 0.0 {
        return 0.0;
    }
    (p10(&v[v.len() - third..]) - p10(&v[..third])) / span
}

impl SensorHealth {
    /// The statistics of every taxel of every pad with at least two taxels.
    ///
    /// # Errors
    /// [`Error::Empty`] for no frame; [`Error::ShapeMismatch`] when a frame does not carry
    /// one reading per pad with the layout's length; [`Error::NonFinite`] for a NaN.
    pub fn stats(&self, pads: &[PadSpec], recordings: &[Recording]) -> Result<Vec<TaxelStats>> {
        let frames: Vec<_> = recordings.iter().flat_map(|r| &r.frames).collect();
        if frames.is_empty() {
            return Err(Error::Empty {
                what: "recordings for the health check".into(),
            });
        }
        let mut out = Vec::new();
        for (p, pad) in pads.iter().enumerate() {
            let n = pad.layout.len();
            let mut series = vec![Vec::with_capacity(frames.len()); n];
            for (i, f) in frames.iter().enumerate() {
                let r = f.pads.get(p).ok_or_else(|| {
                    Error::shape(format!("pads of frame {i}"), pads.len(), f.pads.len())
                })?;
                if r.values.len() != n {
                    return Err(Error::shape(
                        format!("values of pad `{}` in frame {i}", pad.name),
                        n,
                        r.values.len(),
                    ));
                }
                for (k, &v) in r.values.iter().enumerate() {
                    if !v.is_finite() {
                        return Err(Error::NonFinite {
                            what: format!("pad `{}`", pad.name),
                            row: i,
                            col: k,
                            value: v,
                        });
                    }
                    series[k].push(v);
                }
            }
            if n < 2 {
                continue;
            }
            let spec = &pad.spec;
            let scale = spec.noise_std.max(spec.resolution).max(1e-12);
            let span = spec.range_max - spec.range_min;
            let zero = spec.quantize(0.0);
            let shifts: Vec<f64> = series.iter().map(|s| rest_shift(s, span)).collect();
            let cells = &pad.layout.cells;
            for k in 0..n {
                let mut near: Vec<(f64, usize)> = (0..n)
                    .filter(|&j| j != k)
                    .map(|j| {
                        let d =
                            (cells[j].x_mm - cells[k].x_mm).hypot(cells[j].y_mm - cells[k].y_mm);
                        (d, j)
                    })
                    .collect();
                near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                near.truncate(4);
                let mean: Vec<f64> = (0..frames.len())
                    .map(|i| {
                        near.iter().map(|&(_, j)| series[j][i]).sum::<f64>() / near.len() as f64
                    })
                    .collect();
                let mut nshift: Vec<f64> = near.iter().map(|&(_, j)| shifts[j]).collect();
                nshift.sort_by(f64::total_cmp);
                let need = near.len().min(3);
                let rests: Vec<f64> = near.iter().map(|&(_, j)| p10(&series[j])).collect();
                let surrounded = (0..frames.len())
                    .filter(|&i| {
                        near.iter()
                            .zip(&rests)
                            .filter(|&(&(_, j), &r)| series[j][i] >= r + 3.0 * scale)
                            .count()
                            >= need
                    })
                    .count();
                let first = series[k][0];
                out.push(TaxelStats {
                    pad: p,
                    taxel: k,
                    own_std: std(&series[k]) / scale,
                    neighbour_std: std(&mean) / scale,
                    surrounded,
                    correlation: corr(&series[k], &mean),
                    first_value: first,
                    at_zero: (first - zero).abs() <= spec.resolution.max(1e-12) * 0.5,
                    rest_shift: shifts[k],
                    neighbour_rest_shift: nshift[nshift.len() / 2],
                });
            }
        }
        Ok(out)
    }

    /// The flagged taxels, in pad and layout order.
    ///
    /// # Errors
    /// As [`SensorHealth::stats`].
    pub fn check(&self, pads: &[PadSpec], recordings: &[Recording]) -> Result<Vec<TaxelFlag>> {
        Ok(self
            .stats(pads, recordings)?
            .iter()
            .filter_map(|s| {
                self.thresholds.classify(s).map(|kind| TaxelFlag {
                    pad: s.pad,
                    taxel: s.taxel,
                    kind,
                })
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use tactile_core::{Action, Frame, PadReading, SensorSpec, TaxelLayout, Unit};

    use super::*;

    fn pad(n: usize) -> PadSpec {
        PadSpec {
            name: "p".into(),
            layout: TaxelLayout::grid(1, n, 1.0, 1.0, None).unwrap(),
            spec: SensorSpec {
                model: "m".into(),
                unit: Unit::Raw,
                range_min: 0.0,
                range_max: 100.0,
                resolution: 1.0,
                rate_hz: 10.0,
                noise_std: 0.0,
            },
        }
    }

    fn rec(rows: Vec<Vec<f64>>) -> Recording {
        Recording {
            device: "d".into(),
            object: None,
            action: Action::default(),
            trial: 0,
            frames: rows
                .into_iter()
                .enumerate()
                .map(|(t, values)| Frame {
                    time_s: t as f64,
                    pads: vec![PadReading {
                        pad: "p".into(),
                        unit: Unit::Raw,
                        values,
                    }],
                    ..Frame::default()
                })
                .collect(),
        }
    }

    #[test]
    fn edge_cases_are_typed_errors_or_no_flags() {
        let h = SensorHealth::default();
        assert!(matches!(h.check(&[pad(3)], &[]), Err(Error::Empty { .. })));
        assert!(matches!(
            h.check(&[pad(3)], &[rec(vec![vec![1.0, 2.0]])]),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            h.check(&[pad(3)], &[rec(vec![vec![1.0, f64::NAN, 2.0]])]),
            Err(Error::NonFinite { .. })
        ));
        // one frame, constant pad, one-taxel pad: nothing can be judged
        assert!(
            h.check(&[pad(3)], &[rec(vec![vec![1.0, 2.0, 3.0]])])
                .unwrap()
                .is_empty()
        );
        assert!(
            h.check(&[pad(3)], &[rec(vec![vec![5.0; 3]; 30])])
                .unwrap()
                .is_empty()
        );
        assert!(
            h.check(&[pad(1)], &[rec(vec![vec![5.0]; 30])])
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn flags_each_kind_on_a_synthetic_press() {
        let press = |t: usize| ((t % 10) as f64) * 5.0;
        let h = SensorHealth::default();
        let kinds = |rows: Vec<Vec<f64>>| -> Vec<(usize, FaultKind)> {
            h.check(&[pad(4)], &[rec(rows)])
                .unwrap()
                .into_iter()
                .map(|f| (f.taxel, f.kind))
                .collect()
        };
        let rows = |f: &dyn Fn(usize) -> f64| -> Vec<Vec<f64>> {
            (0..60)
                .map(|t| vec![press(t), f(t), press(t) + 1.0, press(t) + 2.0])
                .collect()
        };
        assert_eq!(kinds(rows(&|_| 0.0)), vec![(1, FaultKind::Dead)]);
        assert_eq!(kinds(rows(&|_| 7.0)), vec![(1, FaultKind::Stuck)]);
        assert_eq!(
            kinds(rows(&|t| 100.0 - press(t))),
            vec![(1, FaultKind::Reversed)]
        );
        assert_eq!(
            kinds(rows(&|t| press(t) + t as f64 / 2.0)),
            vec![(1, FaultKind::Drift)]
        );
        assert!(kinds(rows(&|t| press(t) + 0.5)).is_empty());
    }
}
