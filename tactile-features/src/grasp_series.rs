//! Preprocessing of one squeeze's time series (paper 3, the Barrett Hand thesis, §3.2 and
//! §4.5): the moment of first contact, truncation, the per-taxel baseline of the last 100
//! samples before contact, active taxels above 130 % of it, calibration, the object's
//! compression from the fingers' distance to the palm, and the total pressure over the
//! taxels' areas.
//!
//! A squeeze is a `T × C` array (time × channels, one row per published frame), the way
//! [`tactile_core::SequenceDataset`] holds it; the functions take the columns they need
//! (`cells` for taxels, `channels` for torques) so one recording can hold taxels, joints and
//! torques side by side.
//!
//! | thesis | here |
//! |---|---|
//! | §3.2.1: "the user clicks … where the gripper first touched the object" | [`detect_contact`] on a whole [`Recording`] (automatic; the thesis found it "rather difficult, if not impossible" by hand-made rules, so it is scored against the simulator's true contact time below, not assumed right); the older single-threshold [`detect_onset`] / [`detect_onset_from`] with [`motion_start`] on a `T × C` array; [`truncate`] for a given `t0` |
//! | §3.2.1: "an average of each individual taxel is computed from the last 100 samples before the first contact" (recent samples, because of the thermal drift) | [`baseline`] (`window` = [`BASELINE_WINDOW`]) |
//! | §3.2.1: "a taxel is considered active when it crosses 130 % of the average value before the first contact"; "the average value is subtracted"; the reversed taxel is ignored in the detection but kept as data | [`active_cells`] (`ratio` = [`ACTIVE_RATIO`], `ignore`), [`calibrate`] |
//! | eq. (3.1): `c(t) = |d(t) − d(t0)|` | [`compression`] |
//! | eqs. (4.1)–(4.3): `F = Σ p·S`, `S = Σ S`, `p = F / S` | [`total_pressure`] |
//!
//! "Crosses" is read as *at some time after `t0`*: a taxel is active when any of its
//! truncated values exceeds `ratio · baseline`. For a baseline ≤ 0 (an uncalibrated cell can
//! idle at or below zero) "130 % of it" would lie *below* the baseline; the threshold is then
//! `baseline + (ratio − 1)·|baseline|`, which equals `ratio · baseline` for every positive
//! baseline and stays above the baseline otherwise.
//!
//! ## First contact: [`detect_contact`]
//!
//! What the signals of a closing Barrett Hand can tell (the simulator's physics,
//! `tactile-hw/src/barrett/sim.rs`, looked at on its recordings before anything was tuned):
//! - the fingers are velocity-controlled: a base joint keeps exactly its commanded speed
//!   until the TorqueSwitch blocks it (1.8 N·m of contact torque) or the foam densifies, so
//!   a joint-velocity deficit only appears late (20–450 frames after contact on foams) —
//!   it is a cue, but rarely the first one;
//! - the fingertip torque (0.04 N·m steps) and the pads see the force, which on a foam
//!   starts at zero and grows with the indentation, so the errors are mostly a *lag*: in
//!   frames it falls with the speed (configuration 1 on the development seeds: median 35,
//!   17, 10 frames at 0.3, 0.6, 1.2 rad/s), i.e. a nearly constant ≈ 0.05–0.06 rad of finger
//!   travel before the force leaves the torque step and the taxels' noise;
//! - the Table 2.5 objects (soft too, with argued materials, in the simulator) are on
//!   average stiffer than the foams and are found sooner.
//!
//! The rule: per finger, one-sided CUSUMs of the fingertip torque, of every taxel of its pad
//! and the palm's, and of each pad as a whole (the palm's load spreads over every cell under
//! the block), each standardised against its own free-motion reference (the first 40 frames
//! after the motion starts, plus the 200 rest frames before it for the pads); a single
//! value far above the reference fires at once; plus the base-stall cue. The CUSUM's change
//! point (the frame after its statistic last left zero) is the estimate; the earliest cue
//! of any finger wins.
//!
//! Chosen on development seeds 0–4 only (`tests/onset_scoring.rs`, ignored sweep): the
//! setting with the smallest median |error| among those with at most 0.5 % (6 of 1275)
//! false early detections. Rejected there: extrapolating the rise back to the reference
//! level with a fitted line (foam median 174 frames: the rises are too slow and curved); a
//! more sensitive whole-pad CUSUM (allowance 1 σ: 25 early detections of 1275); a torque
//! allowance of 0.5 σ (median 17 but 62 early). Development: all median 20 (100 ms), p90 59
//! (295 ms), no miss, 6 early; foams median 26, p90 69; objects median 8, p90 28.
//!
//! Held-out seeds 100–104 (different foam samples, sensor offsets, noise and placements;
//! the same 20 foams + 9 objects × 3 configurations × 3 speeds, the two large dice skip the
//! lateral configuration; 200 Hz, 5 ms per frame; |error| = |detected − true| frames,
//! "early" = more than 10 frames before the true contact):
//!
//! | squeezes | n | median \|error\| | p90 \|error\| | missed | early > 50 ms |
//! |---|---|---|---|---|---|
//! | all | 1275 | 20 (100 ms) | 67 (335 ms) | 0 | 8 |
//! | foams | 900 | 27 (135 ms) | 72 (360 ms) | 0 | 4 |
//! | Table 2.5 objects | 375 | 8 (40 ms) | 31 (155 ms) | 0 | 4 |
//! | config 1 Slow | 145 | 37 (185 ms) | 83 (415 ms) | 0 | 2 |
//! | config 1 Medium | 145 | 16 (80 ms) | 43 (215 ms) | 0 | 3 |
//! | config 1 Fast | 145 | 11 (55 ms) | 24 (120 ms) | 0 | 1 |
//! | config 2 Slow | 145 | 55 (275 ms) | 94 (470 ms) | 0 | 1 |
//! | config 2 Medium | 145 | 17 (85 ms) | 46 (230 ms) | 0 | 0 |
//! | config 2 Fast | 145 | 14 (70 ms) | 26 (130 ms) | 0 | 1 |
//! | config 3 Slow | 135 | 18 (90 ms) | 40 (200 ms) | 0 | 0 |
//! | config 3 Medium | 135 | 44 (220 ms) | 85 (425 ms) | 0 | 0 |
//! | config 3 Fast | 135 | 23 (115 ms) | 40 (200 ms) | 0 | 0 |
//!
//! Honesty note: the held-out seeds were run twice on this simulator. The parameters were
//! first chosen on an earlier simulator (rigid 1 MPa objects, no placement jitter); on the
//! current one they scored median 22, p90 72, 1 early on the held-out seeds; the sweep was
//! then redone on the development seeds only, which moved the torque CUSUM to the numbers
//! above (median 20, p90 67, but 8 early instead of 1).
//!
//! Configuration 3 (lateral) at 0.6 rad/s is worse than at 0.3 rad/s: at 0.3 rad/s the
//! palm's whole-pad cue wins (the palm integrates long enough), faster the fingertip torque
//! does, later. The action's speed (the stall cue's free-motion velocity) changes nothing
//! on this grid: without it the held-out numbers are the same. The single-threshold
//! [`detect_onset_from`] scored median 89 frames with 295 of 900 foam squeezes missed on the
//! development seeds (earlier simulator). A normal test (`tests/onset_scoring.rs`) fails when
//! one held-out seed passes documented bounds (median 25, p90 100, 1 miss, 4 early; objects
//! median 15, p90 45; seed 100 scores 19, 69, 0, 1; 7, 23).
//!
//! Complexity: every function is one pass over the rows it reads, O(T · C).
//!
//! ```
//! use ndarray::array;
//! use tactile_features::grasp_series::{active_cells, baseline, detect_onset, OnsetParams};
//! // 2 taxels: idle at 10 and 4, the first rises at t = 6
//! let x = array![[10., 4.], [10., 4.], [10., 4.], [10., 4.], [10., 4.], [10., 4.],
//!                [20., 4.], [30., 4.], [40., 4.], [50., 4.]];
//! let on = detect_onset(x.view(), &[0, 1], &OnsetParams { idle: 4, hold: 2, ..OnsetParams::default() }).unwrap();
//! assert_eq!(on, 6);
//! let b = baseline(x.view(), &[0, 1], on, 100).unwrap();
//! assert_eq!(b, vec![10.0, 4.0]);
//! assert_eq!(active_cells(x.view(), &[0, 1], &b, on, 1.3, &[]).unwrap(), vec![true, false]);
//! ```

