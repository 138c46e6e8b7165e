#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod error;

pub mod strain_gripper;
pub mod takktile;
pub mod transport;

pub use error::{HwError, Result};
