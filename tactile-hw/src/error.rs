//! The error type of `tactile-hw`.
//!
//! Every variant that can happen in the middle of an action keeps what had already been
//! read: `partial` holds the frames recorded before the failure (for the strain-gauge
//! gripper: the pressure levels already recorded, see
//! [`crate::strain_gripper`]'s frame contract) and `after_samples` counts every sample the
//! device delivered during the action (including the contact-search samples that never
//! become frames). Nothing read is silently dropped.

use tactile_core::{Action, Frame, ObjectId, Recording};

/// What can go wrong with a device, simulated or real.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HwError {
    /// A contract error of `tactile-core` (bad configuration, unknown primitive...).
    #[error(transparent)]
    Core(#[from] tactile_core::Error),

    /// The byte stream failed (an I/O error that is neither a timeout nor a hang-up).
    #[error(
        "transport error on {port}: {reason} ({} frame(s) kept in the error); check the cable and the port settings",
        partial.len()
    )]
    Transport {
        /// Port or stream name.
        port: String,
        /// What the operating system said.
        reason: String,
        /// Samples delivered during the action before the failure.
        after_samples: usize,
        /// Frames recorded before the failure.
        partial: Vec<Frame>,
    },

    /// The device sent a line that does not follow the protocol.
    #[error(
        "protocol error on {port}, line {line_no}: got \"{}\", expected {expected} ({} frame(s) kept in the error)",
        tactile_core::quote::quote(.line),
        partial.len()
    )]
    Protocol {
        /// Port or stream name.
        port: String,
        /// 1-based number of the offending line received on this connection.
        line_no: u64,
        /// The offending line, without its line ending (lossily decoded if not ASCII).
        line: String,
        /// What the protocol expected at that point.
        expected: String,
        /// Samples delivered during the action before the bad line.
        after_samples: usize,
        /// Frames recorded before the bad line.
        partial: Vec<Frame>,
    },

    /// The device closed the connection (end of stream, hang-up, broken pipe).
    #[error(
        "device on {port} disconnected after {after_samples} sample(s) of this action ({} frame(s) kept in the error); reconnect and repeat the action",
        partial.len()
    )]
    Disconnected {
        /// Port or stream name.
        port: String,
        /// Samples delivered during the action before the hang-up.
        after_samples: usize,
        /// Frames recorded before the hang-up.
        partial: Vec<Frame>,
    },

    /// The device did not complete a line within the read timeout.
    #[error(
        "timeout on {port}: no complete line within {timeout_ms} ms while waiting for {expected} ({} frame(s) kept in the error); is the device powered and running the right sketch?",
        partial.len()
    )]
    Timeout {
        /// Port or stream name.
        port: String,
        /// The read timeout, milliseconds.
        timeout_ms: u64,
        /// What was being waited for.
        expected: String,
        /// Samples delivered during the action before the timeout.
        after_samples: usize,
        /// Frames recorded before the timeout.
        partial: Vec<Frame>,
    },

    /// The device answered with an `ERR <message>` line.
    #[error(
        "device on {port} reported an error: {} ({} frame(s) kept in the error)",
        tactile_core::quote::quote(.message),
        partial.len()
    )]
    DeviceError {
        /// Port or stream name.
        port: String,
        /// The device's message.
        message: String,
        /// Samples delivered during the action before the error.
        after_samples: usize,
        /// Frames recorded before the error.
        partial: Vec<Frame>,
    },

    /// The handshake found a device speaking another protocol or protocol version.
    #[error(
        "device on {port} speaks \"{}\", this host needs {expected:?}; flash the matching sketch",
        tactile_core::quote::quote(.got)
    )]
    Handshake {
        /// Port or stream name.
        port: String,
        /// The greeting the host expects (device name and version).
        expected: String,
        /// The greeting the device sent.
        got: String,
    },

    /// The gripper closed over its whole travel without the bridge rising above its
    /// no-load baseline: no object between the fingers, or an object thinner than the
    /// closed gap.
    #[error(
        "no contact after {microsteps} micro-steps ({travel_mm:.1} mm of finger travel): is an object between the fingers? ({} frame(s) of earlier rotations kept in the error)",
        partial.len()
    )]
    NoContact {
        /// Micro-steps closed while searching.
        microsteps: u32,
        /// Finger travel covered while searching, millimetres.
        travel_mm: f64,
        /// Frames of earlier rotations of the same action.
        partial: Vec<Frame>,
    },

    /// The action would drive the fingers beyond their mechanical travel.
    #[error(
        "travel limit: {requested_microsteps} micro-steps requested, the fingers close fully after {limit_microsteps} ({} frame(s) kept in the error)",
        partial.len()
    )]
    TravelLimit {
        /// Position (micro-steps from open) the action asked for.
        requested_microsteps: u32,
        /// Fully closed position, micro-steps from open.
        limit_microsteps: u32,
        /// Frames recorded before the limit was hit.
        partial: Vec<Frame>,
    },
}

