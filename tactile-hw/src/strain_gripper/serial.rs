//! The real gripper over a serial line: protocol, client, [`Gripper`], and a device
//! emulator that serves the protocol from the simulator.
//!
//! # Protocol `tactile-strain-gripper`, version 1
//!
//! ASCII lines ending in `\n` (a `\r` before it is ignored), 115200 8N1 on the Uno's USB
//! serial. The host sends one command and waits for its reply; the device may send
//! `# comment` lines at any time (ignored). Any command may be answered `ERR <message>`.
//!
//! | host → device | device → host | meaning |
//! |---|---|---|
//! | `HELLO` | `HELLO tactile-strain-gripper 1` | handshake: device name and protocol version |
//! | `SPEED <microsteps_per_s>` | `OK` | step rate of the following moves |
//! | `ROT <radians>` | `OK` | operator hint: the object is being turned to this rotation (the sketch ignores it; the emulator turns its simulated object) |
//! | `OPEN` | `OK <microsteps>` | open fully; how many micro-steps the fingers moved |
//! | `CLOSE <n>` | `OK` | close `n` micro-steps (`ERR travel limit` beyond full closure) |
//! | `READ` | `V <counts>` | one `analogRead` of the bridge channel, `0 ..= 1023` |
//!
//! The acquisition procedure runs on the host ([`super::acquisition::palpate`]), so the
//! sketch stays a thin command interpreter and the simulator and the real device share one
//! procedure.
//!
//! # Failures
//!
//! Every error of an action carries the frames recorded so far and the number of samples
//! read ([`HwError::partial_frames`]); through the core [`Gripper`] trait the error is a
//! [`tactile_core::Error::Interrupted`] whose recording holds those frames (device, object,
//! action and trial filled in), and they also stay available from
//! [`StrainGaugeGripperSerial::take_partial`].

use std::io::{Read, Write};
use std::ops::ControlFlow;

use tactile_core::{Action, Frame, Gripper, JointSpec, PadSpec, Recording};

use super::acquisition::{GripperShell, StrainDevice};
use super::sim::StrainGripperPhysics;
use super::spec::StrainGripperConfig;
use crate::transport::{LineConfig, LineTransport};
use crate::{HwError, Result};

/// Device name in the handshake.
pub const DEVICE_NAME: &str = "tactile-strain-gripper";
/// Protocol version.
pub const PROTOCOL_VERSION: u32 = 1;

/// The protocol's client: the four device primitives over a [`LineTransport`].
#[derive(Debug)]
pub struct StrainGripperClient<S> {
    transport: LineTransport<S>,
    max_counts: u16,
}

impl<S: Read + Write> StrainGripperClient<S> {
    /// Handshake over `transport` and return the client.
    ///
    /// # Errors
    /// [`HwError::Handshake`] for another device or version; transport errors.
    pub fn connect(mut transport: LineTransport<S>, config: &StrainGripperConfig) -> Result<Self> {
        transport.handshake(DEVICE_NAME, PROTOCOL_VERSION)?;
        Ok(Self {
            transport,
            max_counts: config.max_counts(),
        })
    }

    /// The line transport.
    pub fn transport(&self) -> &LineTransport<S> {
        &self.transport
    }

    /// The line transport, mutably (e.g. to change the timeout).
    pub fn transport_mut(&mut self) -> &mut LineTransport<S> {
        &mut self.transport
    }

    fn ok(&mut self, command: &str) -> Result<Vec<String>> {
        self.transport.send_line(command)?;
        self.transport
            .expect("OK", &format!("`OK` after `{command}`"))
    }
}

impl<S: Read + Write> StrainDevice for StrainGripperClient<S> {
    fn port(&self) -> &str {
        self.transport.port()
    }

    fn set_speed(&mut self, speed_microsteps_per_s: f64) -> Result<()> {
        self.ok(&format!("SPEED {speed_microsteps_per_s}"))
            .map(|_| ())
    }

    fn open(&mut self) -> Result<u32> {
        let args = self.ok("OPEN")?;
        self.transport
            .parse_arg(&args, 0, "micro-steps moved (`OK <microsteps>`)")
    }

    fn set_rotation(&mut self, rotation_rad: f64) -> Result<()> {
        self.ok(&format!("ROT {rotation_rad}")).map(|_| ())
    }

    fn close(&mut self, microsteps: u32) -> Result<()> {
        self.ok(&format!("CLOSE {microsteps}")).map(|_| ())
    }

    fn read_counts(&mut self) -> Result<u16> {
        self.transport.send_line("READ")?;
        let args = self.transport.expect("V", "a `V <counts>` line")?;
        let counts: u16 = self.transport.parse_arg(&args, 0, "ADC counts")?;
        if counts > self.max_counts || args.len() != 1 {
            return Err(self.transport.protocol_error(format!(
                "`V <counts>` with counts in 0..={}",
                self.max_counts
            )));
        }
        Ok(counts)
    }
}

