//! Feature extraction contract: a [`Descriptor`] is fitted (or not) on training inputs and
//! gives a [`FittedDescriptor`] that maps one input to a fixed-length feature vector.

use ndarray::Array2;

use crate::{Error, Result};

/// A feature extractor for inputs of type `I` (a [`crate::Recording`], an image as
/// `Array2<f64>`, a sequence as `Array2<f64>` of time × channels ...).
///
/// Stateless descriptors (paper 1's pressure descriptor) ignore the training inputs and
/// return themselves; fitted ones (PCA, a bag-of-words vocabulary) learn from them. Fit it
/// inside each training fold only, never on test data.
///
/// Contract:
/// - `fit` on an empty slice is [`Error::Empty`] for descriptors that learn, and allowed for
///   stateless ones.
/// - `fit` is deterministic given the descriptor's seed; it never modifies the inputs.
pub trait Descriptor<I>: Send + Sync {
    /// Short name, e.g. `"pressure"`.
    fn name(&self) -> &str;

    /// Learn from training inputs (or not) and return the applicable descriptor.
    ///
    /// # Errors
    /// [`Error::Empty`], [`Error::ShapeMismatch`], [`Error::NonFinite`], or
    /// implementation-specific errors.
    fn fit(&self, train: &[I]) -> Result<Box<dyn FittedDescriptor<I>>>;
}

/// A descriptor ready to apply.
///
/// Contract: [`FittedDescriptor::describe`] returns exactly [`FittedDescriptor::len`] finite
/// values, or an error for an input of the wrong shape or with non-finite values.
pub trait FittedDescriptor<I>: Send + Sync {
    /// Short name.
    fn name(&self) -> &str;

    /// Length of every output vector.
    fn len(&self) -> usize;

    /// True when [`FittedDescriptor::len`] is zero (never, for a useful descriptor).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Names of the output features (default `"{name}_{k}"`).
    fn feature_names(&self) -> Vec<String> {
        (0..self.len())
            .map(|k| format!("{}_{k}", self.name()))
            .collect()
    }

    /// Describe one input.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`], [`Error::NonFinite`], [`Error::Empty`].
    fn describe(&self, input: &I) -> Result<Vec<f64>>;

    /// Describe a batch into a samples × features matrix.
    ///
    /// # Errors
    /// As [`FittedDescriptor::describe`], for the first input that fails.
    fn describe_all(&self, inputs: &[I]) -> Result<Array2<f64>> {
        let d = self.len();
        let mut out = Array2::zeros((inputs.len(), d));
        for (i, input) in inputs.iter().enumerate() {
            let v = self.describe(input)?;
            if v.len() != d {
                return Err(Error::shape(
                    format!("output of descriptor {}", self.name()),
                    d,
                    v.len(),
                ));
            }
            out.row_mut(i).assign(&ndarray::ArrayView1::from(&v));
        }
        Ok(out)
    }
}
