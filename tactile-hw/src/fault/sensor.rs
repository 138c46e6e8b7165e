//! [`FaultySensor`]: a plan applied to any [`Sensor`].

use tactile_core::{Error, Frame, PadReading, PadSpec, Result, Sensor};

use super::{FaultInjector, FaultPlan, FrameOutcome, check_frame};

/// A [`Sensor`] with a [`FaultPlan`]: every read goes through the plan.
///
/// The clock is the read count over `publish_hz` of a [`super::Fault::Stale`] fault, or
/// over the pad's `spec().rate_hz` otherwise (so drift and staleness advance per read).
/// A dropped frame costs one more read of the inner sensor; a duplicated one is returned
/// again by the next read. A garbled or truncated frame fails the host's frame check
/// ([`check_frame`]) and is a [`Error::Device`] naming it; a disconnect is a
/// [`Error::Device`] for that read, and the next read reconnects.
///
/// ```
/// use tactile_core::Sensor;
/// use tactile_hw::fault::{Fault, FaultPlan, FaultySensor};
/// use tactile_hw::takktile::{TakkTileFingertip, TakkTileSpec};
/// let tip = TakkTileFingertip::new(TakkTileSpec::paper_units(), 1)?;
/// let plan = FaultPlan::single(Fault::DeadTaxel { pad: 0, taxel: 2 }, 7);
/// let mut s = FaultySensor::new(tip, plan)?;
/// assert_eq!(s.read()?.values[2], 0.0);
/// # Ok::<(), tactile_core::Error>(())
/// ```
#[derive(Debug)]
pub struct FaultySensor<S> {
    inner: S,
    injector: FaultInjector,
    pending: Vec<PadReading>,
    reads: u64,
    period_s: f64,
    name: String,
}

impl<S: Sensor> FaultySensor<S> {
    /// Wrap `inner` with `plan` (pad index 0 is the sensor's pad).
    ///
    /// # Errors
    /// As [`FaultPlan::check`] against the sensor's one pad.
    pub fn new(inner: S, plan: FaultPlan) -> Result<Self> {
        let pad: PadSpec = inner.pad().clone();
        let publish = plan
            .faults
            .iter()
            .find_map(|f| match *f {
                super::Fault::Stale { publish_hz, .. } => Some(publish_hz),
                _ => None,
            })
            .unwrap_or(pad.spec.rate_hz);
        let period_s = if publish.is_finite() && publish > 0.0 {
            1.0 / publish
        } else {
            0.0
        };
        let name = format!("{} (faulty)", inner.name());
        let injector = FaultInjector::new(plan, std::slice::from_ref(&pad))?;
        Ok(Self {
            inner,
            injector,
            pending: vec![],
            reads: 0,
            period_s,
            name,
        })
    }

    /// The wrapped sensor.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The wrapped sensor, mutably.
    pub fn inner_mut(&mut self) -> &mut S {
        &mut self.inner
    }

    /// The injector (plan, frames delivered).
    pub fn injector(&self) -> &FaultInjector {
        &self.injector
    }
}

impl<S: Sensor> Sensor for FaultySensor<S> {
    fn name(&self) -> &str {
        &self.name
    }

    fn pad(&self) -> &PadSpec {
        self.inner.pad()
    }

    fn read(&mut self) -> Result<PadReading> {
        if let Some(r) = self.pending.pop() {
            return Ok(r);
        }
        // a lost frame costs another read; bounded so a drop probability of 1 still ends
        for _ in 0..1000 {
            let time_s = self.reads as f64 * self.period_s;
            self.reads += 1;
            let reading = self.inner.read()?;
            let frame = Frame {
                time_s,
                pads: vec![reading],
                ..Frame::default()
            };
            let pads = std::slice::from_ref(self.inner.pad());
            match self.injector.frame(frame) {
                FrameOutcome::Deliver(mut frames) => {
                    if frames.is_empty() {
                        continue;
                    }
                    let mut readings: Vec<PadReading> = frames
                        .drain(..)
                        .filter_map(|f| f.pads.into_iter().next())
                        .collect();
                    let first = readings.remove(0);
                    self.pending = readings;
                    return Ok(first);
                }
                FrameOutcome::Garbled(f) | FrameOutcome::Truncated(f) => {
                    let why = check_frame(pads, &f)
                        .err()
                        .map_or_else(|| "a corrupted frame".to_string(), |e| e.to_string());
                    return Err(Error::Device {
                        device: self.name.clone(),
                        reason: format!(
                            "bad frame after {} good ones: {why}",
                            self.injector.delivered()
                        ),
                    });
                }
                FrameOutcome::Disconnected => {
                    return Err(Error::Device {
                        device: self.name.clone(),
                        reason: format!(
                            "disconnected after {} frame(s); the next read reconnects",
                            self.injector.delivered()
                        ),
                    });
                }
            }
        }
        Err(Error::Device {
            device: self.name.clone(),
            reason: "1000 frames in a row were lost".into(),
        })
    }
}