/// Paper 1's gripper on a real Arduino (or anything speaking the protocol), as a core
/// [`Gripper`] with the same primitives and frame contract as the simulator.
#[derive(Debug)]
pub struct StrainGaugeGripperSerial<S> {
    shell: GripperShell,
    client: StrainGripperClient<S>,
}

impl<S: Read + Write + Send> StrainGaugeGripperSerial<S> {
    /// Handshake over `transport`.
    ///
    /// # Errors
    /// A bad configuration; [`HwError::Handshake`]; transport errors.
    pub fn connect(transport: LineTransport<S>, config: StrainGripperConfig) -> Result<Self> {
        let shell = GripperShell::new("strain-gauge-gripper-serial", config)?;
        let client = StrainGripperClient::connect(transport, &shell.config)?;
        Ok(Self { shell, client })
    }

    /// The protocol client.
    pub fn client(&self) -> &StrainGripperClient<S> {
        &self.client
    }

    /// The protocol client, mutably.
    pub fn client_mut(&mut self) -> &mut StrainGripperClient<S> {
        &mut self.client
    }

    /// [`Gripper::execute`] with the device error type, whose error keeps every frame read
    /// before the failure.
    ///
    /// # Errors
    /// Transport and protocol errors (with progress); `InvalidParam` / `Unsupported` for a
    /// bad action, before anything moves.
    pub fn execute_hw(&mut self, action: &Action) -> Result<Recording> {
        self.shell
            .execute(&mut self.client, action, None, &mut |_| {
                ControlFlow::Continue(())
            })
    }

    /// The frames recorded by the last [`Gripper::execute`] that failed (empty after a
    /// success); taking them clears them.
    pub fn take_partial(&mut self) -> Vec<Frame> {
        std::mem::take(&mut self.shell.last_partial)
    }
}

#[cfg(feature = "serial")]
impl StrainGaugeGripperSerial<Box<dyn serialport::SerialPort>> {
    /// Open the serial port `path` at `baud` and handshake.
    ///
    /// # Errors
    /// As [`crate::transport::open_serial`] and [`StrainGaugeGripperSerial::connect`].
    pub fn open(
        path: &str,
        baud: u32,
        config: StrainGripperConfig,
        line: LineConfig,
    ) -> Result<Self> {
        Self::connect(crate::transport::open_serial(path, baud, line)?, config)
    }
}

impl<S: Read + Write + Send> Gripper for StrainGaugeGripperSerial<S> {
    fn name(&self) -> &str {
        &self.shell.name
    }

    fn joints(&self) -> &[JointSpec] {
        &self.shell.joints
    }

    fn pads(&self) -> &[PadSpec] {
        &self.shell.pads
    }

    fn primitives(&self) -> Vec<String> {
        GripperShell::primitives()
    }

    fn execute(&mut self, action: &Action) -> tactile_core::Result<Recording> {
        self.shell
            .execute_core(&mut self.client, action, None, &mut |_| {
                ControlFlow::Continue(())
            })
    }

    /// Streams each level as the device delivers it; a `Break` stops the palpation there
    /// (the fingers open, later rotations are not palpated).
    fn execute_streaming(
        &mut self,
        action: &Action,
        on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
    ) -> tactile_core::Result<Recording> {
        self.shell
            .execute_core(&mut self.client, action, None, on_frame)
    }
}

/// Faults the emulator can inject, counted in `READ` commands answered (1-based).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EmulatorFaults {
    /// Close the connection instead of answering read number `k + 1` (after `k` samples).
    pub hang_up_after_reads: Option<usize>,
    /// Answer read number `k` with this line instead of `V <counts>`.
    pub garble_read: Option<(usize, String)>,
    /// Stop answering anything after `k` reads (keep the line open).
    pub silent_after_reads: Option<usize>,
}

/// What an emulator session did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EmulatorReport {
    /// `READ` commands answered.
    pub reads: usize,
    /// Lines received.
    pub lines: u64,
}

/// A device emulator: answers the protocol from a [`StrainGripperPhysics`], so a test can
/// run the serial gripper end to end (e.g. on one end of `serialport::TTYPort::pair()`, in a
/// thread).
#[derive(Debug)]
pub struct StrainGripperEmulator {
    physics: StrainGripperPhysics,
    faults: EmulatorFaults,
}

impl StrainGripperEmulator {
    /// An emulator of `physics` (place the object first) with `faults`.
    pub fn new(physics: StrainGripperPhysics, faults: EmulatorFaults) -> Self {
        Self { physics, faults }
    }

