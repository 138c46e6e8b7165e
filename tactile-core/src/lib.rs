#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod dataset;
mod descriptor;
mod device;
mod error;
mod layout;
mod model;
pub mod quote;
mod reading;
mod registry;
mod scan;
mod sequence;

#[cfg(feature = "proptest-support")]
pub mod strategies;
#[cfg(feature = "testkit")]
pub mod testkit;

pub use dataset::{
    ImageDataset, Labels, SequenceDataset, TabularDataset, check_finite, check_fit_input,
    check_labels, check_predict_input,
};
pub use descriptor::{Descriptor, FittedDescriptor};
pub use device::{Gripper, Sensor};
pub use error::{Error, Result};
pub use layout::{Grid, JointSpec, JointUnit, PadSpec, SensorSpec, Taxel, TaxelLayout, Unit};
pub use model::{
    Classifier, FittedClassifier, FittedRegressor, ParamGuard, Regressor, ScoreKind, Scores,
    Transduction, TransductiveClassifier,
};
pub use reading::{Action, Frame, ObjectId, PadReading, Recording};
pub use registry::{Factory, PluginConfig, PluginTable, Registry, params_from_json};
pub use scan::RasterScan;
pub use sequence::{
    FittedSequenceClassifier, FittedSequenceRegressor, SequenceClassifier, SequenceRegressor,
    check_sequence_fit_input, check_sequence_targets, check_sequences,
};

/// Re-exported so downstream crates name one ndarray.
pub use ndarray;
/// Re-exported for `#[typetag::serde]` on implementations of the fitted-model traits.
pub use typetag;