/// `Result` with [`HwError`].
pub type Result<T, E = HwError> = std::result::Result<T, E>;

impl HwError {
    /// The frames recorded before the failure (empty for errors that happen before
    /// anything is read).
    ///
    /// ```
    /// # use tactile_hw::HwError;
    /// let e = HwError::Disconnected { port: "pty".into(), after_samples: 3, partial: vec![] };
    /// assert!(e.partial_frames().is_empty());
    /// ```
    pub fn partial_frames(&self) -> &[Frame] {
        self.progress().unwrap_or(&[])
    }

    /// The frames of an error raised mid-action (the variants that carry progress), or
    /// `None` for an error raised before or outside an action.
    fn progress(&self) -> Option<&[Frame]> {
        match self {
            HwError::Transport { partial, .. }
            | HwError::Protocol { partial, .. }
            | HwError::Disconnected { partial, .. }
            | HwError::Timeout { partial, .. }
            | HwError::DeviceError { partial, .. }
            | HwError::TravelLimit { partial, .. }
            | HwError::NoContact { partial, .. } => Some(partial),
            _ => None,
        }
    }

    /// Attach the frames recorded so far and the number of samples delivered during the
    /// action to an error raised below the acquisition procedure (the transport layer
    /// knows neither). Replaces frames already inside the error: the procedure always
    /// passes everything it recorded.
    pub fn with_progress(mut self, frames: &[Frame], samples: usize) -> Self {
        match &mut self {
            HwError::Transport {
                partial,
                after_samples,
                ..
            }
            | HwError::Protocol {
                partial,
                after_samples,
                ..
            }
            | HwError::Disconnected {
                partial,
                after_samples,
                ..
            }
            | HwError::Timeout {
                partial,
                after_samples,
                ..
            }
            | HwError::DeviceError {
                partial,
                after_samples,
                ..
            } => {
                *partial = frames.to_vec();
                *after_samples = samples;
            }
            HwError::TravelLimit { partial, .. } | HwError::NoContact { partial, .. } => {
                *partial = frames.to_vec()
            }
            _ => {}
        }
        self
    }
}

