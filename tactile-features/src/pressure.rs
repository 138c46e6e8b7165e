//! Paper 1's pressure descriptor F_ct (section 3.2, eq. (1), Table 1): the bridge voltage at
//! each of `n` pressure levels, at each of `m` gripper rotations.
//!
//! Frame contract (the strain-gauge gripper simulator of `tactile-hw` follows it):
//! - a `"palpate"` recording holds exactly the recorded pressure levels as frames, in order;
//! - a `"palpate_rotations"` recording holds positions × levels frames, position-major
//!   (all levels of rotation 0, then all levels of rotation 1, ...);
//! - `frames[j].pads[0].values[0]` is the bridge voltage, volts.
//!
//! Only the frame count and the first value of the first pad are read; the action's
//! primitive name is not checked, so recordings from other sources work when they follow
//! the layout.

use ndarray::Array2;
use serde::{Deserialize, Serialize};
use tactile_core::{
    Descriptor, Error, FittedDescriptor, ParamGuard, Recording, Registry, params_from_json,
};

/// Which part of F_ct the descriptor returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PressureMode {
    /// The whole positions × levels matrix F_ct, flattened row-major (position-major):
    /// feature `p{i}_l{j}` is rotation `i` (0-based) at pressure level `j` (1-based, as the
    /// paper's `j = 1 … n`). The recording must have `positions × levels` frames.
    Full {
        /// Number of gripper rotations m (paper: 4).
        positions: usize,
        /// Number of pressure levels n (paper: 10).
        levels: usize,
    },
    /// One row of F_ct: the `levels` voltages of one palpation, features `l1 … l{levels}`.
    /// Paper 1's 400 instances are such rows (see `reference/paper1_*.json`, notes). The
    /// recording must have exactly `levels` frames.
    PerPosition {
        /// Number of pressure levels n (paper: 10).
        levels: usize,
    },
}

impl PressureMode {
    /// (positions, levels) of the matrix this mode reads.
    pub fn dims(&self) -> (usize, usize) {
        match *self {
            PressureMode::Full { positions, levels } => (positions, levels),
            PressureMode::PerPosition { levels } => (1, levels),
        }
    }
}

impl Default for PressureMode {
    fn default() -> Self {
        PressureMode::Full {
            positions: 4,
            levels: 10,
        }
    }
}

/// Unchecked parameters of [`PressureDescriptor`] (`{"mode": {"kind": "full", "positions":
/// 4, "levels": 10}}` in a config file; the default is paper 1's 4 × 10).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PressureParams {
    /// Output layout.
    pub mode: PressureMode,
}

impl ParamGuard for PressureParams {
    type Checked = PressureDescriptor;

    fn check(self) -> tactile_core::Result<PressureDescriptor> {
        let (p, l) = self.mode.dims();
        if p == 0 {
            return Err(Error::param("positions", p, "need at least one rotation"));
        }
        if l == 0 {
            return Err(Error::param(
                "levels",
                l,
                "need at least one pressure level",
            ));
        }
        Ok(PressureDescriptor { mode: self.mode })
    }
}

/// Paper 1's pressure descriptor F_ct, a stateless [`Descriptor`] of [`Recording`]s.
///
/// From "Object recognition using tactile sensing in a robotic gripper", section 3.2,
/// eq. (1): F_ct = [f_j^(i)], the instantaneous voltage at pressure level j of rotation i.
///
/// Complexity: O(positions × levels) per recording.
///
/// ```
/// use tactile_core::{Action, Descriptor, Frame, PadReading, Recording, Unit};
/// use tactile_features::{PressureDescriptor, PressureMode};
/// let frames = (0..10).map(|j| Frame {
///     time_s: j as f64,
///     pads: vec![PadReading { pad: "finger".into(), unit: Unit::Volts,
///         values: vec![0.3 * j as f64] }],
///     ..Frame::default()
/// }).collect();
/// let rec = Recording { device: "strain_gripper".into(), object: None,
///     action: Action { primitive: "palpate".into(), ..Action::default() }, trial: 0, frames };
/// let d = PressureDescriptor::new(PressureMode::PerPosition { levels: 10 }).unwrap();
/// let fitted = d.fit(&[]).unwrap();
/// let v = fitted.describe(&rec).unwrap();
/// assert_eq!(v.len(), 10);
/// assert!((v[9] - 2.7).abs() < 1e-12);
/// assert_eq!(fitted.feature_names()[0], "l1");
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PressureDescriptor {
    mode: PressureMode,
}

impl PressureDescriptor {
    /// A descriptor with the given layout.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for zero positions or levels.
    pub fn new(mode: PressureMode) -> tactile_core::Result<Self> {
        PressureParams { mode }.check()
    }

    /// The layout.
    pub fn mode(&self) -> PressureMode {
        self.mode
    }