use ndarray::{Array2, ArrayView1, ArrayView2, Axis, Slice};
use serde::{Deserialize, Serialize};
use tactile_core::{Error, Recording, Result};

/// Samples before contact the baseline averages (§3.2.1).
pub const BASELINE_WINDOW: usize = 100;
/// A taxel is active above this multiple of its baseline (§3.2.1).
pub const ACTIVE_RATIO: f64 = 1.3;

fn check_finite(x: ArrayView2<'_, f64>, cols: &[usize], what: &str) -> Result<()> {
    if x.nrows() == 0 {
        return Err(Error::Empty {
            what: format!("{what} (no time step)"),
        });
    }
    if cols.is_empty() {
        return Err(Error::Empty {
            what: format!("channel list of {what}"),
        });
    }
    if let Some(&c) = cols.iter().find(|&&c| c >= x.ncols()) {
        return Err(Error::param(
            "channel",
            c,
            format!("{what} has {} channels", x.ncols()),
        ));
    }
    for (t, row) in x.rows().into_iter().enumerate() {
        for &c in cols {
            if !row[c].is_finite() {
                return Err(Error::NonFinite {
                    what: what.into(),
                    row: t,
                    col: c,
                    value: row[c],
                });
            }
        }
    }
    Ok(())
}

/// Settings of [`detect_onset`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OnsetParams {
    /// Leading samples taken as idle (the hand moving in air), ≥ 2; at 200 Hz the default 40
    /// is 0.2 s.
    pub idle: usize,
    /// A channel leaves idle when it is more than `k` noise levels from its idle median, > 0.
    pub k: f64,
    /// … for this many consecutive samples, ≥ 1 (the pads refresh at about 25 Hz and publish
    /// at 200 Hz, so one fresh value repeats about 8 times: a single sample is one reading).
    pub hold: usize,
    /// Smallest noise level, in the channel's unit (a stale, repeated idle signal has a
    /// median absolute deviation of 0), ≥ 0.
    pub min_noise: f64,
}

impl Default for OnsetParams {
    fn default() -> Self {
        Self {
            idle: 40,
            k: 6.0,
            hold: 8,
            min_noise: 1e-3,
        }
    }
}

/// The first time step at which any of `channels` leaves its idle level for good: more than
/// `k` noise levels (1.4826 × the median absolute deviation of the first `idle` samples,
/// at least `min_noise`) from the idle median for `hold` consecutive samples. Returns the
/// first sample of that run.
///
/// Defaults are a first reasoned choice (0.2 s of idle, 6 σ, one pad refresh period). Scored
/// against the Barrett simulator it is not good (module docs: median 89 frames, a third of
/// the foam squeezes missed); for a whole recording use [`detect_contact`].
///
/// # Errors
/// [`Error::Empty`] / [`Error::InvalidParam`] / [`Error::NonFinite`] for an empty series, no
/// channel, a channel out of range, non-finite values or bad settings; [`Error::InvalidParam`]
/// when the series is not longer than the idle window or no channel ever leaves idle ("no
/// contact").
pub fn detect_onset(x: ArrayView2<'_, f64>, channels: &[usize], p: &OnsetParams) -> Result<usize> {
    detect_onset_from(x, channels, 0, p)
}

/// [`detect_onset`] with the idle window starting at row `from` instead of 0: the first
/// `idle` rows from `from` on are the reference. Use the start of the closing motion
/// ([`motion_start`]): the Barrett Hand's fingertip torque sensors idle at a different level
/// for every speed (thesis §3.2.1), so a reference taken while the hand rests flags the
/// start of the motion, not the contact.
///
/// # Errors
/// As [`detect_onset`]; [`Error::InvalidParam`] when fewer than `idle + 1` rows follow `from`.
pub fn detect_onset_from(
    x: ArrayView2<'_, f64>,
    channels: &[usize],
    from: usize,
    p: &OnsetParams,
) -> Result<usize> {
    check_finite(x, channels, "the squeeze")?;
    if p.idle < 2
        || p.hold == 0
        || !(p.k > 0.0 && p.k.is_finite())
        || !(p.min_noise.is_finite() && p.min_noise >= 0.0)
    {
        return Err(Error::param(
            "onset",
            format!("{p:?}"),
            "needs idle ≥ 2, hold ≥ 1, k > 0 and min_noise ≥ 0",
        ));
    }
    let n = x.nrows();
    if n <= from.saturating_add(p.idle) {
        return Err(Error::param(
            "idle",
            p.idle,
            format!(
                "the squeeze has {n} samples: not longer than the idle window starting at {from}"
            ),
        ));
    }
    let mut best: Option<usize> = None;
    for &c in channels {
        let col = x.column(c);
        let (med, mad) = median_mad(col.slice_axis(Axis(0), Slice::from(from..from + p.idle)));
        let noise = (1.4826 * mad).max(p.min_noise);
        let mut run = 0;
        for t in from + p.idle..n {
            if (col[t] - med).abs() > p.k * noise {
                run += 1;
                if run == p.hold {
                    let start = t + 1 - p.hold;
                    best = Some(best.map_or(start, |b: usize| b.min(start)));
                    break;
                }
            } else {
                run = 0;
            }
        }
    }
    best.ok_or_else(|| {
        Error::param(
            "squeeze",
            "no onset",
            "no channel leaves its idle level (no contact)",
        )
    })
}

