//! Paper 3 (Mareš, *Exploratory Action Selection to Learn Object Properties from Haptic
//! Exploration Using a Robot Hand*, `../shared/papers/002_15507d4e1328afba.txt`): every
//! dataset of Table 3.1 built from simulated Barrett Hand squeezes
//! ([`tactile_hw::barrett::BarrettSim`]) and the experiments of chapter 4 through the LSTM
//! of [`tactile_learn::lstm`], beside the thesis's numbers.
//!
//! # The recordings (§3.1, §3.3)
//! [`simulate`] squeezes each Table 2.5 object `measurements` times with every action the
//! datasets use — (1, 0.3), (1, 0.6), (1, 1.2), (3, 0.3), (3, 0.6); the blue and the pink
//! die only in configuration 1 (they fall out of the lateral one) — and each Table 2.6 foam
//! `measurements` times in (1, 0.3) and in (3, 0.3) (the thesis squeezed the foams at
//! 0.3 rad/s only, §4.2.1). One physical hand for the whole run (its per-cell offsets, drift
//! coefficients and reversed cell: [`BarrettSim::new_session`] per item and action restarts
//! only the noise and the placements) and one physical sample per foam type, drawn within
//! the datasheet's ±15 % (seeded), squeezed again and again as in the lab: memory foams
//! carry their residual strain into the next squeeze, the block is placed by eye each time,
//! the sensors drift.
//!
//! # The sequences (§2.4.1, §3.2.1)
//! Each recording is truncated at first contact — the thesis clicked it by hand on the
//! torque plot; here the simulator's true contact frame stands in for that hand pick
//! ([`Onset::True`]; the report also trains a few datasets on sequences cut where
//! [`tactile_features::grasp_series::detect_contact`] finds the contact, [`Onset::Detected`])
//! — and the channels are passed unmodified, as the thesis did: the 96 taxels
//! (palm, F1, F2, F3 × 24, N/cm², raw: uncalibrated offsets and all), the 8 joint positions
//! (rad) and the 3 fingertip torques (N·m). One deviation, for cost: the thesis fed every
//! 200 Hz message; here each run of `decimate` (8) messages is averaged into one step, the
//! 25 Hz at which the taxels really refresh (§2.1.4), so the LSTM sees 8× fewer steps.
//!
//! # The datasets (Table 3.1) and the protocol
//! [`table_3_1`] builds every dataset by the table's rules (actions, counts per class,
//! labels); where the table leaves a choice open — which 4 of a class's measurements are
//! the validation ones, which foams are "never-before-seen" — the choice is seeded and
//! printed in the report. The thesis chose the saved model by its validation accuracy
//! (§4.2.1: "models were saved at epoch 140 … epoch 375"): that selects on the test set.
//! Here every run trains a fixed number of epochs ([`Protocol`]), chosen on the development
//! seed (module constant [`DEVELOPMENT_SEED`]) only, and reports the last epoch's model.
//!
//! Elasticity and density intervals use the bins of §2.4.2 (`interval_bins` of the reference
//! file) on the labelled values, with the class-weighted cross-entropy; the regression uses
//! SGD with momentum and the SmoothL1 loss on the labelled CV40 in hPa (the thesis's unit),
//! MAE as the metric. Labels are the datasheet's, mislabels included (the thesis's ground
//! truth); the simulator's materials behave as the true values ([`tactile_hw::barrett::materials`]).

use std::collections::BTreeMap;

use ndarray::Array2;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use tactile_core::{
    FittedSequenceClassifier, FittedSequenceRegressor, Gripper, ParamGuard, Recording,
};
use tactile_hw::barrett::materials::{BarrettObject, Foam, FoamSample, foams, objects};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::{BarrettSim, BarrettSpec, joint};
use tactile_learn::lstm::{
    Architecture, ClassWeight, LstmParams, LstmRegressorParams, Optimizer, RegressionLoss,
};

use crate::metrics::ConfusionMatrix;
use crate::{EvalError, Result};

pub mod report;

pub use report::{run, run_protocol};

/// The seed on which [`Protocol::paper`]'s and [`Protocol::quick`]'s epochs, learning rates
/// and sizes were chosen; reports on any other seed (the CLI's default is 0) are on data
/// that were not looked at while choosing.
pub const DEVELOPMENT_SEED: u64 = 100;

/// Where a sequence starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Onset {
    /// The simulator's true first contact (stands in for the thesis's hand pick).
    True,
    /// [`tactile_features::grasp_series::detect_contact`] on the recording alone (with the
    /// action's speed), the automatic detector.
    Detected,
}

/// Which sensor channels the LSTM sees (§4.2.1's ablation omits one sensor kind; the joint
/// positions stay in both).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Channels {
    /// 96 taxels + 8 joints + 3 fingertip torques = 107.
    All,
    /// Taxels and joints (torque ablated).
    TactileOnly,
    /// Joints and torques (taxels ablated).
    TorqueOnly,
}

impl Channels {
    /// Columns of the full 107-channel sequence kept (each set is contiguous).
    fn keep(self) -> std::ops::Range<usize> {
        match self {
            Channels::All => 0..107,
            Channels::TactileOnly => 0..104,
            Channels::TorqueOnly => 96..107,
        }
    }

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Channels::All => "all",
            Channels::TactileOnly => "tactile only",
            Channels::TorqueOnly => "torque only",
        }
    }
}

/// A foam property binned into intervals (§2.4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Property {
    /// CV40 in hPa, bins 15–30, 40–55, 65–80.
    Elasticity,
    /// Density in kg/m³, bins 15–35, 40–50, 270–500.
    Density,
}

impl Property {
    /// The bins (inclusive), in the property's unit.
    pub fn bins(self) -> [[f64; 2]; 3] {
        match self {
            Property::Elasticity => [[15.0, 30.0], [40.0, 55.0], [65.0, 80.0]],
            Property::Density => [[15.0, 35.0], [40.0, 50.0], [270.0, 500.0]],
        }
    }

