//! A simulated DSACON32: a device thread that speaks the protocol on one end of a byte
//! stream and serves frames from a given sequence of cell arrays, with injectable faults.
//!
//! It implements the controller's side as this crate understands it from the public
//! sources (see the [module documentation](super)); it is *our* reading of the protocol,
//! so tests against it check the host against that reading, not against a real controller.

use std::io::{ErrorKind, Read, Write};
use std::time::{Duration, Instant};

use super::codec::{
    CodecError, CommandId, ControllerConfig, MAX_COUNTS, MatrixConfig, Packet, PacketDecoder,
    SensorConfig, encode_frame, encode_packet, parse_configure_acquisition,
};
use crate::HwError;

/// Faults the emulator injects, counted in frames served (0-based: frame `k` is the
/// `k + 1`-th frame sent on this connection).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EmulatorFaults {
    /// Send the first half of frame `k`'s bytes, then close the connection.
    pub hang_up_mid_frame: Option<usize>,
    /// Close the connection instead of sending frame `k` (after `k` whole frames).
    pub hang_up_after_frames: Option<usize>,
    /// Send these bytes instead of frame `k`.
    pub garble_frame: Option<(usize, Vec<u8>)>,
    /// Send frame `k` with its CRC's high byte inverted.
    pub corrupt_crc_frame: Option<usize>,
    /// After `k` frames, answer nothing and send nothing more (the line stays open).
    /// `Some(0)` is a controller that never answers.
    pub silent_after_frames: Option<usize>,
    /// Answer "query controller configuration" with this error code.
    pub controller_config_error: Option<u16>,
}

/// What an emulator session did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EmulatorReport {
    /// Frames sent (a garbled or cut frame counts).
    pub frames_sent: usize,
    /// Host packets decoded (good or bad).
    pub packets_received: u64,
    /// Host packets that failed to decode (CRC, unknown id ...).
    pub bad_packets: usize,
}

/// A simulated DSACON32 with its matrices and the frames it serves (cycled).
#[derive(Debug, Clone)]
pub struct DsaconEmulator {
    controller: ControllerConfig,
    matrices: Vec<MatrixConfig>,
    frames: Vec<Vec<Vec<u16>>>,
    faults: EmulatorFaults,
    single_shot_period_ms: u32,
}

impl DsaconEmulator {
    /// An emulator of `matrices` serving `frames` in turn (frame `k` is
    /// `frames[k % frames.len()]`, one cell array per matrix, row-major).
    ///
    /// The controller configuration is the emulator's own invention: serial number
    /// `0x00DE_5A32`, hardware 1.0, firmware build 300 (above the single-shot bug of
    /// builds ≤ 288), status "operable", DSACON32 on RS232, 18-byte reply.
    ///
    /// # Errors
    /// [`CodecError::BadField`] for no frame, a frame with the wrong number of matrices
    /// or cells, a cell above 4095, or a bad matrix.
    pub fn new(
        matrices: Vec<MatrixConfig>,
        frames: Vec<Vec<Vec<u16>>>,
        faults: EmulatorFaults,
    ) -> Result<Self, CodecError> {
        let bad = |field: &str, value: String, reason: &str| CodecError::BadField {
            field: field.into(),
            value,
            reason: reason.into(),
        };
        if matrices.is_empty() || frames.is_empty() {
            return Err(bad(
                "matrices / frames",
                format!("{} / {}", matrices.len(), frames.len()),
                "the emulator needs at least one matrix and one frame",
            ));
        }
        for m in &matrices {
            m.check()?;
        }
        for (k, f) in frames.iter().enumerate() {
            if f.len() != matrices.len() {
                return Err(bad(
                    &format!("frame {k}"),
                    format!("{} matrices", f.len()),
                    &format!("the emulator has {} matrices", matrices.len()),
                ));
            }
            for (m, (cells, mc)) in f.iter().zip(&matrices).enumerate() {
                if cells.len() != mc.cells() {
                    return Err(bad(
                        &format!("frame {k}, matrix {m}"),
                        format!("{} cells", cells.len()),
                        &format!("the matrix has {} cells", mc.cells()),
                    ));
                }
                if let Some(v) = cells.iter().find(|&&v| v > MAX_COUNTS) {
                    return Err(bad(
                        &format!("frame {k}, matrix {m}"),
                        v.to_string(),
                        "cells are 12-bit counts",
                    ));
                }
            }
        }
        Ok(Self {
            controller: ControllerConfig {
                serial_no: 0x00DE_5A32,
                hw_version: 0x10,
                sw_version: 300,
                status_flags: 0x80,
                feature_flags: 0x10,
                senscon_type: 1,
                active_interface: 0,
                can_baudrate: Some(0),
                can_id: None,
            },
            matrices,
            frames,
            faults,
            single_shot_period_ms: 33,
        })
    }

