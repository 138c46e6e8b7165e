//! [`FaultyLineStream`]: a plan applied on the wire of a line-protocol device emulator.

use std::io::{ErrorKind, Read, Write};
use std::sync::{Arc, Mutex};

use tactile_core::{Frame, PadReading, PadSpec};

use super::{FaultInjector, FaultPlan, FrameOutcome};

/// The device side of a line protocol with a [`FaultPlan`]: wrap the stream an emulator
/// serves on (e.g. [`crate::takktile::serial::TakkTileEmulator::serve`]) and every sample
/// line it writes — a line `<prefix> <v1> <v2> …` such as TakkTile's `P …` or the strain
/// gripper's `V <counts>` — goes through the plan; other lines pass unchanged.
///
/// `wire_pad` describes the values as they travel (the strain gripper sends ADC counts
/// `0 ..= 1023`, not volts): faulted values are clamped and quantised to its spec, and
/// its `rate_hz` is the clock (sample `k` is at `k / rate_hz` s).
///
/// On the wire the host's protocol client meets the fault: a dropped reply is a
/// [`crate::HwError::Timeout`], a duplicated one answers the next command, a garbled
/// value (`x#~`) or a line cut in half is a [`crate::HwError::Protocol`] naming the line,
/// a disconnect makes the emulator's write fail, it hangs up, and the host gets
/// [`crate::HwError::Disconnected`]. The injector is shared
/// ([`FaultyLineStream::injector`]), so a reconnection through a new stream continues
/// the same plan: a link fault that fired does not fire again.
#[derive(Debug)]
pub struct FaultyLineStream<S> {
    inner: S,
    injector: Arc<Mutex<FaultInjector>>,
    prefix: String,
    pad_name: String,
    unit: tactile_core::Unit,
    period_s: f64,
    samples: u64,
    line: Vec<u8>,
    closed: bool,
}

impl<S: Read + Write> FaultyLineStream<S> {
    /// A shared injector of `plan` for a wire carrying `wire_pad`'s values.
    ///
    /// # Errors
    /// As [`FaultPlan::check`].
    pub fn injector_for(
        plan: FaultPlan,
        wire_pad: &PadSpec,
    ) -> tactile_core::Result<Arc<Mutex<FaultInjector>>> {
        Ok(Arc::new(Mutex::new(FaultInjector::new(
            plan,
            std::slice::from_ref(wire_pad),
        )?)))
    }

    /// Wrap the emulator's stream `inner`; sample lines start with `prefix` and a space.
    pub fn new(inner: S, injector: Arc<Mutex<FaultInjector>>, prefix: &str) -> Self {
        let (pad_name, unit, rate) = {
            let inj = injector.lock().unwrap_or_else(|p| p.into_inner());
            let pad = &inj.pads()[0];
            (pad.name.clone(), pad.spec.unit, pad.spec.rate_hz)
        };
        Self {
            inner,
            injector,
            prefix: prefix.to_string(),
            pad_name,
            unit,
            period_s: if rate > 0.0 && rate.is_finite() {
                1.0 / rate
            } else {
                0.0
            },
            samples: 0,
            line: Vec::new(),
            closed: false,
        }
    }

    /// The shared injector.
    pub fn injector(&self) -> Arc<Mutex<FaultInjector>> {
        self.injector.clone()
    }

    fn format(&self, values: &[f64], integers: bool) -> String {
        let mut s = self.prefix.clone();
        for v in values {
            s.push(' ');
            if v.is_nan() {
                s.push_str("x#~");
            } else if integers {
                s.push_str(&format!("{}", v.round() as i64));
            } else {
                s.push_str(&format!("{v}"));
            }
        }
        s.push('\n');
        s
    }

    /// The bytes to send for one complete line (without its `\n`), or `None` to hang up.
    fn process(&mut self, line: &[u8]) -> Option<Vec<u8>> {
        let mut passthrough = line.to_vec();
        passthrough.push(b'\n');
        let Ok(text) = std::str::from_utf8(line) else {
            return Some(passthrough);
        };
        let text = text.trim_end_matches('\r');
        let Some(rest) = text
            .strip_prefix(self.prefix.as_str())
            .and_then(|r| r.strip_prefix(' '))
        else {
            return Some(passthrough);
        };
        let tokens: Vec<&str> = rest.split_ascii_whitespace().collect();
        let Ok(values) = tokens
            .iter()
            .map(|t| t.parse::<f64>())
            .collect::<Result<Vec<f64>, _>>()
        else {
            return Some(passthrough);
        };
        let integers = tokens.iter().all(|t| t.parse::<i64>().is_ok());
        let frame = Frame {
            time_s: self.samples as f64 * self.period_s,
            pads: vec![PadReading {
                pad: self.pad_name.clone(),
                unit: self.unit,
                values,
            }],
            ..Frame::default()
        };
        self.samples += 1;
        let outcome = self
            .injector
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .frame(frame);
        match outcome {
            FrameOutcome::Deliver(frames) => Some(
                frames
                    .iter()
                    .flat_map(|f| self.format(&f.pads[0].values, integers).into_bytes())
                    .collect(),
            ),
            FrameOutcome::Garbled(f) => Some(self.format(&f.pads[0].values, integers).into_bytes()),
            FrameOutcome::Truncated(_) => {
                let mut cut = text.as_bytes()[..text.len() / 2].to_vec();
                cut.push(b'\n');
                Some(cut)
            }
            FrameOutcome::Disconnected => None,
        }
    }
}

impl<S: Read + Write> Read for FaultyLineStream<S> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.closed {
            return Ok(0);
        }
        self.inner.read(buf)
    }
}

impl<S: Read + Write> Write for FaultyLineStream<S> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.closed {
            return Err(ErrorKind::BrokenPipe.into());
        }
        for &b in buf {
            if b != b'\n' {
                self.line.push(b);
                continue;
            }
            let line = std::mem::take(&mut self.line);
            match self.process(&line) {
                Some(bytes) => self.inner.write_all(&bytes)?,
                None => {
                    self.closed = true;
                    return Err(ErrorKind::BrokenPipe.into());
                }
            }
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if self.closed {
            return Err(ErrorKind::BrokenPipe.into());
        }
        self.inner.flush()
    }
}