    /// The labelled value of `foam` in the bins' unit.
    pub fn value(self, foam: &Foam) -> f64 {
        match self {
            Property::Elasticity => foam.cv40_label_kpa * 10.0,
            Property::Density => foam.density_label_kg_m3,
        }
    }

    /// The bin of `foam`'s labelled value (every foam of Table 2.6 falls in one).
    pub fn bin(self, foam: &Foam) -> Option<usize> {
        let v = self.value(foam);
        self.bins().iter().position(|b| v >= b[0] && v <= b[1])
    }

    /// Bin names, e.g. `"15-30"`.
    pub fn bin_names(self) -> Vec<String> {
        self.bins()
            .iter()
            .map(|b| format!("{}-{}", b[0], b[1]))
            .collect()
    }
}

/// What a dataset's labels are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "property")]
pub enum Task {
    /// One class per object or foam (§4.2).
    Classes,
    /// Interval of a foam property (§4.3), class-weighted.
    Intervals(Property),
    /// The labelled CV40 in hPa (§4.4).
    Regression,
}

/// One simulated squeeze, ready for the LSTM.
#[derive(Debug, Clone)]
pub struct Measurement {
    /// Object label or foam type.
    pub label: &'static str,
    /// A foam of Table 2.6 (else an object of Table 2.5).
    pub is_foam: bool,
    /// The action.
    pub squeeze: Squeeze,
    /// Its number among the squeezes of this item with this action (0-based).
    pub trial: usize,
    /// The truncated, decimated 107-channel sequence.
    pub sequence: Array2<f64>,
    /// Frame of the true first contact in the raw recording.
    pub true_onset: usize,
    /// Frame where the sequence starts (the onset used).
    pub onset_used: usize,
    /// Frames of the raw recording.
    pub raw_frames: usize,
}

/// All simulated squeezes of one run.
#[derive(Debug, Clone)]
pub struct Library {
    /// The measurements, objects first (Table 2.5 order, then action order), then foams.
    pub measurements: Vec<Measurement>,
    /// The physical foam samples squeezed (one per type).
    pub samples: Vec<FoamSample>,
    /// Seconds the simulation and preprocessing took.
    pub seconds: f64,
}

impl Library {
    /// Indices of the measurements of `label` with `squeeze`.
    fn of(&self, label: &str, squeeze: Squeeze) -> Vec<usize> {
        (0..self.measurements.len())
            .filter(|&i| {
                let m = &self.measurements[i];
                m.label == label && m.squeeze == squeeze
            })
            .collect()
    }
}

/// Sizes of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Protocol {
    /// Squeezes per item and action (the thesis: about 10, Table 3.1's 8–10).
    pub measurements: usize,
    /// Validation measurements per class in the same-action datasets (Table 3.1: 4).
    pub validation_per_class: usize,
    /// Messages averaged into one LSTM step (8: the taxels' 25 Hz).
    pub decimate: usize,
    /// Where the sequences start.
    pub onset: Onset,
    /// Also train these datasets on sequences cut at the detector's onset (report section;
    /// empty = skip).
    pub detected_onset_check: Vec<String>,
    /// Foam datasheet tolerance (±15 %).
    pub tolerance: f64,
    /// LSTM hidden units.
    pub hidden: usize,
    /// Dense units.
    pub dense: usize,
    /// Batch size.
    pub batch_size: usize,
    /// Epochs of the object and foam classifiers.
    pub epochs_classes: usize,
    /// Epochs of the interval classifiers.
    pub epochs_intervals: usize,
    /// Epochs of the regressions (the thesis: about 200, §4.4; 300 here, chosen on the
    /// development seed: 150 left the SGD fit at a training MAE of 5.7 hPa there, 300 at 4.1).
    pub epochs_regression: usize,
    /// Adam's learning rate (AMSGrad).
    pub adam_lr: f64,
    /// SGD's learning rate (momentum 0.9).
    pub sgd_lr: f64,
    /// Only these datasets (names of Table 3.1; empty = all).
    pub only: Vec<String>,
}

impl Protocol {
    /// The full run: every Table 3.1 dataset, hidden 64 as the thesis's network.
    pub fn paper() -> Self {
        Self {
            measurements: 10,
            validation_per_class: 4,
            decimate: 8,
            onset: Onset::True,
            detected_onset_check: ["foams", "stiffbin2", "stiffregres_old"]
                .map(String::from)
                .to_vec(),
            tolerance: 0.15,
            hidden: 64,
            dense: 64,
            batch_size: 32,
            epochs_classes: 150,
            epochs_intervals: 150,
            epochs_regression: 300,
            adam_lr: 3e-3,
            sgd_lr: 1e-2,
            only: Vec::new(),
        }
    }

    /// A quick look: every dataset, a smaller network and fewer epochs.
    pub fn quick() -> Self {
        Self {
            hidden: 32,
            dense: 32,
            epochs_classes: 80,
            epochs_intervals: 80,
            epochs_regression: 80,
            ..Self::paper()
        }
    }

    /// Check the sizes.
    ///
    /// # Errors
    /// [`tactile_core::Error::InvalidParam`] naming the bad field.
    pub fn check(&self) -> Result<()> {
        let err = |n: &str, v: String, why: &str| {
            Err(EvalError::Core(tactile_core::Error::param(n, v, why)))
        };
        if self.measurements < 2 {
            return err(
                "measurements",
                self.measurements.to_string(),
                "at least 2 per item and action",
            );
        }
        if self.validation_per_class == 0 || self.validation_per_class >= self.measurements {
            return err(
                "validation_per_class",
                self.validation_per_class.to_string(),
                "at least 1 and fewer than the measurements",
            );
        }
        if self.decimate == 0 {
            return err("decimate", "0".into(), "at least 1 (1 = every message)");
        }
        for (n, v) in [("adam_lr", self.adam_lr), ("sgd_lr", self.sgd_lr)] {
            if !(v.is_finite() && v > 0.0) {
                return err(n, v.to_string(), "must be positive and finite");
            }
        }
        let known: Vec<&str> = DATASET_NAMES.to_vec();
        if let Some(bad) = self
            .only
            .iter()
            .chain(&self.detected_onset_check)
            .find(|n| !known.contains(&n.as_str()))
        {
            return err(
                "only",
                bad.clone(),
                &format!("not a Table 3.1 dataset; known: {}", known.join(", ")),
            );
        }
        Ok(())
    }