    /// Replace the controller configuration it reports.
    pub fn with_controller(mut self, controller: ControllerConfig) -> Self {
        self.controller = controller;
        self
    }

    /// The controller configuration it reports.
    pub fn controller(&self) -> &ControllerConfig {
        &self.controller
    }

    /// Frame `k` as served (cells per matrix).
    pub fn frame(&self, k: usize) -> &[Vec<u16>] {
        &self.frames[k % self.frames.len()]
    }

    /// Serve the protocol on `stream` until the host disconnects, a reply cannot be
    /// delivered, or a hang-up fault fires. Reads of `stream` should time out within a few
    /// milliseconds (periodic frames are sent between reads).
    ///
    /// # Errors
    /// [`HwError::Transport`] for a read error other than a hang-up or a timeout.
    pub fn serve<S: Read + Write>(self, mut stream: S) -> Result<EmulatorReport, HwError> {
        let mut session = Session {
            emu: &self,
            report: EmulatorReport::default(),
            periodic: None,
            rle: true,
            hung_up: false,
        };
        let mut decoder = PacketDecoder::default();
        let mut chunk = [0u8; 512];
        loop {
            if let Some((period, next)) = session.periodic
                && Instant::now() >= next
            {
                session.periodic = Some((period, next + period));
                if !session.send_frame(&mut stream, period.as_millis() as u32) {
                    return Ok(session.report);
                }
            }
            match stream.read(&mut chunk) {
                Ok(0) => return Ok(session.report),
                Ok(n) => decoder.push(&chunk[..n]),
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                    ) =>
                {
                    if e.kind() == ErrorKind::WouldBlock {
                        std::thread::sleep(Duration::from_millis(1));
                    }
                    continue;
                }
                Err(e) if e.raw_os_error() == Some(5) => return Ok(session.report),
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::BrokenPipe
                            | ErrorKind::ConnectionReset
                            | ErrorKind::UnexpectedEof
                    ) =>
                {
                    return Ok(session.report);
                }
                Err(e) => {
                    return Err(HwError::Transport {
                        port: "emulator".into(),
                        reason: e.to_string(),
                        after_samples: session.report.frames_sent,
                        partial: vec![],
                    });
                }
            }
            while let Some(r) = decoder.next_packet() {
                session.report.packets_received += 1;
                let ok = match r {
                    Ok(p) => session.handle(&mut stream, &p),
                    Err(_) => {
                        session.report.bad_packets += 1;
                        true
                    }
                };
                if !ok {
                    return Ok(session.report);
                }
            }
        }
    }
}

struct Session<'a> {
    emu: &'a DsaconEmulator,
    report: EmulatorReport,
    periodic: Option<(Duration, Instant)>,
    rle: bool,
    hung_up: bool,
}

/// Controller error codes the emulator answers with.
const E_FEATURE_NOT_SUPPORTED: u16 = 5;
const E_CMD_FORMAT_ERROR: u16 = 14;
const E_INDEX_OUT_OF_BOUNDS: u16 = 24;