/// The first row at which any of `joints` differs from row 0 by more than `tol` (the start
/// of the closing motion), or `None` when the joints never move.
///
/// # Errors
/// As [`detect_onset`] for the series and channels; [`Error::InvalidParam`] for a negative
/// or non-finite `tol`.
pub fn motion_start(x: ArrayView2<'_, f64>, joints: &[usize], tol: f64) -> Result<Option<usize>> {
    check_finite(x, joints, "the squeeze")?;
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(Error::param("tol", tol, "must be finite and ≥ 0"));
    }
    Ok((0..x.nrows()).find(|&t| joints.iter().any(|&j| (x[[t, j]] - x[[0, j]]).abs() > tol)))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

fn median_mad(x: ArrayView1<'_, f64>) -> (f64, f64) {
    let mut v: Vec<f64> = x.iter().copied().collect();
    let med = median(&mut v);
    let mut dev: Vec<f64> = x.iter().map(|&a| (a - med).abs()).collect();
    (med, median(&mut dev))
}

/// The rows from `t0` on (the squeeze after first contact).
///
/// # Errors
/// [`Error::InvalidParam`] when `t0` is not a row of `x`.
pub fn truncate(x: ArrayView2<'_, f64>, t0: usize) -> Result<Array2<f64>> {
    if t0 >= x.nrows() {
        return Err(Error::param(
            "t0",
            t0,
            format!("the squeeze has {} samples", x.nrows()),
        ));
    }
    Ok(x.slice_axis(Axis(0), Slice::from(t0..)).to_owned())
}

/// Per cell, the mean of the last `window` samples before `t0` (fewer when the squeeze starts
/// later than `window` samples before contact; §3.2.1 uses 100).
///
/// # Errors
/// As [`detect_onset`] for the series; [`Error::InvalidParam`] for `t0 = 0` (no sample
/// before contact), `t0` past the end, or `window = 0`.
pub fn baseline(
    x: ArrayView2<'_, f64>,
    cells: &[usize],
    t0: usize,
    window: usize,
) -> Result<Vec<f64>> {
    check_finite(x, cells, "the squeeze")?;
    if window == 0 {
        return Err(Error::param(
            "window",
            0,
            "the baseline needs at least one sample",
        ));
    }
    if t0 == 0 || t0 > x.nrows() {
        return Err(Error::param(
            "t0",
            t0,
            format!(
                "the baseline needs samples before contact: t0 must be in 1..={}",
                x.nrows()
            ),
        ));
    }
    let start = t0.saturating_sub(window);
    let rows = x.slice_axis(Axis(0), Slice::from(start..t0));
    let n = (t0 - start) as f64;
    Ok(cells.iter().map(|&c| rows.column(c).sum() / n).collect())
}

/// Which cells are active (§3.2.1): some value from `t0` on exceeds
/// `baseline + (ratio − 1)·|baseline|` (= `ratio · baseline` for a positive baseline; module
/// docs). Cells listed in `ignore` (indices into `cells`, e.g. the reversed taxel) are never
/// active.
///
/// # Errors
/// As [`baseline`]; [`Error::ShapeMismatch`] when `base` has another length than `cells`;
/// [`Error::InvalidParam`] for `ratio < 1` or an `ignore` index out of range.
pub fn active_cells(
    x: ArrayView2<'_, f64>,
    cells: &[usize],
    base: &[f64],
    t0: usize,
    ratio: f64,
    ignore: &[usize],
) -> Result<Vec<bool>> {
    check_finite(x, cells, "the squeeze")?;
    if base.len() != cells.len() {
        return Err(Error::shape("baseline", cells.len(), base.len()));
    }
    if !(ratio >= 1.0 && ratio.is_finite()) {
        return Err(Error::param("ratio", ratio, "must be a finite value ≥ 1"));
    }
    if let Some(&i) = ignore.iter().find(|&&i| i >= cells.len()) {
        return Err(Error::param(
            "ignore",
            i,
            format!("there are {} cells", cells.len()),
        ));
    }
    if t0 >= x.nrows() {
        return Err(Error::param(
            "t0",
            t0,
            format!("the squeeze has {} samples", x.nrows()),
        ));
    }
    Ok(cells
        .iter()
        .zip(base)
        .enumerate()
        .map(|(i, (&c, &b))| {
            if ignore.contains(&i) {
                return false;
            }
            let thr = b + (ratio - 1.0) * b.abs();
            x.column(c).iter().skip(t0).any(|&v| v > thr)
        })
        .collect())
}

/// `x[:, cells] − base` (calibrated cells reading about zero when inactive), `T × cells`.
///
/// # Errors
/// As [`active_cells`] for the shapes and values.
pub fn calibrate(x: ArrayView2<'_, f64>, cells: &[usize], base: &[f64]) -> Result<Array2<f64>> {
    check_finite(x, cells, "the squeeze")?;
    if base.len() != cells.len() {
        return Err(Error::shape("baseline", cells.len(), base.len()));
    }
    Ok(Array2::from_shape_fn((x.nrows(), cells.len()), |(t, j)| {
        x[[t, cells[j]]] - base[j]
    }))
}

