#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod error;

pub mod cv;
pub mod io;
pub mod metrics;
pub mod report;
pub mod split;

pub use error::{EvalError, Result};