    fn arch(&self, epochs: usize, seed: u64) -> Architecture {
        Architecture {
            hidden: self.hidden,
            dense: self.dense,
            batch_size: self.batch_size,
            epochs,
            seed,
            // raw values, as the thesis fed them
            standardize: false,
        }
    }
}

fn squeeze(configuration: u8, speed: f64) -> Squeeze {
    Squeeze {
        configuration: match configuration {
            1 => Configuration::Opposite,
            2 => Configuration::OppositeWithoutPalm,
            _ => Configuration::Lateral,
        },
        speed: match speed {
            s if s < 0.45 => Speed::Slow,
            s if s < 0.9 => Speed::Medium,
            _ => Speed::Fast,
        },
    }
}

/// The actions each object is squeezed with.
fn object_actions() -> Vec<Squeeze> {
    vec![
        squeeze(1, 0.3),
        squeeze(1, 0.6),
        squeeze(1, 1.2),
        squeeze(3, 0.3),
        squeeze(3, 0.6),
    ]
}

/// The actions each foam is squeezed with.
fn foam_actions() -> Vec<Squeeze> {
    vec![squeeze(1, 0.3), squeeze(3, 0.3)]
}

/// The 107 channels of frame `f`: taxels (palm, F1, F2, F3), joint positions, tip torques.
fn channels(rec: &Recording, f: usize, out: &mut [f64]) {
    let frame = &rec.frames[f];
    let mut c = 0;
    for pad in &frame.pads {
        for v in &pad.values {
            out[c] = *v;
            c += 1;
        }
    }
    for q in &frame.joint_positions {
        out[c] = *q;
        c += 1;
    }
    for (_, tip) in joint::FINGER {
        out[c] = frame.joint_torques[tip];
        c += 1;
    }
}

/// The LSTM input of `rec` from frame `start`: every run of `decimate` messages averaged
/// (the last, shorter run too), 107 channels.
///
/// # Errors
/// [`tactile_core::Error::Empty`] when nothing is left after `start`;
/// [`tactile_core::Error::ShapeMismatch`] for a recording that is not the Barrett's layout.
pub fn to_sequence(rec: &Recording, start: usize, decimate: usize) -> Result<Array2<f64>> {
    let n = rec.frames.len();
    if start >= n {
        return Err(EvalError::Core(tactile_core::Error::Empty {
            what: format!(
                "recording of {} after frame {start} (it has {n} frames)",
                rec.object.as_ref().map_or("?", |o| o.class.as_str())
            ),
        }));
    }
    if let Some(f) = rec.frames.iter().find(|f| {
        f.pads.iter().map(|p| p.values.len()).sum::<usize>() != 96
            || f.joint_positions.len() != 8
            || f.joint_torques.len() != 8
    }) {
        return Err(EvalError::Core(tactile_core::Error::shape(
            "Barrett frame (taxels, joints, efforts)",
            "96, 8, 8",
            format!(
                "{}, {}, {}",
                f.pads.iter().map(|p| p.values.len()).sum::<usize>(),
                f.joint_positions.len(),
                f.joint_torques.len()
            ),
        )));
    }
    let d = decimate.max(1);
    let steps = (n - start).div_ceil(d);
    let mut out = Array2::zeros((steps, 107));
    let mut buf = [0.0; 107];
    for s in 0..steps {
        let lo = start + s * d;
        let hi = (lo + d).min(n);
        let mut row = out.row_mut(s);
        for f in lo..hi {
            channels(rec, f, &mut buf);
            for (o, v) in row.iter_mut().zip(buf.iter()) {
                *o += v;
            }
        }
        row.mapv_inplace(|v| v / (hi - lo) as f64);
    }
    Ok(out)
}

