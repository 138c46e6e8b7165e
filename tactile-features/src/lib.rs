#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod bag_of_keypoints;
pub mod bow;
pub mod contact;
mod error;
pub mod grasp_series;
pub mod image_pca;
pub mod outline;
pub mod preprocess;
pub mod pressure;
pub mod shape;
pub mod simplify;
pub mod tactile_sift;
pub mod threshold;

pub use bag_of_keypoints::{
    BagOfKeypoints, BagOfKeypointsParams, FittedBagOfKeypoints, Palpation, PalpationSet,
};
pub use bow::{BagOfWords, BagOfWordsParams, Codebook, FittedBagOfWords, HistogramNorm};
pub use contact::{
    ContactNorm, ContactNormParams, Moments, PressureNorm, binarize, equalize_hist, moments,
};
pub use error::{FeatureError, Result};
pub use image_pca::{FittedImagePca, ImagePca, ImagePcaParams};
pub use outline::{OuterFrame, outer_frame};
pub use preprocess::{Preprocess, PreprocessParams, Preprocessed};
pub use pressure::{PressureDescriptor, PressureMode, PressureParams};
pub use shape::{ShapeClass, ShapeEstimate, ShapeEstimator, ShapeParams, estimate_shape};
pub use simplify::{douglas_peucker, douglas_peucker_closed, outline_length, paper_epsilon};
pub use tactile_sift::{TactileSift, TactileSiftExtractor, TactileSiftParams, tactile_sift};
pub use threshold::{BaselineParams, TaxelMap, ThresholdRule, per_taxel_map};

use tactile_core::Registry;

/// Register every built-in descriptor of this crate in `reg` (`"pressure"`,
/// `"tactile_sift"`, `"tactile_sift_bow"`, `"pca"`).
///
/// # Errors
/// [`tactile_core::Error::DuplicatePlugin`] when a name is already taken.
pub fn register(reg: &mut Registry) -> tactile_core::Result<()> {
    pressure::register(reg)?;
    tactile_sift::register(reg)?;
    bow::register(reg)?;
    image_pca::register(reg)
}