/// Eq. (3.1): `c(t) = |d(t) − d(t0)|` for `t ≥ t0`, with `d` the fingers' distance to the
/// palm along the palm normal (from forward kinematics, lateral configuration).
///
/// # Errors
/// [`Error::Empty`], [`Error::NonFinite`], or `t0` out of range.
pub fn compression(d: &[f64], t0: usize) -> Result<Vec<f64>> {
    if d.is_empty() {
        return Err(Error::Empty {
            what: "distance series".into(),
        });
    }
    if let Some((i, &v)) = d.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            what: "distance series".into(),
            row: i,
            col: 0,
            value: v,
        });
    }
    if t0 >= d.len() {
        return Err(Error::param(
            "t0",
            t0,
            format!("the series has {} samples", d.len()),
        ));
    }
    Ok(d[t0..].iter().map(|&v| (v - d[t0]).abs()).collect())
}

/// Eqs. (4.1)–(4.3): per time step the total force `Σ p·S` over the cells and the total
/// pressure `Σ p·S / Σ S`, with `areas` the cells' surfaces (cm², pressures N/cm²: force in
/// N). Returns `(force, pressure)` per row.
///
/// # Errors
/// As [`calibrate`]; [`Error::InvalidParam`] for a non-positive or non-finite area.
pub fn total_pressure(
    x: ArrayView2<'_, f64>,
    cells: &[usize],
    areas: &[f64],
) -> Result<Vec<(f64, f64)>> {
    check_finite(x, cells, "the squeeze")?;
    if areas.len() != cells.len() {
        return Err(Error::shape("cell areas", cells.len(), areas.len()));
    }
    if let Some(&a) = areas.iter().find(|a| !(**a > 0.0 && a.is_finite())) {
        return Err(Error::param(
            "area",
            a,
            "cell areas must be positive and finite",
        ));
    }
    let s: f64 = areas.iter().sum();
    Ok(x.rows()
        .into_iter()
        .map(|row| {
            let f: f64 = cells.iter().zip(areas).map(|(&c, &a)| row[c] * a).sum();
            (f, f / s)
        })
        .collect())
}

// ---------------------------------------------------------------------------------------
// Contact onset from a whole recording (torques, joints, pads): `detect_contact`.
// ---------------------------------------------------------------------------------------

/// Where one finger's signals are in a [`Recording`]'s frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct FingerChannels {
    /// Index of the finger's base (proximal) joint in [`tactile_core::Frame::joint_positions`].
    pub base_joint: usize,
    /// Index of its fingertip torque in [`tactile_core::Frame::joint_torques`] (`None`: not measured).
    pub tip_torque: Option<usize>,
    /// Index of the pad on its distal link in [`tactile_core::Frame::pads`] (`None`: no pad).
    pub pad: Option<usize>,
}

/// The channels [`detect_contact`] reads: one entry per finger, plus pads every finger's
/// contact can load (a palm).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct HandLayout {
    /// The fingers.
    pub fingers: Vec<FingerChannels>,
    /// Pads loaded by any finger's contact (the palm), indices into [`tactile_core::Frame::pads`].
    pub shared_pads: Vec<usize>,
}

impl HandLayout {
    /// The Barrett Hand BH8-282 as its ROS driver publishes it (paper 3): joints in
    /// `/joint_states` order (F1 spread, base, tip; F2 spread, base, tip; F3 base, tip), the
    /// efforts of the tips at 2, 5, 7, pads `palm, finger1, finger2, finger3`. Checked
    /// against `tactile_hw::barrett` in `tests/onset_scoring.rs`.
    pub fn barrett() -> Self {
        let finger = |base_joint: usize, tip: usize, pad: usize| FingerChannels {
            base_joint,
            tip_torque: Some(tip),
            pad: Some(pad),
        };
        Self {
            fingers: vec![finger(1, 2, 1), finger(4, 5, 2), finger(6, 7, 3)],
            shared_pads: vec![0],
        }
    }
}

/// Settings of [`detect_contact`] (defaults chosen on the Barrett simulator's development
/// seeds; module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactParams {
    /// Samples from the start of the motion that are free motion (the reference of every
    /// channel), ≥ 4.
    pub reference: usize,
    /// Samples of the rest before the motion added to the pads' reference (the pads do not
    /// feel the motion; more samples, a better noise estimate).
    pub rest: usize,
    /// A joint has moved when it is more than this from its first value, rad, ≥ 0.
    pub motion_tol_rad: f64,
    /// CUSUM allowance of a taxel, in noise levels, > 0.
    pub pad_k: f64,
    /// CUSUM alarm level of a taxel, in noise levels · samples, > 0.
    pub pad_h: f64,
    /// A taxel this many noise levels above its reference fires at once (a stiff object
    /// loads the pad within a sample, and the hand may stop a few frames later), > 0.
    pub pad_jump: f64,
    /// Smallest noise level of a taxel, in the pad's unit, > 0.
    pub pad_min_noise: f64,
    /// CUSUM allowance of a whole pad (the sum of its taxels' standardised rises over
    /// √cells: a load spread over many cells, as on the palm under a block), > 0.
    pub pad_sum_k: f64,
    /// CUSUM alarm level of a whole pad, > 0.
    pub pad_sum_h: f64,
    /// CUSUM allowance of a fingertip torque, in noise levels, > 0.
    pub torque_k: f64,
    /// CUSUM alarm level of a fingertip torque, > 0.
    pub torque_h: f64,
    /// A fingertip torque this many noise levels above its reference fires at once, > 0.
    pub torque_jump: f64,
    /// Smallest noise level of a fingertip torque, N·m, > 0 (a quantised idle torque can
    /// read one value throughout).
    pub torque_min_noise_nm: f64,
    /// A base joint stalls when its velocity falls below this fraction of the free-motion
    /// velocity, in (0, 1) …
    pub stall_fraction: f64,
    /// … for this many consecutive samples, ≥ 1.
    pub stall_hold: usize,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            reference: 40,
            rest: 200,
            motion_tol_rad: 1e-6,
            pad_k: 2.0,
            pad_h: 160.0,
            pad_jump: 12.0,
            pad_min_noise: 0.02,
            pad_sum_k: 1.5,
            pad_sum_h: 80.0,
            torque_k: 0.75,
            torque_h: 40.0,
            torque_jump: 8.0,
            torque_min_noise_nm: 0.0115,
            stall_fraction: 0.5,
            stall_hold: 3,
        }
    }
}