impl HwError {
    /// The core error of a failed action, for [`tactile_core::Gripper::execute`]: a
    /// failure during the action (transport, protocol, disconnect, timeout, device `ERR`,
    /// travel limit, no contact) becomes [`tactile_core::Error::Interrupted`], whose
    /// recording (`device`, `object`, `action`, `trial` as a complete one would carry, and
    /// the frames read so far) keeps everything read before the failure; other errors
    /// convert as [`From`] does.
    ///
    /// ```
    /// # use tactile_hw::HwError;
    /// use tactile_core::{Action, Frame};
    /// let e = HwError::Disconnected { port: "pty".into(), after_samples: 3, partial: vec![Frame::default(); 2] };
    /// let action = Action { primitive: "palpate".into(), configuration: vec![0.0], speed: 400.0 };
    /// let core = e.into_core_for("gripper", None, &action, 5);
    /// let rec = core.partial_recording().unwrap();
    /// assert_eq!((rec.frames.len(), rec.trial, rec.action.primitive.as_str()), (2, 5, "palpate"));
    /// assert!(core.to_string().contains("disconnected"), "{core}");
    /// ```
    pub fn into_core_for(
        self,
        device: &str,
        object: Option<ObjectId>,
        action: &Action,
        trial: u32,
    ) -> tactile_core::Error {
        let Some(frames) = self.progress().map(<[Frame]>::to_vec) else {
            return self.into();
        };
        let reason = self.to_string();
        tactile_core::Error::Interrupted {
            reason,
            partial: Box::new(Recording {
                device: device.to_owned(),
                object,
                action: action.clone(),
                trial,
                frames,
            }),
        }
    }
}

/// Map a device error onto the core contract error without the action's context: the
/// message keeps the counts, the frames are dropped. [`tactile_core::Gripper`]
/// implementations use [`HwError::into_core_for`] instead, which keeps them.
impl From<HwError> for tactile_core::Error {
    fn from(e: HwError) -> Self {
        match e {
            HwError::Core(inner) => inner,
            HwError::Transport { ref port, .. }
            | HwError::Protocol { ref port, .. }
            | HwError::Disconnected { ref port, .. }
            | HwError::Timeout { ref port, .. }
            | HwError::DeviceError { ref port, .. }
            | HwError::Handshake { ref port, .. } => tactile_core::Error::Device {
                device: port.clone(),
                reason: e.to_string(),
            },
            other => tactile_core::Error::Device {
                device: "strain-gauge-gripper".into(),
                reason: other.to_string(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_huge_or_garbled_line_is_quoted_short_on_one_line() {
        let line = format!("P {}\r\n\u{1b}[2J", "9".repeat(200_000));
        let e = HwError::Protocol {
            port: "/dev/ttyACM0".into(),
            line_no: 3,
            line: line.clone(),
            expected: "a `P <6 values>` line".into(),
            after_samples: 0,
            partial: vec![],
        };
        let msg = e.to_string();
        assert!(msg.len() < 300, "{} bytes", msg.len());
        assert_eq!(msg.lines().count(), 1, "{msg}");
        assert!(msg.contains("… (200008 bytes)"), "{msg}");
        let e = HwError::Handshake {
            port: "p".into(),
            expected: "HELLO x 1".into(),
            got: line,
        };
        assert!(e.to_string().len() < 300);
    }

    #[test]
    fn with_progress_fills_partial_and_count() {
        let e = HwError::Timeout {
            port: "p".into(),
            timeout_ms: 10,
            expected: "V line".into(),
            after_samples: 0,
            partial: vec![],
        };
        let f = Frame::default();
        let e = e.with_progress(&[f.clone(), f], 7);
        assert_eq!(e.partial_frames().len(), 2);
        assert!(matches!(
            e,
            HwError::Timeout {
                after_samples: 7,
                ..
            }
        ));
        assert!(e.to_string().contains("2 frame(s)"));
    }

    #[test]
    fn converts_to_core_device_error() {
        let e = HwError::Disconnected {
            port: "/dev/pts/3".into(),
            after_samples: 4,
            partial: vec![],
        };
        match tactile_core::Error::from(e) {
            tactile_core::Error::Device { device, reason } => {
                assert_eq!(device, "/dev/pts/3");
                assert!(reason.contains("after 4 sample"));
            }
            other => panic!("unexpected {other:?}"),
        }
        let core = tactile_core::Error::param("x", 1, "bad");
        assert!(matches!(
            tactile_core::Error::from(HwError::from(core)),
            tactile_core::Error::InvalidParam { .. }
        ));
    }
}
