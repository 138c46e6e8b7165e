//! Hardware contracts: a [`Sensor`] reads one pad, a [`Gripper`] executes actions and
//! returns [`Recording`]s.
//!
//! Both are synchronous and `Send`; every device in `tactile-hw` ships a simulator that
//! implements the same trait, so everything runs without hardware.

use std::ops::ControlFlow;

use crate::{
    Action, Frame, JointSpec, PadReading, PadSpec, Recording, Result, SensorSpec, TaxelLayout,
};

/// One tactile pad that can be read.
///
/// Contract:
/// - [`Sensor::read`] returns exactly `layout().len()` values in `spec().unit`, each within
///   `spec().range_min ..= spec().range_max`.
/// - A disconnected or failing device returns [`crate::Error::Device`] (or `Io`), never
///   panics and never returns made-up values.
pub trait Sensor: Send {
    /// Device name, e.g. `"takktile-2x3"`.
    fn name(&self) -> &str;

    /// The pad: layout and measurement spec.
    fn pad(&self) -> &PadSpec;

    /// Taxel layout of the pad.
    fn layout(&self) -> &TaxelLayout {
        &self.pad().layout
    }

    /// Range, resolution, rate and noise.
    fn spec(&self) -> &SensorSpec {
        &self.pad().spec
    }

    /// Read one frame of the pad.
    ///
    /// # Errors
    /// [`crate::Error::Device`] or [`crate::Error::Io`] when the device cannot deliver.
    fn read(&mut self) -> Result<PadReading>;
}

/// A gripper or hand with tactile pads that executes exploratory action primitives.
///
/// Contract:
/// - [`Gripper::execute`] performs one action and returns its [`Recording`], whose frames
///   carry one [`PadReading`] per entry of [`Gripper::pads`] (in that order) and one joint
///   position per entry of [`Gripper::joints`].
/// - An action the device does not know, or a configuration outside its limits, is an
///   [`crate::Error::InvalidParam`] or [`crate::Error::Unsupported`] before anything moves.
/// - When the transport fails mid-action, the error is returned and nothing already read is
///   discarded: it is a [`crate::Error::Interrupted`] whose recording holds every frame
///   read before the failure ([`crate::Error::partial_recording`]). Errors before the
///   first motion (bad parameters, a failed handshake) are the plain variants.
/// - Simulators are deterministic given their seed.
pub trait Gripper: Send {
    /// Device name, e.g. `"strain-gauge-gripper"`.
    fn name(&self) -> &str;

    /// The joints, in the order of [`Frame::joint_positions`].
    fn joints(&self) -> &[JointSpec];

    /// The tactile pads, in the order of [`Frame::pads`].
    fn pads(&self) -> &[PadSpec];

    /// Names of the action primitives [`Gripper::execute`] accepts.
    fn primitives(&self) -> Vec<String>;

    /// Execute one action primitive and return what was recorded.
    ///
    /// # Errors
    /// As described in the trait contract.
    fn execute(&mut self, action: &Action) -> Result<Recording>;

    /// Execute an action and hand every frame to `on_frame` as it arrives; the callback may
    /// stop the action early with [`ControlFlow::Break`] (live recognition, the fewest
    /// touches). Returns the frames delivered so far as a recording.
    ///
    /// The default runs [`Gripper::execute`] and replays its frames, which is right for
    /// simulators; real devices override it to stream.
    ///
    /// # Errors
    /// As [`Gripper::execute`].
    fn execute_streaming(
        &mut self,
        action: &Action,
        on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
    ) -> Result<Recording> {
        let mut rec = self.execute(action)?;
        let mut kept = 0;
        for f in &rec.frames {
            kept += 1;
            if on_frame(f).is_break() {
                break;
            }
        }
        rec.frames.truncate(kept);
        Ok(rec)
    }
}