/// Simulate every squeeze of the datasets (module docs), seeded; items in parallel.
///
/// # Errors
/// A bad protocol; simulator errors; a recording without contact (none is expected: every
/// item of both tables is touched by every action it is squeezed with).
pub fn simulate(protocol: &Protocol, seed: u64) -> Result<Library> {
    protocol.check()?;
    let t0 = std::time::Instant::now();
    let objs = objects();
    let fs = foams();
    let samples = fs
        .iter()
        .enumerate()
        .map(|(i, f)| {
            FoamSample::draw(f, protocol.tolerance, seed ^ (0xF0A3 + i as u64))
                .map_err(EvalError::Core)
        })
        .collect::<Result<Vec<_>>>()?;
    enum Item<'a> {
        Object(&'a BarrettObject),
        Foam(&'a FoamSample),
    }
    let mut items: Vec<(usize, Item<'_>)> = objs
        .iter()
        .map(Item::Object)
        .chain(samples.iter().map(Item::Foam))
        .enumerate()
        .collect();
    items.sort_by_key(|(i, _)| *i);
    let per_item: Vec<Vec<Measurement>> = items
        .par_iter()
        .map(|(i, item)| -> Result<Vec<Measurement>> {
            let (actions, is_foam) = match item {
                Item::Object(o) => (
                    object_actions()
                        .into_iter()
                        .filter(|a| a.configuration != Configuration::Lateral || o.fits_lateral())
                        .collect::<Vec<_>>(),
                    false,
                ),
                Item::Foam(_) => (foam_actions(), true),
            };
            let mut out = Vec::new();
            for (ai, action) in actions.iter().enumerate() {
                // one session per item and action: the hand is powered on, the item placed,
                // squeezed `measurements` times (30 s rest between squeezes)
                let session = seed
                    .wrapping_mul(1_000_003)
                    .wrapping_add((*i as u64) * 16 + ai as u64);
                // one physical hand for the whole run (its offsets, drift and reversed
                // cell), a new session (noise, placements) per item and action
                let mut sim =
                    BarrettSim::new(BarrettSpec::default(), seed).map_err(EvalError::Core)?;
                sim.new_session(session);
                match item {
                    Item::Object(o) => sim.place((*o).clone()),
                    Item::Foam(s) => sim.place((*s).clone()),
                }
                let a = action.to_action();
                for trial in 0..protocol.measurements {
                    let rec = sim.execute(&a).map_err(EvalError::Core)?;
                    let label = rec
                        .object
                        .as_ref()
                        .map(|o| o.class.clone())
                        .unwrap_or_default();
                    let true_onset = sim.last_contact_step().ok_or_else(|| {
                        EvalError::Core(tactile_core::Error::unsupported(
                            format!("squeeze of {label} with {action:?}"),
                            "the fingers never touched it",
                        ))
                    })?;
                    let onset_used = match protocol.onset {
                        Onset::True => true_onset,
                        Onset::Detected => {
                            tactile_features::grasp_series::detect_contact(
                                &rec,
                                &tactile_features::grasp_series::HandLayout::barrett(),
                                &Default::default(),
                                Some(action.speed.rad_s()),
                            )
                            .map_err(EvalError::Core)?
                            .step
                        }
                    };
                    let sequence = to_sequence(&rec, onset_used, protocol.decimate)?;
                    out.push(Measurement {
                        label: match item {
                            Item::Object(o) => o.label,
                            Item::Foam(s) => s.foam.name,
                        },
                        is_foam,
                        squeeze: *action,
                        trial,
                        sequence,
                        true_onset,
                        onset_used,
                        raw_frames: rec.frames.len(),
                    });
                }
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Library {
        measurements: per_item.into_iter().flatten().collect(),
        samples,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// The names of Table 3.1's datasets (and the `s` variants the thesis reports), in the
/// order [`table_3_1`] builds them.
pub const DATASET_NAMES: [&str; 30] = [
    "foams",
    "foams_tactile_only",
    "foams_torque_only",
    "action1-03",
    "action3-03",
    "objects1",
    "objects1s",
    "objects2",
    "objects2s",
    "objects3",
    "objects3s",
    "objects4",
    "objects4s",
    "objects5",
    "objects5s",
    "objects6",
    "objects6s",
    "stiffbin",
    "stiffbin2",
    "stiffbin3",
    "stiffbin4",
    "densebin",
    "densebin2",
    "densebin3",
    "densebin4",
    "stiffregres_old",
    "stiffregres_new",
    "experiment",
    "experiment_a1",
    "experiment_a3",
];

/// One dataset of Table 3.1, as indices into [`Library::measurements`].
#[derive(Debug, Clone, Serialize)]
pub struct Dataset {
    /// Name in Table 3.1 (`s` appended: training and validation switched).
    pub name: String,
    /// Labels.
    pub task: Task,
    /// Channels the LSTM sees.
    pub channels: Channels,
    /// Training actions, `(configuration, speed)`.
    pub train_actions: Vec<(u8, f64)>,
    /// Validation actions (empty: no validation set; the result is on the training set).
    pub val_actions: Vec<(u8, f64)>,
    /// Training measurements.
    pub train: Vec<usize>,
    /// Validation measurements.
    pub val: Vec<usize>,
    /// Items only in the validation set ("never-before-seen", Table 3.1 footnote 5).
    pub unseen: Vec<String>,
    /// The thesis's number for it (percent or MAE in hPa), if it reports one.
    pub paper: Option<f64>,
    /// The thesis's figure.
    pub figure: &'static str,
}

fn action_tuple(s: Squeeze) -> (u8, f64) {
    (s.configuration.id(), s.speed.rad_s())
}

/// Build every dataset of Table 3.1 from `lib`, seeded (module docs). `reference` is
/// `../shared/reference/paper3_barrett_lstm.json` (for the thesis's numbers; `None`: none
/// printed).
pub fn table_3_1(
    lib: &Library,
    protocol: &Protocol,
    reference: Option<&serde_json::Value>,
    seed: u64,
) -> Vec<Dataset> {
    let pct = |k: &str| reference.and_then(|r| r["results_percent"][k].as_f64());
    let mae = |k: &str| reference.and_then(|r| r["results_mae_hpa"][k].as_f64());
    let objs = objects();
    let fs = foams();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x07AB_1E31);
    // the validation measurements of the same-action datasets: `validation_per_class` of
    // each class, drawn once per (item, action)
    let mut val_pick: BTreeMap<(&'static str, (u8, u64)), Vec<usize>> = BTreeMap::new();
    let key = |s: Squeeze| {
        (
            s.configuration.id(),
            (s.speed.rad_s() * 10.0).round() as u64,
        )
    };
    for m in &lib.measurements {
        val_pick
            .entry((m.label, key(m.squeeze)))
            .or_insert_with(|| {
                let mut t: Vec<usize> = (0..protocol.measurements).collect();
                t.shuffle(&mut rng);
                t
            });
    }
    let is_val = |m: &Measurement, per_class: usize, n_actions: usize| -> bool {
        // a class spread over `n_actions` actions gives per_class / n_actions of each
        let per_action = per_class.div_ceil(n_actions);
        val_pick[&(m.label, key(m.squeeze))][..per_action].contains(&m.trial)
    };
    let names_all: Vec<&'static str> = objs.iter().map(|o| o.label).collect();
    let names_lateral: Vec<&'static str> = objs
        .iter()
        .filter(|o| o.fits_lateral())
        .map(|o| o.label)
        .collect();
    let collect = |labels: &[&'static str], actions: &[Squeeze]| -> Vec<usize> {
        let mut v = Vec::new();
        for l in labels {
            for a in actions {
                v.extend(lib.of(l, *a));
            }
        }
        v
    };
    let mut out = Vec::new();
    let mut push = |name: &str,
                    task: Task,
                    channels: Channels,
                    train_a: &[Squeeze],
                    val_a: &[Squeeze],
                    train: Vec<usize>,
                    val: Vec<usize>,
                    unseen: Vec<String>,
                    paper: Option<f64>,
                    figure: &'static str| {
        out.push(Dataset {
            name: name.into(),
            task,
            channels,
            train_actions: train_a.iter().map(|s| action_tuple(*s)).collect(),
            val_actions: val_a.iter().map(|s| action_tuple(*s)).collect(),
            train,
            val,
            unseen,
            paper,
            figure,
        });
    };
    let split_same = |idx: Vec<usize>, n_actions: usize| -> (Vec<usize>, Vec<usize>) {
        idx.into_iter().partition(|&i| {
            !is_val(
                &lib.measurements[i],
                protocol.validation_per_class,
                n_actions,
            )
        })
    };
    let foam_names: Vec<&'static str> = fs.iter().map(|f| f.name).collect();
    let both = [squeeze(1, 0.3), squeeze(3, 0.3)];
    // foams (foam20) and its ablations: 4 validation squeezes per foam over both actions
    let (ftr, fva) = split_same(collect(&foam_names, &both), 2);
    for (name, ch, key) in [
        ("foams", Channels::All, "foam20_classification_both_configs"),
        (
            "foams_tactile_only",
            Channels::TactileOnly,
            "ablation_tactile_only",
        ),
        (
            "foams_torque_only",
            Channels::TorqueOnly,
            "ablation_torque_only",
        ),
    ] {
        push(
            name,
            Task::Classes,
            ch,
            &both,
            &both,
            ftr.clone(),
            fva.clone(),
            vec![],
            pct(key),
            if ch == Channels::All { "4.5" } else { "4.6" },
        );
    }
    // the same-action object datasets
    for (name, a, labels, key) in [
        ("action1-03", squeeze(1, 0.3), &names_all, "action1-03"),
        ("action3-03", squeeze(3, 0.3), &names_lateral, "action3-03"),
    ] {
        let (tr, va) = split_same(collect(labels, &[a]), 1);
        push(
            name,
            Task::Classes,
            Channels::All,
            &[a],
            &[a],
            tr,
            va,
            vec![],
            pct(key),
            "4.7",
        );
    }
    // knowledge transfer: train on one action set, validate on another (and switched)
    // (name, training actions, validation actions, lateral labels only, the thesis's keys
    // of the dataset and of its `s` variant, figure)
    type Transfer<'a> = (
        &'a str,
        Vec<Squeeze>,
        Vec<Squeeze>,
        bool,
        Option<&'a str>,
        Option<&'a str>,
        &'a str,
    );
    let transfers: [Transfer<'_>; 6] = [
        (
            "objects1",
            vec![squeeze(1, 0.3)],
            vec![squeeze(1, 0.6)],
            false,
            Some("objects1_0.3_to_0.6_opposite"),
            Some("objects1s_0.6_to_0.3_opposite"),
            "4.10",
        ),
        (
            "objects2",
            vec![squeeze(1, 0.3)],
            vec![squeeze(3, 0.3)],
            true,
            None,
            None,
            "4.8",
        ),
        (
            "objects3",
            vec![squeeze(1, 0.3), squeeze(3, 0.3)],
            vec![squeeze(1, 0.6), squeeze(3, 0.6)],
            false,
            Some("objects3_0.3_to_0.6"),
            Some("objects3s_0.6_to_0.3"),
            "4.9",
        ),
        (
            "objects4",
            vec![squeeze(3, 0.3)],
            vec![squeeze(3, 0.6)],
            true,
            Some("objects4_0.3_to_0.6_lateral"),
            Some("objects4s_0.6_to_0.3_lateral"),
            "4.11",
        ),
        (
            "objects5",
            vec![squeeze(1, 0.3)],
            vec![squeeze(1, 1.2)],
            false,
            Some("objects5_0.3_to_1.2"),
            Some("objects5s_1.2_to_0.3"),
            "4.12 / 4.13",
        ),
        (
            "objects6",
            vec![squeeze(1, 0.6)],
            vec![squeeze(1, 1.2)],
            false,
            Some("objects6_0.6_to_1.2"),
            Some("objects6s_1.2_to_0.6"),
            "4.12 / 4.13",
        ),
    ];
    for (name, tr_a, va_a, lateral_only, k, ks, fig) in transfers {
        // Table 3.1: the lateral-only sets drop the two dice; objects3 keeps them (their
        // opposite squeezes)
        let labels = if lateral_only {
            &names_lateral
        } else {
            &names_all
        };
        let tr = collect(labels, &tr_a);
        let va = collect(labels, &va_a);
        push(
            name,
            Task::Classes,
            Channels::All,
            &tr_a,
            &va_a,
            tr.clone(),
            va.clone(),
            vec![],
            k.and_then(pct),
            fig,
        );
        push(
            &format!("{name}s"),
            Task::Classes,
            Channels::All,
            &va_a,
            &tr_a,
            va,
            tr,
            vec![],
            ks.and_then(pct),
            fig,
        );
    }
    // intervals: seen foams (4 validation squeezes each), then unseen foams per bin
    let opposite = [squeeze(1, 0.3)];
    let lateral = [squeeze(3, 0.3)];
    for (prop, base, unseen_per_bin, fig) in [
        (Property::Elasticity, "stiffbin", [1usize, 2, 1], "4.14"),
        (Property::Density, "densebin", [2usize, 1, 1], "4.15"),
    ] {
        let (tr, va) = split_same(collect(&foam_names, &both), 2);
        push(
            base,
            Task::Intervals(prop),
            Channels::All,
            &both,
            &both,
            tr,
            va,
            vec![],
            if prop == Property::Elasticity {
                pct("stiffbin_seen_foams")
            } else {
                None
            },
            fig,
        );
        // the unseen foams: `unseen_per_bin` of each bin, drawn once for the three datasets
        let mut unseen: Vec<&'static str> = Vec::new();
        for (b, n) in unseen_per_bin.iter().enumerate() {
            let mut in_bin: Vec<&'static str> = fs
                .iter()
                .filter(|f| prop.bin(f) == Some(b))
                .map(|f| f.name)
                .collect();
            in_bin.shuffle(&mut rng);
            unseen.extend(in_bin.into_iter().take(*n));
        }
        let seen: Vec<&'static str> = foam_names
            .iter()
            .copied()
            .filter(|n| !unseen.contains(n))
            .collect();
        for (suffix, actions) in [("2", &both[..]), ("3", &opposite[..]), ("4", &lateral[..])] {
            push(
                &format!("{base}{suffix}"),
                Task::Intervals(prop),
                Channels::All,
                actions,
                actions,
                collect(&seen, actions),
                collect(&unseen, actions),
                unseen.iter().map(|s| s.to_string()).collect(),
                None,
                fig,
            );
        }
    }
    // regression: 3 unseen foams (none of the mislabelled), with and without the
    // mislabelled foams in training; then all foams, no validation (§4.4)
    let mut candidates: Vec<&'static str> = fs
        .iter()
        .filter(|f| !f.mislabelled())
        .map(|f| f.name)
        .collect();
    candidates.shuffle(&mut rng);
    let unseen: Vec<&'static str> = candidates.into_iter().take(3).collect();
    let seen: Vec<&'static str> = foam_names
        .iter()
        .copied()
        .filter(|n| !unseen.contains(n))
        .collect();
    let seen_new: Vec<&'static str> = seen
        .iter()
        .copied()
        .filter(|n| !fs.iter().any(|f| f.name == *n && f.mislabelled()))
        .collect();
    let unseen_s: Vec<String> = unseen.iter().map(|s| s.to_string()).collect();
    push(
        "stiffregres_old",
        Task::Regression,
        Channels::All,
        &both,
        &both,
        collect(&seen, &both),
        collect(&unseen, &both),
        unseen_s.clone(),
        mae("stiffregres_old"),
        "4.16",
    );
    push(
        "stiffregres_new",
        Task::Regression,
        Channels::All,
        &both,
        &both,
        collect(&seen_new, &both),
        collect(&unseen, &both),
        unseen_s,
        mae("stiffregres_new"),
        "4.19",
    );
    for (name, actions, key, fig) in [
        ("experiment", &both[..], "all_foams_both_configs", "4.17"),
        (
            "experiment_a1",
            &opposite[..],
            "all_foams_opposite",
            "4.18a",
        ),
        ("experiment_a3", &lateral[..], "all_foams_lateral", "4.18b"),
    ] {
        push(
            name,
            Task::Regression,
            Channels::All,
            actions,
            &[],
            collect(&foam_names, actions),
            vec![],
            vec![],
            mae(key),
            fig,
        );
    }
    if protocol.only.is_empty() {
        out
    } else {
        out.into_iter()
            .filter(|d| protocol.only.contains(&d.name))
            .collect()
    }
}

/// The outcome of one dataset.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// The dataset.
    pub name: String,
    /// Its task.
    pub task: Task,
    /// Channels.
    pub channels: Channels,
    /// Training / validation sequences.
    pub n_train: usize,
    /// Validation sequences (0: the score is on the training set).
    pub n_val: usize,
    /// Accuracy in percent (classes, intervals) on the validation set.
    pub accuracy_percent: Option<f64>,
    /// MAE in hPa (regression): on the validation set, or on the training set without one.
    pub mae_hpa: Option<f64>,
    /// Class names of the confusion matrix columns (and rows, for classes).
    pub classes: Vec<String>,
    /// Confusion counts: rows = true class (classes) or validation item (intervals),
    /// columns = predicted class.
    pub confusion: Vec<Vec<usize>>,
    /// Row names of `confusion`.
    pub rows: Vec<String>,
    /// Regression: per item, (label hPa, true hPa of the simulated material, mean
    /// prediction, its standard deviation, count).
    pub per_item: Vec<(String, f64, f64, f64, f64, usize)>,
    /// Training-set score (accuracy % or MAE) for comparison.
    pub train_score: f64,
    /// Final training loss.
    pub final_loss: f64,
    /// Wall time of the fit, s.
    pub seconds: f64,
}

fn subset(lib: &Library, idx: &[usize], channels: Channels) -> Vec<Array2<f64>> {
    let keep = channels.keep();
    idx.iter()
        .map(|&i| {
            lib.measurements[i]
                .sequence
                .slice_axis(ndarray::Axis(1), ndarray::Slice::from(keep.clone()))
                .to_owned()
        })
        .collect()
}

/// Train and evaluate one dataset.
///
/// # Errors
/// A dataset without training data or with one class; LSTM errors.
pub fn run_dataset(lib: &Library, ds: &Dataset, protocol: &Protocol, seed: u64) -> Result<Outcome> {
    let t0 = std::time::Instant::now();
    let fs = foams();
    let foam_of = |label: &str| fs.iter().find(|f| f.name == label);
    let xtr = subset(lib, &ds.train, ds.channels);
    let xva = subset(lib, &ds.val, ds.channels);
    let label = |i: usize| lib.measurements[i].label;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let fit_seed: u64 = rng.random();
    match ds.task {
        Task::Classes | Task::Intervals(_) => {
            let (names, class_of): (Vec<String>, Box<dyn Fn(usize) -> usize>) = match ds.task {
                Task::Intervals(p) => (
                    p.bin_names(),
                    Box::new(move |i| {
                        foam_of(label(i))
                            .and_then(|f| p.bin(f))
                            .unwrap_or(usize::MAX)
                    }),
                ),
                _ => {
                    let mut names: Vec<String> =
                        ds.train.iter().map(|&i| label(i).to_string()).collect();
                    names.sort();
                    names.dedup();
                    let n2 = names.clone();
                    (
                        names,
                        Box::new(move |i| {
                            n2.iter().position(|n| n == label(i)).unwrap_or(usize::MAX)
                        }),
                    )
                }
            };
            let ytr: Vec<usize> = ds.train.iter().map(|&i| class_of(i)).collect();
            let yva: Vec<usize> = ds.val.iter().map(|&i| class_of(i)).collect();
            if ytr.iter().chain(&yva).any(|&c| c == usize::MAX) {
                return Err(EvalError::Core(tactile_core::Error::param(
                    "dataset",
                    &ds.name,
                    "a validation item has no class in training",
                )));
            }
            let params = LstmParams {
                arch: protocol.arch(
                    if matches!(ds.task, Task::Classes) {
                        protocol.epochs_classes
                    } else {
                        protocol.epochs_intervals
                    },
                    fit_seed,
                ),
                optimizer: Optimizer::Adam {
                    learning_rate: protocol.adam_lr,
                    beta1: 0.9,
                    beta2: 0.999,
                    epsilon: 1e-8,
                    amsgrad: true,
                },
                class_weight: if matches!(ds.task, Task::Intervals(_)) {
                    ClassWeight::Balanced
                } else {
                    ClassWeight::Uniform
                },
            };
            let model = params.check().map_err(EvalError::Core)?;
            let fitted = model.fit_lstm(&xtr, &ytr).map_err(EvalError::Core)?;
            let final_loss = fitted.loss_curve().last().copied().unwrap_or(f64::NAN);
            let ptr = fitted.predict(&xtr).map_err(EvalError::Core)?;
            let train_acc = 100.0 * crate::metrics::accuracy(&ytr, &ptr)?;
            let pva = fitted.predict(&xva).map_err(EvalError::Core)?;
            let (rows, confusion) = match ds.task {
                Task::Intervals(_) => {
                    // one row per validation foam (the thesis's per-foam matrices)
                    let mut rows: Vec<String> =
                        ds.val.iter().map(|&i| label(i).to_string()).collect();
                    rows.sort_by_key(|n| {
                        (
                            foam_of(n).map_or(0, |f| (f.cv40_label_kpa * 10.0) as i64),
                            n.clone(),
                        )
                    });
                    rows.dedup();
                    let mut cm = vec![vec![0usize; names.len()]; rows.len()];
                    for (k, &i) in ds.val.iter().enumerate() {
                        let r = rows.iter().position(|n| n == label(i)).unwrap_or(0);
                        cm[r][pva[k]] += 1;
                    }
                    (rows, cm)
                }
                _ => {
                    let cm = ConfusionMatrix::new(&yva, &pva, &names)?;
                    (names.clone(), cm.counts)
                }
            };
            let acc = if yva.is_empty() {
                None
            } else {
                Some(100.0 * crate::metrics::accuracy(&yva, &pva)?)
            };
            Ok(Outcome {
                name: ds.name.clone(),
                task: ds.task,
                channels: ds.channels,
                n_train: xtr.len(),
                n_val: xva.len(),
                accuracy_percent: acc,
                mae_hpa: None,
                classes: names,
                confusion,
                rows,
                per_item: vec![],
                train_score: train_acc,
                final_loss,
                seconds: t0.elapsed().as_secs_f64(),
            })
        }
        Task::Regression => {
            let target = |i: usize| foam_of(label(i)).map_or(f64::NAN, |f| f.cv40_label_kpa * 10.0);
            let ytr: Vec<f64> = ds.train.iter().map(|&i| target(i)).collect();
            let yva: Vec<f64> = ds.val.iter().map(|&i| target(i)).collect();
            let params = LstmRegressorParams {
                arch: protocol.arch(protocol.epochs_regression, fit_seed),
                optimizer: Optimizer::Sgd {
                    learning_rate: protocol.sgd_lr,
                    momentum: 0.9,
                },
                loss: RegressionLoss::SmoothL1 { beta: 1.0 },
            };
            let model = params.check().map_err(EvalError::Core)?;
            // the targets are standardised on the training set and the predictions mapped
            // back (module docs: chosen on the development seed; the raw hPa targets left the
            // SGD fit near the mean)
            let (mu, sd) = crate::metrics::mean_std(&ytr);
            let sd = if sd > 0.0 { sd } else { 1.0 };
            let ztr: Vec<f64> = ytr.iter().map(|y| (y - mu) / sd).collect();
            let fitted = model.fit_lstm(&xtr, &ztr).map_err(EvalError::Core)?;
            let final_loss = fitted.loss_curve().last().copied().unwrap_or(f64::NAN);
            let back = |z: Vec<f64>| -> Vec<f64> { z.into_iter().map(|z| mu + sd * z).collect() };
            let ptr = back(fitted.predict(&xtr).map_err(EvalError::Core)?);
            let train_mae = crate::metrics::mae(&ytr, &ptr)?;
            let (idx, y, p) = if ds.val.is_empty() {
                (&ds.train, ytr.clone(), ptr.clone())
            } else {
                let pva = back(fitted.predict(&xva).map_err(EvalError::Core)?);
                (&ds.val, yva, pva)
            };
            let m = crate::metrics::mae(&y, &p)?;
            let mut by: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
            for (k, &i) in idx.iter().enumerate() {
                by.entry(label(i)).or_default().push(p[k]);
            }
            let mut per_item: Vec<_> = by
                .into_iter()
                .map(|(n, v)| {
                    let (mu, sd) = crate::metrics::mean_std(&v);
                    let f = foam_of(n);
                    (
                        n.to_string(),
                        f.map_or(f64::NAN, |f| f.cv40_label_kpa * 10.0),
                        f.map_or(f64::NAN, |f| f.cv40_true_kpa * 10.0),
                        mu,
                        sd,
                        v.len(),
                    )
                })
                .collect();
            per_item.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            Ok(Outcome {
                name: ds.name.clone(),
                task: ds.task,
                channels: ds.channels,
                n_train: xtr.len(),
                n_val: xva.len(),
                accuracy_percent: None,
                mae_hpa: Some(m),
                classes: vec![],
                confusion: vec![],
                rows: vec![],
                per_item,
                train_score: train_mae,
                final_loss,
                seconds: t0.elapsed().as_secs_f64(),
            })
        }
    }
}

/// A dataset's seed offset from its name (FNV-1a), so a dataset trains the same whatever
/// else runs beside it.
fn name_seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Train every dataset (two at a time on two cores: each fit is single-threaded).
///
/// # Errors
/// The first dataset's error.
pub fn run_all(
    lib: &Library,
    datasets: &[Dataset],
    protocol: &Protocol,
    seed: u64,
) -> Result<Vec<Outcome>> {
    datasets
        .par_iter()
        .map(|ds| run_dataset(lib, ds, protocol, seed ^ name_seed(&ds.name)))
        .collect()
}

/// One line of the §4.6-style summary: which action for which property, from our numbers.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    /// The question.
    pub question: String,
    /// The comparison (our numbers).
    pub evidence: String,
    /// What our numbers say.
    pub answer: String,
    /// What the thesis said.
    pub thesis: String,
}

fn score(outcomes: &[Outcome], name: &str) -> Option<f64> {
    outcomes
        .iter()
        .find(|o| o.name == name)
        .and_then(|o| o.accuracy_percent.or(o.mae_hpa))
}

/// The action-selection summary of §4.6 from `outcomes` (a line only where both sides of a
/// comparison were run).
pub fn action_selection(outcomes: &[Outcome]) -> Vec<Finding> {
    let mut out = Vec::new();
    let s = |n: &str| score(outcomes, n);
    let f = |v: f64| format!("{v:.2}");
    // density: configuration 1 vs 3 on unseen foams
    if let (Some(a1), Some(a3)) = (s("densebin3"), s("densebin4")) {
        out.push(Finding {
            question: "density interval of unseen foams: which configuration?".into(),
            evidence: format!("densebin3 (1, 0.3) {} % vs densebin4 (3, 0.3) {} %", f(a1), f(a3)),
            answer: pick(a1, a3, "configuration 1 (opposite)", "configuration 3 (lateral)", 5.0),
            thesis: "configuration 1 reached 100 % (densebin3); §4.6's text says configuration 3 — the two disagree".into(),
        });
    }
    if let (Some(a1), Some(a3)) = (s("stiffbin3"), s("stiffbin4")) {
        out.push(Finding {
            question: "elasticity interval of unseen foams: which configuration?".into(),
            evidence: format!(
                "stiffbin3 (1, 0.3) {} % vs stiffbin4 (3, 0.3) {} %",
                f(a1),
                f(a3)
            ),
            answer: pick(
                a1,
                a3,
                "configuration 1 (opposite)",
                "configuration 3 (lateral)",
                5.0,
            ),
            thesis: "no configuration superior".into(),
        });
    }
    // speed: slow→fast vs fast→slow
    let pairs = [
        ("objects1", "objects1s"),
        ("objects3", "objects3s"),
        ("objects4", "objects4s"),
        ("objects5", "objects5s"),
        ("objects6", "objects6s"),
    ];
    let mut up = Vec::new();
    let mut down = Vec::new();
    for (a, b) in pairs {
        if let (Some(x), Some(y)) = (s(a), s(b)) {
            up.push(x);
            down.push(y);
        }
    }
    if !up.is_empty() {
        let mu = up.iter().sum::<f64>() / up.len() as f64;
        let md = down.iter().sum::<f64>() / down.len() as f64;
        let wins = up.iter().zip(&down).filter(|(u, d)| u > d).count();
        out.push(Finding {
            question: "object classes: train at the lower or the higher speed?".into(),
            evidence: format!(
                "lower → higher {} % vs higher → lower {} % (mean of {} pairs; lower wins {} of them)",
                f(mu),
                f(md),
                up.len(),
                wins
            ),
            // a side wins only with the better mean and most of the pairs
            answer: if mu > md + 3.0 && 2 * wins > up.len() {
                "train at the lower speed".into()
            } else if md > mu + 3.0 && 2 * wins < up.len() {
                "train at the higher speed".into()
            } else {
                format!(
                    "no consistent difference (the lower speed wins {wins} of {} pairs)",
                    up.len()
                )
            },
            thesis: "train at the lower speed (all five pairs)".into(),
        });
    }
    if let (Some(t), Some(q)) = (s("foams_tactile_only"), s("foams_torque_only")) {
        out.push(Finding {
            question: "foam classes: which sensor?".into(),
            evidence: format!("tactile + joints {} % vs torque + joints {} %", f(t), f(q)),
            answer: pick(t, q, "the taxels", "the fingertip torques", 3.0),
            thesis: "the taxels (90.00 vs 62.50)".into(),
        });
    }
    if let (Some(a1), Some(a3)) = (s("experiment_a1"), s("experiment_a3")) {
        out.push(Finding {
            question: "elasticity regression (training fit): which configuration?".into(),
            evidence: format!("MAE (1, 0.3) {} hPa vs (3, 0.3) {} hPa", f(a1), f(a3)),
            answer: pick(
                a3,
                a1,
                "configuration 1 (opposite)",
                "configuration 3 (lateral)",
                0.5,
            ),
            thesis: "consistent across configurations (4.17 vs 4.40)".into(),
        });
    }
    out.push(Finding {
        question: "objects larger than 70 mm?".into(),
        evidence: "the simulator refuses the lateral squeeze of the blue (90 mm) and pink (75 mm) dice (they fall out)".into(),
        answer: "configuration 1 (opposite)".into(),
        thesis: "configuration 1 (opposite)".into(),
    });
    out
}

/// `a_name` when `a` beats `b` by more than `margin`, `b_name` the other way, else "no
/// clear difference".
fn pick(a: f64, b: f64, a_name: &str, b_name: &str, margin: f64) -> String {
    if a > b + margin {
        a_name.into()
    } else if b > a + margin {
        b_name.into()
    } else {
        format!("no clear difference (within {margin})")
    }
}

#[cfg(test)]
mod tests;