impl ContactParams {
    fn check(&self) -> Result<()> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let ok = self.reference >= 4
            && self.motion_tol_rad.is_finite()
            && self.motion_tol_rad >= 0.0
            && pos(self.pad_k)
            && pos(self.pad_h)
            && pos(self.pad_jump)
            && pos(self.pad_sum_k)
            && pos(self.pad_sum_h)
            && pos(self.torque_jump)
            && pos(self.pad_min_noise)
            && pos(self.torque_k)
            && pos(self.torque_h)
            && pos(self.torque_min_noise_nm)
            && self.stall_fraction > 0.0
            && self.stall_fraction < 1.0
            && self.stall_hold >= 1;
        if ok {
            Ok(())
        } else {
            Err(Error::param(
                "contact",
                format!("{self:?}"),
                "needs reference ≥ 4, stall_hold ≥ 1, stall_fraction in (0, 1), positive CUSUM settings and noise floors, motion_tol_rad ≥ 0",
            ))
        }
    }
}

/// Which signal found the contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactCue {
    /// A taxel rose: `pad` (index into [`tactile_core::Frame::pads`]), `cell`.
    Taxel {
        /// Pad index.
        pad: usize,
        /// Cell index.
        cell: usize,
    },
    /// A whole pad rose (the sum of its taxels' standardised rises), index into
    /// [`tactile_core::Frame::pads`].
    PadSum {
        /// Pad index.
        pad: usize,
    },
    /// A fingertip torque rose (finger index into [`HandLayout::fingers`]).
    TipTorque {
        /// Finger index.
        finger: usize,
    },
    /// A base joint slowed below [`ContactParams::stall_fraction`] of its free motion.
    BaseStall {
        /// Finger index.
        finger: usize,
    },
}

/// The first contact [`detect_contact`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactOnset {
    /// The estimated first-contact frame (the thesis's `t0`).
    pub step: usize,
    /// The frame at which the detector was sure (≥ `step`; what an online detector would
    /// have reported).
    pub alarm_step: usize,
    /// The signal that found it first.
    pub cue: ContactCue,
    /// The first frame of the closing motion.
    pub motion_start: usize,
}