    /// The positions × levels matrix F_ct of a recording (1 × levels for
    /// [`PressureMode::PerPosition`]), for plots like the paper's Fig. 7.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for the wrong frame count (the message gives positions ×
    /// levels) or a frame without a pad or without values; [`Error::NonFinite`] for a NaN
    /// or infinite voltage (row = frame, col = 0).
    ///
    /// ```
    /// # use tactile_core::{Action, Frame, PadReading, Recording, Unit};
    /// # use tactile_features::{PressureDescriptor, PressureMode};
    /// # let frames = (0..6).map(|j| Frame { time_s: 0.0, pads: vec![PadReading {
    /// #     pad: "f".into(), unit: Unit::Volts, values: vec![j as f64] }], ..Frame::default() }).collect();
    /// # let rec = Recording { device: "d".into(), object: None, action: Action::default(), trial: 0, frames };
    /// let d = PressureDescriptor::new(PressureMode::Full { positions: 2, levels: 3 }).unwrap();
    /// let m = d.matrix(&rec).unwrap();
    /// assert_eq!(m.dim(), (2, 3));
    /// assert_eq!(m[[1, 0]], 3.0); // frame 3 = rotation 1, level 1
    /// ```
    pub fn matrix(&self, rec: &Recording) -> tactile_core::Result<Array2<f64>> {
        let (p, l) = self.mode.dims();
        let expected = p * l;
        if rec.frames.len() != expected {
            let what = match self.mode {
                PressureMode::Full { .. } => format!(
                    "frames of recording (pressure descriptor: positions x levels = {p} x {l}, position-major)"
                ),
                PressureMode::PerPosition { .. } => {
                    format!(
                        "frames of recording (pressure descriptor: one palpation of {l} levels)"
                    )
                }
            };
            return Err(Error::shape(what, expected, rec.frames.len()));
        }
        let mut m = Array2::zeros((p, l));
        for (j, f) in rec.frames.iter().enumerate() {
            let pad = f.pads.first().ok_or_else(|| {
                Error::shape(
                    format!("pads of frame {j} (the bridge voltage is pads[0].values[0])"),
                    "at least 1",
                    0,
                )
            })?;
            let &v = pad.values.first().ok_or_else(|| {
                Error::shape(
                    format!(
                        "values of pad `{}` in frame {j} (the bridge voltage)",
                        pad.pad
                    ),
                    "at least 1",
                    0,
                )
            })?;
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what: "bridge voltage of a pressure-descriptor frame".into(),
                    row: j,
                    col: 0,
                    value: v,
                });
            }
            m[[j / l, j % l]] = v;
        }
        Ok(m)
    }
}

impl Descriptor<Recording> for PressureDescriptor {
    fn name(&self) -> &str {
        "pressure"
    }

    /// Stateless: ignores `train` (an empty slice is allowed) and returns itself.
    fn fit(
        &self,
        _train: &[Recording],
    ) -> tactile_core::Result<Box<dyn FittedDescriptor<Recording>>> {
        Ok(Box::new(self.clone()))
    }
}

impl FittedDescriptor<Recording> for PressureDescriptor {
    fn name(&self) -> &str {
        "pressure"
    }

    fn len(&self) -> usize {
        let (p, l) = self.mode.dims();
        p * l
    }

    fn feature_names(&self) -> Vec<String> {
        match self.mode {
            PressureMode::Full { positions, levels } => (0..positions)
                .flat_map(|i| (1..=levels).map(move |j| format!("p{i}_l{j}")))
                .collect(),
            PressureMode::PerPosition { levels } => (1..=levels).map(|j| format!("l{j}")).collect(),
        }
    }

    fn describe(&self, input: &Recording) -> tactile_core::Result<Vec<f64>> {
        Ok(self.matrix(input)?.into_iter().collect())
    }
}