    /// Serve the protocol on `stream` until the host disconnects or a reply cannot be
    /// delivered (or a hang-up fault fires, which drops the stream). Read timeouts of the
    /// stream are waited through.
    ///
    /// # Errors
    /// Receive errors other than a disconnect or a timeout.
    pub fn serve<S: Read + Write>(mut self, stream: S) -> Result<EmulatorReport> {
        let mut t = LineTransport::new(
            stream,
            "emulator",
            LineConfig {
                timeout: std::time::Duration::from_millis(50),
                max_line_len: 256,
            },
        );
        let mut reads = 0usize;
        loop {
            let line = match t.recv_line("a command") {
                Ok(l) => l,
                Err(HwError::Timeout { .. }) => continue,
                Err(HwError::Disconnected { .. }) => {
                    return Ok(EmulatorReport {
                        reads,
                        lines: t.lines_received(),
                    });
                }
                Err(e) => return Err(e),
            };
            if self.faults.silent_after_reads.is_some_and(|k| reads >= k) {
                continue;
            }
            let mut words = line.split_ascii_whitespace();
            let cmd = words.next().unwrap_or("");
            let arg = words.next();
            let reply = match (cmd, arg) {
                ("HELLO", None) => format!("HELLO {DEVICE_NAME} {PROTOCOL_VERSION}"),
                ("SPEED", Some(a)) => match a.parse::<f64>() {
                    Ok(v) if v > 0.0 && v.is_finite() => "OK".into(),
                    _ => format!("ERR bad speed {a}"),
                },
                ("ROT", Some(a)) => match a.parse::<f64>() {
                    Ok(v) if v.is_finite() => match self.physics.set_rotation(v) {
                        Ok(()) => "OK".into(),
                        Err(e) => format!("ERR {e}"),
                    },
                    _ => format!("ERR bad rotation {a}"),
                },
                ("OPEN", None) => match self.physics.open() {
                    Ok(m) => format!("OK {m}"),
                    Err(e) => format!("ERR {e}"),
                },
                ("CLOSE", Some(a)) => match a.parse::<u32>() {
                    Ok(n) => match self.physics.close(n) {
                        Ok(()) => "OK".into(),
                        Err(e) => format!("ERR {e}"),
                    },
                    Err(_) => format!("ERR bad step count {a}"),
                },
                ("READ", None) => {
                    if self.faults.hang_up_after_reads == Some(reads) {
                        return Ok(EmulatorReport {
                            reads,
                            lines: t.lines_received(),
                        });
                    }
                    reads += 1;
                    match &self.faults.garble_read {
                        Some((k, text)) if *k == reads => text.clone(),
                        _ => match self.physics.read_counts() {
                            Ok(c) => format!("V {c}"),
                            Err(e) => format!("ERR {e}"),
                        },
                    }
                }
                _ => format!("ERR unknown command {line}"),
            };
            // Error messages may hold line breaks; keep the reply one line.
            let reply = reply.replace(['\n', '\r'], " ");
            // A reply that cannot be delivered means the host went away (on a pty, a
            // `tcdrain` racing with the master's close fails as "flush failed"): end the
            // session like a disconnect.
            if t.send_line(&reply).is_err() {
                return Ok(EmulatorReport {
                    reads,
                    lines: t.lines_received(),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strain_gripper::nominal_object;
    use crate::transport::ScriptedStream;

    fn client(script: &str) -> Result<StrainGripperClient<ScriptedStream>> {
        let s = ScriptedStream::new(script);
        StrainGripperClient::connect(
            LineTransport::new(s, "script", LineConfig::default()),
            &StrainGripperConfig::default(),
        )
    }

    #[test]
    fn wrong_greeting_fails_the_handshake() {
        assert!(matches!(
            client("HELLO other-device 1\n"),
            Err(HwError::Handshake { .. })
        ));
        assert!(matches!(client(""), Err(HwError::Disconnected { .. })));
    }

    #[test]
    fn out_of_range_counts_are_protocol_errors() {
        let mut c = client("HELLO tactile-strain-gripper 1\nV 1024\nV 3 4\nV 17\n").unwrap();
        assert!(matches!(
            c.read_counts(),
            Err(HwError::Protocol { line_no: 2, .. })
        ));
        assert!(matches!(
            c.read_counts(),
            Err(HwError::Protocol { line_no: 3, .. })
        ));
        assert_eq!(c.read_counts().unwrap(), 17);
        assert_eq!(
            c.transport().get_ref().written(),
            b"HELLO\nREAD\nREAD\nREAD\n".to_vec()
        );
    }

    #[test]
    fn emulator_answers_a_script() {
        let mut physics = StrainGripperPhysics::new(StrainGripperConfig::default(), 1).unwrap();
        physics.place(Some(nominal_object("apple").unwrap()));
        let input = "HELLO\nSPEED 200\nROT 0\nCLOSE 5\nREAD\nOPEN\nFOO\nCLOSE 999999\n";
        let mut s = ScriptedStream::new(input);
        let report = StrainGripperEmulator::new(physics, EmulatorFaults::default())
            .serve(&mut s)
            .unwrap();
        assert_eq!(report.reads, 1);
        let out = s.written_text();
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "HELLO tactile-strain-gripper 1");
        assert_eq!(&lines[1..4], ["OK", "OK", "OK"]);
        assert_eq!(lines[4], "V 0");
        assert_eq!(lines[5], "OK 5");
        assert!(lines[6].starts_with("ERR unknown command"));
        assert!(lines[7].starts_with("ERR travel limit"));
    }
}