impl Session<'_> {
    fn silent(&self) -> bool {
        self.emu
            .faults
            .silent_after_frames
            .is_some_and(|k| self.report.frames_sent >= k)
    }

    /// Write a packet; false when the host is gone.
    fn write<S: Write>(&mut self, stream: &mut S, id: u8, payload: &[u8]) -> bool {
        match encode_packet(id, payload) {
            Ok(bytes) => stream
                .write_all(&bytes)
                .and_then(|()| stream.flush())
                .is_ok(),
            Err(_) => false,
        }
    }

    fn error_reply<S: Write>(&mut self, stream: &mut S, id: u8, code: u16) -> bool {
        self.write(stream, id, &code.to_le_bytes())
    }

    /// Answer one host packet; false when the session ends.
    fn handle<S: Write>(&mut self, stream: &mut S, p: &Packet) -> bool {
        if self.silent() {
            return true;
        }
        let Ok(command) = p.command() else {
            return true;
        };
        match command {
            CommandId::QueryControllerConfiguration => {
                match self.emu.faults.controller_config_error {
                    Some(code) => self.error_reply(stream, p.id, code),
                    None => {
                        let payload = self.emu.controller.encode();
                        self.write(stream, p.id, &payload)
                    }
                }
            }
            CommandId::QuerySensorConfiguration => {
                let s = SensorConfig {
                    nb_matrices: self.emu.matrices.len() as u16,
                    generated_by: 1,
                    hw_revision: 0x10,
                    serial_no: 0x0000_9205,
                    feature_flags: 0,
                };
                self.write(stream, p.id, &s.encode())
            }
            CommandId::QueryMatrixConfiguration => match p.payload.as_slice() {
                [m] => match self.emu.matrices.get(usize::from(*m)) {
                    Some(mc) => {
                        let payload = mc.encode();
                        self.write(stream, p.id, &payload)
                    }
                    None => self.error_reply(stream, p.id, E_INDEX_OUT_OF_BOUNDS),
                },
                _ => self.error_reply(stream, p.id, E_CMD_FORMAT_ERROR),
            },
            CommandId::ConfigureDataAcquisition => match parse_configure_acquisition(&p.payload) {
                Ok((flags, rate)) => {
                    if !self.error_reply(stream, p.id, 0) {
                        return false;
                    }
                    self.rle = flags.is_rle();
                    if !flags.is_start() {
                        self.periodic = None;
                        true
                    } else if rate == 0 {
                        self.periodic = None;
                        let period = self.emu.single_shot_period_ms;
                        self.send_frame(stream, period)
                    } else {
                        let period = Duration::from_secs_f64(1.0 / f64::from(rate));
                        self.periodic = Some((period, Instant::now()));
                        true
                    }
                }
                Err(_) => self.error_reply(stream, p.id, E_CMD_FORMAT_ERROR),
            },
            CommandId::Loop => {
                let payload = p.payload.clone();
                self.write(stream, p.id, &payload)
            }
            _ => self.error_reply(stream, p.id, E_FEATURE_NOT_SUPPORTED),
        }
    }

    /// Send the next frame (with faults); false when the session ends.
    fn send_frame<S: Write>(&mut self, stream: &mut S, period_ms: u32) -> bool {
        if self.silent() || self.hung_up {
            return !self.hung_up;
        }
        let k = self.report.frames_sent;
        let faults = &self.emu.faults;
        if faults.hang_up_after_frames == Some(k) {
            self.hung_up = true;
            return false;
        }
        self.report.frames_sent += 1;
        if let Some((_, bytes)) = faults.garble_frame.as_ref().filter(|(g, _)| *g == k) {
            return stream
                .write_all(bytes)
                .and_then(|()| stream.flush())
                .is_ok();
        }
        let timestamp = (k as u32).wrapping_mul(period_ms);
        let Ok(payload) = encode_frame(timestamp, self.rle, self.emu.frame(k)) else {
            return false;
        };
        let Ok(mut bytes) = encode_packet(CommandId::FullFrame.byte(), &payload) else {
            return false;
        };
        if faults.corrupt_crc_frame == Some(k) {
            let n = bytes.len();
            bytes[n - 1] ^= 0xFF;
        }
        if faults.hang_up_mid_frame == Some(k) {
            let _ = stream
                .write_all(&bytes[..bytes.len() / 2])
                .and_then(|()| stream.flush());
            self.hung_up = true;
            return false;
        }
        stream
            .write_all(&bytes)
            .and_then(|()| stream.flush())
            .is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsacon::codec::{decode_packet, parse_frame};
    use crate::transport::ScriptedStream;

    #[test]
    fn refuses_bad_frames() {
        let m = vec![MatrixConfig::grid(2, 1, 3.4)];
        let f = EmulatorFaults::default();
        assert!(DsaconEmulator::new(m.clone(), vec![], f.clone()).is_err());
        assert!(DsaconEmulator::new(m.clone(), vec![vec![vec![1]]], f.clone()).is_err());
        assert!(DsaconEmulator::new(m.clone(), vec![vec![vec![1, 5000]]], f.clone()).is_err());
        assert!(DsaconEmulator::new(m, vec![vec![vec![1, 2], vec![3]]], f).is_err());
    }

    #[test]
    fn answers_a_scripted_host() {
        let m = vec![MatrixConfig::grid(2, 1, 3.4)];
        let emu =
            DsaconEmulator::new(m, vec![vec![vec![9, 4095]]], EmulatorFaults::default()).unwrap();
        let mut input = encode_packet(0x0B, &[3]).unwrap(); // no such matrix
        input.extend(encode_packet(0x03, &[0x80, 0, 0]).unwrap()); // one frame, no RLE
        input.extend(encode_packet(0x14, &[0]).unwrap()); // unsupported here
        let mut s = ScriptedStream::new(input);
        let report = emu.serve(&mut s).unwrap();
        assert_eq!((report.frames_sent, report.packets_received), (1, 3));
        let out = s.written().to_vec();
        let a = decode_packet(&out).unwrap();
        assert_eq!(a.packet.payload, [24, 0]);
        let b = decode_packet(&out[a.consumed..]).unwrap();
        assert_eq!((b.packet.id, b.packet.payload.clone()), (0x03, vec![0, 0]));
        let at = a.consumed + b.consumed;
        let c = decode_packet(&out[at..]).unwrap();
        let f = parse_frame(&c.packet, &[2]).unwrap();
        assert!(!f.is_rle());
        assert_eq!(f.matrices, vec![vec![9, 4095]]);
        let d = decode_packet(&out[at + c.consumed..]).unwrap();
        assert_eq!(d.packet.payload, [5, 0]);
    }
}