/// Register the descriptors of this module: `"pressure"` (params: [`PressureParams`]).
///
/// # Errors
/// [`Error::DuplicatePlugin`] when the name is taken.
pub fn register(reg: &mut Registry) -> tactile_core::Result<()> {
    reg.recording_descriptors.register(
        "pressure",
        "paper 1's pressure descriptor: bridge voltage per rotation x pressure level",
        |params| {
            let d = params_from_json::<PressureParams>("pressure", params)?;
            Ok(Box::new(d) as Box<dyn Descriptor<Recording>>)
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use tactile_core::{Action, Frame, PadReading, Unit};

    /// Paper 1, Table 1: the apple's descriptor (class 10, object 3), volts.
    pub(crate) const TABLE1_APPLE: [[f64; 10]; 4] = [
        [
            0.020, 1.104, 1.733, 2.290, 2.705, 2.705, 2.827, 3.223, 3.315, 3.452,
        ],
        [
            0.005, 0.449, 1.636, 2.163, 2.944, 3.311, 3.350, 3.276, 3.740, 3.638,
        ],
        [
            0.005, 0.234, 1.182, 2.056, 2.788, 2.769, 3.262, 3.149, 3.647, 3.687,
        ],
        [
            0.005, 1.074, 1.890, 2.881, 2.568, 3.369, 3.223, 3.716, 3.608, 3.691,
        ],
    ];

    fn rec(volts: &[f64]) -> Recording {
        Recording {
            device: "strain_gripper".into(),
            object: None,
            action: Action {
                primitive: "palpate_rotations".into(),
                ..Action::default()
            },
            trial: 0,
            frames: volts
                .iter()
                .enumerate()
                .map(|(j, &v)| Frame {
                    time_s: j as f64 * 0.1,
                    pads: vec![PadReading {
                        pad: "finger".into(),
                        unit: Unit::Volts,
                        values: vec![v],
                    }],
                    ..Frame::default()
                })
                .collect(),
        }
    }

    #[test]
    fn rejects_zero_sizes() {
        assert!(PressureDescriptor::new(PressureMode::PerPosition { levels: 0 }).is_err());
        assert!(
            PressureDescriptor::new(PressureMode::Full {
                positions: 0,
                levels: 10
            })
            .is_err()
        );
    }

    #[test]
    fn wrong_frame_count_says_what_is_expected() {
        let d = PressureDescriptor::default();
        let e = d.matrix(&rec(&[1.0; 39])).unwrap_err();
        assert!(matches!(e, Error::ShapeMismatch { .. }));
        let msg = e.to_string();
        assert!(
            msg.contains("4 x 10") && msg.contains("40") && msg.contains("39"),
            "{msg}"
        );
        assert!(matches!(
            d.matrix(&rec(&[])),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn missing_pad_or_value_and_nan_are_typed_errors() {
        let d = PressureDescriptor::new(PressureMode::PerPosition { levels: 2 }).unwrap();
        let mut r = rec(&[1.0, 2.0]);
        r.frames[1].pads.clear();
        assert!(matches!(d.matrix(&r), Err(Error::ShapeMismatch { .. })));
        let mut r = rec(&[1.0, 2.0]);
        r.frames[0].pads[0].values.clear();
        assert!(matches!(d.matrix(&r), Err(Error::ShapeMismatch { .. })));
        let r = rec(&[1.0, f64::NAN]);
        assert!(matches!(
            d.matrix(&r),
            Err(Error::NonFinite { row: 1, col: 0, .. })
        ));
    }

    #[test]
    fn reproduces_table_1_layout() {
        let flat: Vec<f64> = TABLE1_APPLE.iter().flatten().copied().collect();
        let d = PressureDescriptor::default();
        let m = d.matrix(&rec(&flat)).unwrap();
        for i in 0..4 {
            for j in 0..10 {
                assert_eq!(m[[i, j]], TABLE1_APPLE[i][j]);
            }
        }
        let v = FittedDescriptor::describe(&d, &rec(&flat)).unwrap();
        assert_eq!(v, flat);
        let names = FittedDescriptor::feature_names(&d);
        assert_eq!(names.len(), 40);
        assert_eq!(names[0], "p0_l1");
        assert_eq!(names[10], "p1_l1");
        assert_eq!(names[39], "p3_l10");
    }

    #[test]
    fn passes_the_conformance_kit() {
        let flat: Vec<f64> = TABLE1_APPLE.iter().flatten().copied().collect();
        let train: Vec<Recording> = (0..5)
            .map(|k| rec(&flat.iter().map(|v| v + 0.01 * k as f64).collect::<Vec<_>>()))
            .collect();
        let mut no_pad = rec(&flat);
        no_pad.frames[7].pads.clear();
        let bad = vec![rec(&flat[..39]), rec(&[f64::NAN; 40]), no_pad, rec(&[])];
        let m =
            tactile_core::testkit::check_descriptor(&PressureDescriptor::default(), &train, &bad);
        assert_eq!(m.dim(), (5, 40));
    }

    #[test]
    fn registers_and_builds_from_config() {
        let mut reg = Registry::new();
        register(&mut reg).unwrap();
        let cfg = tactile_core::PluginConfig::with_params(
            "pressure",
            serde_json::json!({"mode": {"kind": "per_position", "levels": 10}}),
        );
        let d = reg.recording_descriptors.build(&cfg).unwrap();
        assert_eq!(d.fit(&[]).unwrap().len(), 10);
        let bad = tactile_core::PluginConfig::with_params(
            "pressure",
            serde_json::json!({"mode": {"kind": "full", "positions": 0, "levels": 10}}),
        );
        assert!(reg.recording_descriptors.build(&bad).is_err());
        assert!(
            reg.recording_descriptors
                .build(&tactile_core::PluginConfig::named("pressure"))
                .is_ok()
        );
    }

    #[test]
    fn serde_round_trip() {
        let d = PressureDescriptor::new(PressureMode::PerPosition { levels: 7 }).unwrap();
        let s = serde_json::to_string(&d).unwrap();
        let back: PressureDescriptor = serde_json::from_str(&s).unwrap();
        assert_eq!(d, back);
    }
}
