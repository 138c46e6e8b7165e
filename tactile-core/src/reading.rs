//! Readings of a device: one timestamped [`Frame`], and a [`Recording`] of one exploratory action.

use serde::{Deserialize, Serialize};

use crate::{Error, Result, Unit};

/// The values of one pad at one instant, one per taxel of its layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PadReading {
    /// Name of the pad (matches [`crate::PadSpec::name`]).
    pub pad: String,
    /// Unit of `values`.
    pub unit: Unit,
    /// One value per taxel, in layout order.
    pub values: Vec<f64>,
}

/// Everything a device reports at one instant.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Frame {
    /// Seconds since the start of the recording.
    pub time_s: f64,
    /// Every pad's values.
    pub pads: Vec<PadReading>,
    /// Joint positions in the device's joint order, each in the unit of its
    /// [`crate::JointSpec`] ([`crate::Gripper::joints`]).
    pub joint_positions: Vec<f64>,
    /// Joint torques, newton-metres (newtons for prismatic joints); empty when not measured.
    pub joint_torques: Vec<f64>,
}

impl Frame {
    /// The reading of the pad named `pad`, if present.
    ///
    /// ```
    /// # use tactile_core::{Frame, PadReading, Unit};
    /// let f = Frame { pads: vec![PadReading { pad: "tip".into(), unit: Unit::Kilopascal,
    ///     values: vec![101.0; 6] }], ..Frame::default() };
    /// assert_eq!(f.pad("tip").unwrap().values.len(), 6);
    /// assert!(f.pad("palm").is_none());
    /// ```
    pub fn pad(&self, pad: &str) -> Option<&PadReading> {
        self.pads.iter().find(|p| p.pad == pad)
    }

    /// All pad values concatenated in pad order (the flat tactile vector of this frame).
    pub fn tactile_values(&self) -> Vec<f64> {
        self.pads
            .iter()
            .flat_map(|p| p.values.iter().copied())
            .collect()
    }
}

/// An exploratory action primitive: a named configuration executed at a speed.
///
/// Paper 1's palpation at one rotation, paper 3's Barrett "squeeze with fingers spread at
/// 0.5" and paper 4's tap at (x, y) are all actions.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Action {
    /// Primitive name, e.g. "palpate", "squeeze", "tap".
    pub primitive: String,
    /// Numeric configuration (joint targets, rotation angle in radians, x/y in mm...); its
    /// meaning is documented by the device that executes it.
    pub configuration: Vec<f64>,
    /// Speed, in the device's documented unit (rad/s, mm/s, steps/s).
    pub speed: f64,
}

/// The physical object an action was performed on.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ObjectId {
    /// Class label, e.g. "apple".
    pub class: String,
    /// Physical instance within the class, e.g. "apple_03"; the unit of leakage-free splits.
    pub instance: String,
}

/// One execution of one action on one object: a time series of frames with its metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    /// Device name ([`crate::Gripper::name`]).
    pub device: String,
    /// The object, when known (always for simulators and labelled datasets).
    pub object: Option<ObjectId>,
    /// The action executed.
    pub action: Action,
    /// Trial number of this object/action pair.
    pub trial: u32,
    /// Frames in time order.
    pub frames: Vec<Frame>,
}

impl Recording {
    /// Check the recording is usable: at least one frame, non-decreasing time, finite values,
    /// and every frame with the same pads and value counts as the first.
    ///
    /// # Errors
    /// [`Error::Empty`], [`Error::NonFinite`] (row = frame, col = value index of the flat
    /// tactile vector), [`Error::ShapeMismatch`].
    pub fn validate(&self) -> Result<()> {
        let first = self.frames.first().ok_or_else(|| Error::Empty {
            what: format!("recording of {}", self.device),
        })?;
        let shape: Vec<(&str, usize)> = first
            .pads
            .iter()
            .map(|p| (p.pad.as_str(), p.values.len()))
            .collect();
        let mut last_t = f64::NEG_INFINITY;
        for (i, f) in self.frames.iter().enumerate() {
            let s: Vec<(&str, usize)> = f
                .pads
                .iter()
                .map(|p| (p.pad.as_str(), p.values.len()))
                .collect();
            if s != shape {
                return Err(Error::shape(
                    format!("pads of frame {i}"),
                    format!("{shape:?}"),
                    format!("{s:?}"),
                ));
            }
            if f.time_s.is_nan() || f.time_s < last_t {
                return Err(Error::param(
                    "time_s",
                    f.time_s,
                    format!("frame {i} goes back in time (previous {last_t})"),
                ));
            }
            last_t = f.time_s;
            if let Some((col, &value)) = f
                .tactile_values()
                .iter()
                .enumerate()
                .find(|(_, v)| !v.is_finite())
            {
                return Err(Error::NonFinite {
                    what: "recording frame".into(),
                    row: i,
                    col,
                    value,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64, v: Vec<f64>) -> Frame {
        Frame {
            time_s: t,
            pads: vec![PadReading {
                pad: "p".into(),
                unit: Unit::Volts,
                values: v,
            }],
            ..Frame::default()
        }
    }

    fn rec(frames: Vec<Frame>) -> Recording {
        Recording {
            device: "d".into(),
            object: None,
            action: Action::default(),
            trial: 0,
            frames,
        }
    }

    #[test]
    fn validate_catches_empty_nan_shape_and_time() {
        assert!(matches!(rec(vec![]).validate(), Err(Error::Empty { .. })));
        assert!(matches!(
            rec(vec![frame(0.0, vec![1.0]), frame(1.0, vec![f64::NAN])]).validate(),
            Err(Error::NonFinite { row: 1, col: 0, .. })
        ));
        assert!(matches!(
            rec(vec![frame(0.0, vec![1.0]), frame(1.0, vec![1.0, 2.0])]).validate(),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            rec(vec![frame(1.0, vec![1.0]), frame(0.0, vec![1.0])]).validate(),
            Err(Error::InvalidParam { .. })
        ));
        assert!(
            rec(vec![frame(0.0, vec![1.0]), frame(0.0, vec![2.0])])
                .validate()
                .is_ok()
        );
    }

    #[test]
    fn recording_round_trips_through_json() {
        let r = rec(vec![frame(0.0, vec![0.1, 0.2]), frame(0.5, vec![0.3, 0.4])]);
        let s = serde_json::to_string(&r).unwrap();
        let back: Recording = serde_json::from_str(&s).unwrap();
        assert_eq!(r, back);
    }
}
