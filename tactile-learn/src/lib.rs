#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod error;

pub mod decision_tree;
pub mod emr;
pub mod kde_nb;
pub mod kmeans;
pub mod knn;
mod linalg;
pub mod lstm;
pub mod mlp;
pub mod naive_bayes;
pub mod pca;
pub mod preprocessing;
pub mod som;
pub mod svm;
pub mod synthetic;
#[cfg(test)]
mod test_support;
mod vmath;

pub use decision_tree::{Criterion, DecisionTree, DecisionTreeModel, DecisionTreeParams, Pruning};
pub use emr::{Emr, EmrFit, EmrParams};
pub use error::{LearnError, Result};
pub use kde_nb::{Bandwidth, KdeNb, KdeNbModel, KdeNbParams};
pub use kmeans::{KMeans, KMeansInit, KMeansModel, KMeansParams};
pub use knn::{Distance, Euclidean, Knn, KnnModel, KnnParams, Mahalanobis, Weights};
pub use lstm::{
    FittedLstm, FittedLstmRegressor, Lstm, LstmParams, LstmRegressor, LstmRegressorParams,
};
pub use mlp::{FittedMlp, Mlp, MlpParams};
pub use naive_bayes::{GaussianNb, GaussianNbModel, GaussianNbParams};
pub use preprocessing::{StandardScaler, Standardized, StandardizedModel, maybe_standardized};
pub use svm::{FittedSvm, Svm, SvmParams};

use tactile_core::Registry;

/// Register every built-in learner of this crate in `reg` (names as in `tactile eval
/// --classifiers`; EMR in the `transductive` table).
///
/// # Errors
/// [`tactile_core::Error::DuplicatePlugin`] when a name is already taken.
pub fn register(reg: &mut Registry) -> tactile_core::Result<()> {
    naive_bayes::register(reg)?;
    kde_nb::register(reg)?;
    knn::register(reg)?;
    decision_tree::register(reg)?;
    svm::register(reg)?;
    mlp::register(reg)?;
    lstm::register(reg)?;
    emr::register(reg)?;
    Ok(())
}