/// One-sided upward CUSUM over `x[from..]` standardised by `(mu, sigma)`: the first alarm
/// `S_t = max(0, S_{t−1} + (x_t − mu)/sigma − k) > h`, as `(change, alarm)` with `change`
/// the sample after the last `S = 0` before the alarm (the CUSUM's change-point estimate).
/// A single value more than `jump` noise levels above `mu` fires at once (change = alarm =
/// that sample).
fn cusum_up(
    x: &[f64],
    from: usize,
    mu: f64,
    sigma: f64,
    k: f64,
    h: f64,
    jump: f64,
) -> Option<(usize, usize)> {
    let inv = 1.0 / sigma;
    let mut s = 0.0f64;
    let mut start = from;
    for (t, &v) in x.iter().enumerate().skip(from) {
        let z = (v - mu) * inv;
        if z > jump {
            return Some((t, t));
        }
        s += z - k;
        if s <= 0.0 {
            s = 0.0;
            start = t + 1;
        } else if s > h {
            return Some((start, t));
        }
    }
    None
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

/// The first contact of a closing hand from what a real recording holds: fingertip
/// torques, base-joint positions and pads (paper 3 §3.2.1 picked it by hand).
///
/// Per finger, three cues, each against its own free-motion reference (the first
/// [`ContactParams::reference`] frames after the motion starts — the Barrett torque sensors
/// idle at another level for every speed — plus, for the pads, the last
/// [`ContactParams::rest`] frames of the rest before it):
/// 1. every taxel of the finger's pad and of the shared pads: a one-sided CUSUM of its
///    standardised rise (noise level: the pad's pooled reference deviation, at least
///    [`ContactParams::pad_min_noise`]);
/// 2. the fingertip torque: the same CUSUM (noise at least the quantisation's
///    [`ContactParams::torque_min_noise_nm`]);
/// 3. the base joint's velocity falling below [`ContactParams::stall_fraction`] of the
///    free-motion velocity (the action's `speed_rad_per_s` times the frame period when
///    given, else the reference's median velocity) for [`ContactParams::stall_hold`] frames:
///    the TorqueSwitch blocking the base link.
///
/// The CUSUM cues give the change point (the sample after the statistic last left zero), the
/// stall cue its first slow frame; the earliest cue of any finger wins.
///
/// Complexity: O(T · C) for T frames and C channels read.
///
/// # Errors
/// [`Error::Empty`] for no frame or a layout without a finger; [`Error::ShapeMismatch`]
/// for a layout index a frame does not have; [`Error::NonFinite`] (row = frame) for a NaN
/// or infinite value read; [`Error::InvalidParam`] named `motion` when no base joint moves,
/// `recording` when fewer than `reference + 1` frames follow the motion start, `contact`
/// when no cue fires (no contact), and for bad settings or speed.
pub fn detect_contact(
    rec: &Recording,
    layout: &HandLayout,
    p: &ContactParams,
    speed_rad_per_s: Option<f64>,
) -> Result<ContactOnset> {
    p.check()?;
    if let Some(v) = speed_rad_per_s
        && !(v.is_finite() && v > 0.0)
    {
        return Err(Error::param(
            "speed_rad_per_s",
            v,
            "must be positive and finite",
        ));
    }
    let n = rec.frames.len();
    if n == 0 {
        return Err(Error::Empty {
            what: format!("recording of {}", rec.device),
        });
    }
    if layout.fingers.is_empty() {
        return Err(Error::Empty {
            what: "finger list of the hand layout".into(),
        });
    }
    let signals = Signals::gather(rec, layout)?;
    // the motion starts at the first frame any base joint left its first value
    let m = (0..n)
        .find(|&t| {
            signals
                .base
                .iter()
                .any(|q| (q[t] - q[0]).abs() > p.motion_tol_rad)
        })
        .ok_or_else(|| {
            Error::param(
                "motion",
                "none",
                "no base joint moves in the recording: it is not a closing motion",
            )
        })?;
    if n < m + p.reference + 1 {
        return Err(Error::param(
            "recording",
            n,
            format!(
                "frames: the motion starts at frame {m}; at least {} frames are needed (the {}-frame free-motion reference and one more)",
                m + p.reference + 1,
                p.reference
            ),
        ));
    }
    let refr = m..m + p.reference;
    let from = m + p.reference;
    let mut best: Option<(usize, usize, ContactCue)> = None;
    let mut offer = |change: usize, alarm: usize, cue: ContactCue| {
        if best.is_none_or(|(c, _, _)| change < c) {
            best = Some((change, alarm, cue));
        }
    };
    // 1. taxels: the pads' reference includes the rest before the motion
    let pad_ref = m.saturating_sub(p.rest)..m + p.reference;
    for (&pad, cells) in signals.pad_ids.iter().zip(&signals.pads) {
        let stats: Vec<(f64, f64)> = cells.iter().map(|c| mean_sd(&c[pad_ref.clone()])).collect();
        let pooled = (stats.iter().map(|(_, s)| s * s).sum::<f64>() / stats.len() as f64).sqrt();
        let sigma = pooled.max(p.pad_min_noise);
        for (cell, (c, (mu, _))) in cells.iter().zip(&stats).enumerate() {
            if let Some((change, alarm)) =
                cusum_up(c, from, *mu, sigma, p.pad_k, p.pad_h, p.pad_jump)
            {
                offer(change, alarm, ContactCue::Taxel { pad, cell });
            }
        }
        // the whole pad: Σ (x − μ) / (σ √cells), standardised like one cell
        let scale = 1.0 / (sigma * (cells.len() as f64).sqrt());
        let mut sum = vec![0.0; n];
        for (c, (mu, _)) in cells.iter().zip(&stats) {
            for (acc, v) in sum.iter_mut().zip(c).skip(from) {
                *acc += (v - mu) * scale;
            }
        }
        if let Some((change, alarm)) = cusum_up(
            &sum,
            from,
            0.0,
            1.0,
            p.pad_sum_k,
            p.pad_sum_h,
            f64::INFINITY,
        ) {
            offer(change, alarm, ContactCue::PadSum { pad });
        }
    }
    // 2. tip torques
    for (finger, tau) in signals.torque.iter().enumerate() {
        let Some(tau) = tau else { continue };
        let (mu, sd) = mean_sd(&tau[refr.clone()]);
        let sigma = sd.max(p.torque_min_noise_nm);
        if let Some((change, alarm)) =
            cusum_up(tau, from, mu, sigma, p.torque_k, p.torque_h, p.torque_jump)
        {
            offer(change, alarm, ContactCue::TipTorque { finger });
        }
    }
    // 3. base stalls
    let dt = if n > 1 {
        (rec.frames[n - 1].time_s - rec.frames[0].time_s) / (n - 1) as f64
    } else {
        0.0
    };
    for (finger, q) in signals.base.iter().enumerate() {
        let mut v0 = match speed_rad_per_s {
            Some(s) if dt > 0.0 => s * dt,
            _ => {
                let mut v: Vec<f64> = (m + 1..m + p.reference).map(|t| q[t] - q[t - 1]).collect();
                median(&mut v)
            }
        };
        if v0 <= 0.0 {
            // this finger did not close (or opened): no stall cue
            continue;
        }
        v0 *= p.stall_fraction;
        let mut run = 0;
        for t in from..n {
            if q[t] - q[t - 1] < v0 {
                run += 1;
                if run == p.stall_hold {
                    let change = t + 1 - p.stall_hold;
                    offer(change, t, ContactCue::BaseStall { finger });
                    break;
                }
            } else {
                run = 0;
            }
        }
    }
    let (step, alarm_step, cue) = best.ok_or_else(|| {
        Error::param(
            "contact",
            "none",
            "no taxel, fingertip torque or base joint left its free-motion level (no contact)",
        )
    })?;
    Ok(ContactOnset {
        step,
        alarm_step,
        cue,
        motion_start: m,
    })
}

/// The channels of one recording as time columns.
struct Signals {
    base: Vec<Vec<f64>>,
    torque: Vec<Option<Vec<f64>>>,
    pad_ids: Vec<usize>,
    /// Per pad, per cell, the time column.
    pads: Vec<Vec<Vec<f64>>>,
}

impl Signals {
    fn gather(rec: &Recording, layout: &HandLayout) -> Result<Self> {
        let n = rec.frames.len();
        let first = &rec.frames[0];
        let mut pad_ids: Vec<usize> = layout
            .fingers
            .iter()
            .filter_map(|f| f.pad)
            .chain(layout.shared_pads.iter().copied())
            .collect();
        pad_ids.sort_unstable();
        pad_ids.dedup();
        let need_j = layout
            .fingers
            .iter()
            .map(|f| f.base_joint)
            .max()
            .unwrap_or(0)
            + 1;
        let need_t = layout
            .fingers
            .iter()
            .filter_map(|f| f.tip_torque)
            .max()
            .map_or(0, |t| t + 1);
        let need_p = pad_ids.last().map_or(0, |p| p + 1);
        let widths: Vec<usize> = pad_ids
            .iter()
            .map(|&p| first.pads.get(p).map_or(0, |r| r.values.len()))
            .collect();
        let mut base = vec![Vec::with_capacity(n); layout.fingers.len()];
        let mut torque: Vec<Option<Vec<f64>>> = layout
            .fingers
            .iter()
            .map(|f| f.tip_torque.map(|_| Vec::with_capacity(n)))
            .collect();
        let mut pads: Vec<Vec<Vec<f64>>> = widths
            .iter()
            .map(|&w| vec![Vec::with_capacity(n); w])
            .collect();
        let bad = |t: usize, col: usize, value: f64, what: &str| Error::NonFinite {
            what: format!("{what} of the recording"),
            row: t,
            col,
            value,
        };
        for (t, f) in rec.frames.iter().enumerate() {
            if f.joint_positions.len() < need_j
                || f.joint_torques.len() < need_t
                || f.pads.len() < need_p
            {
                return Err(Error::shape(
                    format!("frame {t} (joints, torques, pads) for the hand layout"),
                    format!("at least ({need_j}, {need_t}, {need_p})"),
                    format!(
                        "({}, {}, {})",
                        f.joint_positions.len(),
                        f.joint_torques.len(),
                        f.pads.len()
                    ),
                ));
            }
            for (k, fc) in layout.fingers.iter().enumerate() {
                let q = f.joint_positions[fc.base_joint];
                if !q.is_finite() {
                    return Err(bad(t, fc.base_joint, q, "joint positions"));
                }
                base[k].push(q);
                if let (Some(j), Some(col)) = (fc.tip_torque, torque[k].as_mut()) {
                    let v = f.joint_torques[j];
                    if !v.is_finite() {
                        return Err(bad(t, j, v, "joint torques"));
                    }
                    col.push(v);
                }
            }
            for ((&p, &w), cols) in pad_ids.iter().zip(&widths).zip(pads.iter_mut()) {
                let vals = &f.pads[p].values;
                if vals.len() != w {
                    return Err(Error::shape(
                        format!("cells of pad {p} in frame {t}"),
                        w,
                        vals.len(),
                    ));
                }
                for (c, (&v, col)) in vals.iter().zip(cols.iter_mut()).enumerate() {
                    if !v.is_finite() {
                        return Err(bad(t, c, v, &format!("pad {p}")));
                    }
                    col.push(v);
                }
            }
        }
        Ok(Self {
            base,
            torque,
            pad_ids,
            pads,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array2, Axis, Slice, array};

    /// idle noise ±0.1 around 5, stale (each value repeated 8 times), contact at 120 rising 0.5
    /// per sample
    fn squeeze() -> Array2<f64> {
        Array2::from_shape_fn((300, 3), |(t, c)| {
            let fresh = t / 8 * 8;
            let noise = 0.1 * (((fresh * 7919 + c * 104_729) % 13) as f64 / 6.0 - 1.0);
            let base = 5.0 + c as f64;
            let rise = if c < 2 && t >= 120 {
                0.5 * (t - 120) as f64 + 1.0
            } else {
                0.0
            };
            base + noise + rise
        })
    }

    #[test]
    fn onset_is_found_near_the_true_contact_on_stale_noisy_idle() {
        let x = squeeze();
        let on = detect_onset(x.view(), &[0, 1, 2], &OnsetParams::default()).unwrap();
        assert!((118..=124).contains(&on), "onset {on}");
        // the idle-only channel alone never leaves idle: "no contact"
        let err = detect_onset(x.view(), &[2], &OnsetParams::default()).unwrap_err();
        assert!(err.to_string().contains("no contact"), "{err}");
    }

    #[test]
    fn baseline_uses_the_last_window_before_contact() {
        let x = array![[1.0], [2.0], [3.0], [4.0], [100.0]];
        assert_eq!(baseline(x.view(), &[0], 4, 2).unwrap(), vec![3.5]);
        assert_eq!(baseline(x.view(), &[0], 4, 100).unwrap(), vec![2.5]);
        assert!(baseline(x.view(), &[0], 0, 100).is_err());
        assert!(baseline(x.view(), &[0], 6, 100).is_err());
        assert!(baseline(x.view(), &[0], 2, 0).is_err());
        assert!(baseline(x.view(), &[3], 2, 1).is_err());
    }

    #[test]
    fn active_threshold_is_130_percent_and_ignores_listed_cells() {
        let x = array![[10.0, -2.0, 10.0], [12.9, -1.0, 10.0], [13.1, -1.5, 20.0]];
        let b = vec![10.0, -2.0, 10.0];
        // cell 0 crosses 13 at t = 2; cell 1's threshold is -2 + 0.3·2 = -1.4: -1.0 at t = 1
        // is before t0 = 2 and -1.5 after it stays below; cell 2 crosses but is ignored
        assert_eq!(
            active_cells(x.view(), &[0, 1, 2], &b, 2, 1.3, &[2]).unwrap(),
            vec![true, false, false]
        );
        assert_eq!(
            active_cells(x.view(), &[0, 1, 2], &b, 1, 1.3, &[]).unwrap(),
            vec![true, true, true]
        );
        assert!(active_cells(x.view(), &[0, 1], &b, 1, 1.3, &[]).is_err());
        assert!(active_cells(x.view(), &[0, 1, 2], &b, 1, 0.9, &[]).is_err());
        assert!(active_cells(x.view(), &[0, 1, 2], &b, 1, 1.3, &[3]).is_err());
    }

    #[test]
    fn calibration_compression_and_total_pressure() {
        let x = array![[1.0, 2.0], [3.0, 6.0]];
        assert_eq!(
            calibrate(x.view(), &[1, 0], &[2.0, 1.0]).unwrap(),
            array![[0.0, 0.0], [4.0, 2.0]]
        );
        assert_eq!(
            compression(&[50.0, 48.0, 45.0, 46.0], 1).unwrap(),
            vec![0.0, 3.0, 2.0]
        );
        assert!(compression(&[1.0, f64::NAN], 0).is_err());
        assert!(compression(&[], 0).is_err());
        // two cells of 1 and 3 cm²: F = 1·1 + 2·3 = 7 N, p = 7 / 4
        let tp = total_pressure(x.view(), &[0, 1], &[1.0, 3.0]).unwrap();
        assert_eq!(tp[0], (7.0, 1.75));
        assert!(total_pressure(x.view(), &[0, 1], &[1.0, 0.0]).is_err());
        assert!(total_pressure(x.view(), &[0, 1], &[1.0]).is_err());
    }

    #[test]
    fn bad_series_are_typed_errors() {
        let empty = Array2::<f64>::zeros((0, 2));
        assert!(detect_onset(empty.view(), &[0], &OnsetParams::default()).is_err());
        let mut x = squeeze();
        assert!(detect_onset(x.view(), &[], &OnsetParams::default()).is_err());
        x[[5, 1]] = f64::NAN;
        let e = detect_onset(x.view(), &[0, 1], &OnsetParams::default()).unwrap_err();
        assert!(matches!(e, Error::NonFinite { row: 5, col: 1, .. }), "{e}");
        let short = squeeze().slice_axis(Axis(0), Slice::from(..30)).to_owned();
        assert!(detect_onset(short.view(), &[0], &OnsetParams::default()).is_err());
        let bad = OnsetParams {
            hold: 0,
            ..OnsetParams::default()
        };
        assert!(detect_onset(squeeze().view(), &[0], &bad).is_err());
        assert!(truncate(squeeze().view(), 300).is_err());
        assert_eq!(truncate(squeeze().view(), 120).unwrap().nrows(), 180);
    }

    /// A closing hand in the Barrett layout: rest for 50 frames, then every base joint moves
    /// 0.005 rad per frame; from `contact` on (if any) F2's pad cell 5 rises 0.05 per frame
    /// and its fingertip torque 0.01 N·m per frame; pads stale (8 frames), noisy (±0.03).
    fn closing(n: usize, contact: Option<usize>) -> Recording {
        let frames = (0..n)
            .map(|t| {
                let fresh = t / 8 * 8;
                let noise =
                    |c: usize| 0.03 * (((fresh * 7919 + c * 104_729) % 13) as f64 / 6.0 - 1.0);
                let after = contact.map_or(0.0, |c0| t.saturating_sub(c0) as f64);
                let after_fresh = contact.map_or(0.0, |c0| fresh.saturating_sub(c0) as f64);
                let q = 0.005 * t.saturating_sub(50) as f64;
                let pads = (0..4)
                    .map(|p| tactile_core::PadReading {
                        pad: format!("pad{p}"),
                        unit: tactile_core::Unit::NewtonsPerCm2,
                        values: (0..24)
                            .map(|c| {
                                let rise = if p == 2 && c == 5 {
                                    0.05 * after_fresh
                                } else {
                                    0.0
                                };
                                1.0 + 0.01 * c as f64 + noise(p * 24 + c) + rise
                            })
                            .collect(),
                    })
                    .collect();
                let mut tau = vec![0.04; 8];
                tau[5] += ((0.01 * after) / 0.04).round() * 0.04;
                tactile_core::Frame {
                    time_s: t as f64 / 200.0,
                    pads,
                    joint_positions: vec![0.0, q, q / 3.0, 0.0, q, q / 3.0, q, q / 3.0],
                    joint_torques: tau,
                }
            })
            .collect();
        Recording {
            device: "test hand".into(),
            object: None,
            action: tactile_core::Action {
                primitive: "squeeze".into(),
                configuration: vec![1.0],
                speed: 1.0,
            },
            trial: 0,
            frames,
        }
    }

    #[test]
    fn contact_bad_recordings_are_typed_errors() {
        let l = HandLayout::barrett();
        let p = ContactParams::default();
        let mut empty = closing(10, None);
        empty.frames.clear();
        assert!(matches!(
            detect_contact(&empty, &l, &p, None),
            Err(Error::Empty { .. })
        ));
        // the hand never moves
        let mut still = closing(300, None);
        for f in &mut still.frames {
            f.joint_positions = vec![0.0; 8];
        }
        assert!(matches!(
            detect_contact(&still, &l, &p, None),
            Err(Error::InvalidParam { name, .. }) if name == "motion"
        ));
        // too short after the motion start (51 + 40 frames needed)
        assert!(matches!(
            detect_contact(&closing(80, None), &l, &p, None),
            Err(Error::InvalidParam { name, .. }) if name == "recording"
        ));
        // a NaN taxel names its frame
        let mut nan = closing(300, Some(150));
        nan.frames[120].pads[3].values[7] = f64::NAN;
        assert!(matches!(
            detect_contact(&nan, &l, &p, None),
            Err(Error::NonFinite {
                row: 120,
                col: 7,
                ..
            })
        ));
        let mut nan = closing(300, Some(150));
        nan.frames[60].joint_torques[5] = f64::INFINITY;
        assert!(matches!(
            detect_contact(&nan, &l, &p, None),
            Err(Error::NonFinite {
                row: 60,
                col: 5,
                ..
            })
        ));
        // a layout the frames do not have
        let mut wide = HandLayout::barrett();
        wide.shared_pads = vec![4];
        assert!(matches!(
            detect_contact(&closing(300, None), &wide, &p, None),
            Err(Error::ShapeMismatch { .. })
        ));
        let none = HandLayout {
            fingers: vec![],
            shared_pads: vec![0],
        };
        assert!(detect_contact(&closing(300, None), &none, &p, None).is_err());
        // bad settings and speed
        let bad = ContactParams {
            stall_fraction: 1.0,
            ..p
        };
        assert!(detect_contact(&closing(300, None), &l, &bad, None).is_err());
        let bad = ContactParams {
            pad_h: f64::NAN,
            ..p
        };
        assert!(detect_contact(&closing(300, None), &l, &bad, None).is_err());
        assert!(detect_contact(&closing(300, None), &l, &p, Some(-1.0)).is_err());
    }

    #[test]
    fn contact_is_found_near_the_true_onset_and_free_motion_is_no_contact() {
        let l = HandLayout::barrett();
        let p = ContactParams::default();
        let rec = closing(400, Some(200));
        let on = detect_contact(&rec, &l, &p, None).unwrap();
        assert_eq!(on.motion_start, 51);
        assert!((200..=215).contains(&on.step), "{on:?}");
        assert!(on.alarm_step >= on.step);
        // the speed does not change the CUSUM cues
        assert_eq!(
            detect_contact(&rec, &l, &p, Some(1.0)).unwrap().step,
            on.step
        );
        // no contact, the fingers keep moving: nothing fires
        let err = detect_contact(&closing(400, None), &l, &p, None).unwrap_err();
        assert!(err.to_string().contains("no contact"), "{err}");
    }

    #[test]
    fn a_stalling_base_joint_is_a_contact_cue() {
        let l = HandLayout::barrett();
        let p = ContactParams::default();
        let mut rec = closing(400, None);
        // F3's base stops at frame 300 (the TorqueSwitch blocks it), nothing else changes
        let q300 = rec.frames[300].joint_positions[6];
        for f in &mut rec.frames[300..] {
            f.joint_positions[6] = q300;
        }
        let on = detect_contact(&rec, &l, &p, None).unwrap();
        assert_eq!(on.cue, ContactCue::BaseStall { finger: 2 });
        assert_eq!(on.step, 301);
        // with the commanded speed: 0.005 rad per frame at 200 Hz is 1 rad/s
        assert_eq!(detect_contact(&rec, &l, &p, Some(1.0)).unwrap().step, 301);
    }

    proptest::proptest! {
        #[test]
        fn compression_is_zero_at_contact_and_never_negative(
            d in proptest::collection::vec(-100.0f64..100.0, 1..50),
            t in 0usize..50,
        ) {
            let t0 = t % d.len();
            let c = compression(&d, t0).unwrap();
            proptest::prop_assert_eq!(c.len(), d.len() - t0);
            proptest::prop_assert_eq!(c[0], 0.0);
            proptest::prop_assert!(c.iter().all(|&v| v >= 0.0));
        }

        #[test]
        fn a_uniform_pressure_is_its_own_total_pressure(
            p in 0.0f64..50.0,
            areas in proptest::collection::vec(0.01f64..5.0, 1..24),
        ) {
            let x = Array2::from_elem((3, areas.len()), p);
            let cells: Vec<usize> = (0..areas.len()).collect();
            for (f, q) in total_pressure(x.view(), &cells, &areas).unwrap() {
                proptest::prop_assert!((q - p).abs() <= 1e-12 * p.max(1.0));
                proptest::prop_assert!((f - p * areas.iter().sum::<f64>()).abs() <= 1e-9 * f.max(1.0));
            }
        }
    }
}
