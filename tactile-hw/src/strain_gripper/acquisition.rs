//! The acquisition procedure of paper 1 (§3.2–3.3), written once over the four device
//! primitives of [`StrainDevice`] and shared by the simulator and the serial gripper.

use std::ops::ControlFlow;

use tactile_core::{
    Action, Error, Frame, JointSpec, ObjectId, PadReading, PadSpec, Recording, Unit,
};

use super::spec::{BRIDGE_PAD, StrainGripperConfig};
use crate::{HwError, Result};

/// Name of the one-rotation primitive: configuration `[rotation_rad]`.
pub const PALPATE: &str = "palpate";
/// Name of the several-rotation primitive: configuration = the rotations (the paper uses
/// four), frames concatenated in order.
pub const PALPATE_ROTATIONS: &str = "palpate_rotations";

/// The primitives a strain-gauge gripper offers, simulated or real.
///
/// Implementations: [`super::StrainGripperPhysics`] (the simulator) and
/// [`super::serial::StrainGripperClient`] (the line protocol to an Arduino).
pub trait StrainDevice {
    /// Name of the device or port, for errors.
    fn port(&self) -> &str;

    /// Tell the device the step rate for the coming moves, micro-steps per second. The
    /// default does nothing (the simulator is quasi-static).
    ///
    /// # Errors
    /// Transport errors of real devices.
    fn set_speed(&mut self, speed_microsteps_per_s: f64) -> Result<()> {
        let _ = speed_microsteps_per_s;
        Ok(())
    }

    /// Open the fingers fully; returns how many micro-steps the fingers moved.
    ///
    /// # Errors
    /// Transport errors of real devices.
    fn open(&mut self) -> Result<u32>;

    /// The operator turns the object to `rotation_rad` (and places it again). Real devices
    /// may only take note (the paper's operator turns the object by hand).
    ///
    /// # Errors
    /// Transport errors; the simulator fails when no object is placed.
    fn set_rotation(&mut self, rotation_rad: f64) -> Result<()>;

    /// Close the fingers by `microsteps` micro-steps.
    ///
    /// # Errors
    /// [`HwError::TravelLimit`] beyond full closure; transport errors.
    fn close(&mut self, microsteps: u32) -> Result<()>;

    /// One ADC reading of the bridge channel, counts.
    ///
    /// # Errors
    /// Transport errors.
    fn read_counts(&mut self) -> Result<u16>;
}

/// What one palpation produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Palpation {
    /// The recorded levels, one frame each (see the frame contract in the module docs).
    pub frames: Vec<Frame>,
    /// Every ADC sample taken (baseline, contact search and levels).
    pub samples: usize,
    /// Micro-steps from open at first contact.
    pub contact_microsteps: u32,
    /// Seconds since the start of the action when the fingers were open again.
    pub end_time_s: f64,
}

/// Check an action's speed, micro-steps per second.
fn check_speed(speed: f64, config: &StrainGripperConfig) -> Result<()> {
    let max = config.acquisition.max_speed_microsteps_per_s;
    if speed.is_finite() && speed > 0.0 && speed <= max {
        Ok(())
    } else {
        Err(Error::param(
            "speed",
            speed,
            format!("micro-steps per second, must lie in (0, {max}]"),
        )
        .into())
    }
}

fn check_rotation(rotation_rad: f64) -> Result<()> {
    if rotation_rad.is_finite() && (0.0..=std::f64::consts::TAU).contains(&rotation_rad) {
        Ok(())
    } else {
        Err(Error::param(
            "configuration (rotation_rad)",
            rotation_rad,
            "the object rotation must lie in [0, 2π] radians",
        )
        .into())
    }
}

/// What an action has produced so far, carried across the rotations of one action.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Progress {
    /// Frames recorded so far (the levels of every rotation done).
    pub frames: Vec<Frame>,
    /// ADC samples taken so far (baseline, search and levels).
    pub samples: usize,
    /// Seconds since the start of the action.
    pub time_s: f64,
}

/// One palpation at one rotation (§3.2), from time 0: see [`palpate_into`].
///
/// # Errors
/// As [`palpate_into`].
///
/// ```
/// use tactile_hw::strain_gripper::{nominal_object, palpate, StrainGripperConfig, StrainGripperPhysics};
/// let cfg = StrainGripperConfig::default();
/// let mut dev = StrainGripperPhysics::new(cfg.clone(), 3).unwrap();
/// dev.place(Some(nominal_object("soda_can").unwrap()));
/// let p = palpate(&mut dev, &cfg, 0.0, 200.0).unwrap();
/// assert_eq!(p.frames.len(), 10);
/// assert_eq!(p.samples, 8 + p.contact_microsteps as usize + 9); // baseline + search + levels
/// ```
pub fn palpate(
    device: &mut dyn StrainDevice,
    config: &StrainGripperConfig,
    rotation_rad: f64,
    speed: f64,
) -> Result<Palpation> {
    let mut progress = Progress::default();
    let contact = palpate_into(
        device,
        config,
        rotation_rad,
        speed,
        &mut progress,
        &mut |_| ControlFlow::Continue(()),
    )?
    .contact_microsteps;
    Ok(Palpation {
        frames: progress.frames,
        samples: progress.samples,
        contact_microsteps: contact,
        end_time_s: progress.time_s,
    })
}

/// How one rotation of [`palpate_into`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RotationOutcome {
    /// Micro-steps from open at first contact.
    pub contact_microsteps: u32,
    /// True when `on_frame` asked to stop.
    pub stopped: bool,
}

/// One palpation at one rotation (§3.2), appended to `progress`: open, let the operator
/// turn the object, take `baseline_reads` no-load readings, close one micro-step at a time
/// until a reading is at least `contact_threshold_counts` above the largest baseline
/// reading (that reading is level 1), then close `microsteps_per_level` and read,
/// `levels − 1` times, and open again. Every recorded frame is handed to `on_frame` as it
/// is read; [`ControlFlow::Break`] stops the palpation there (the fingers open).
///
/// Time runs on from `progress.time_s` at `speed` micro-steps per second (readings take
/// no time).
///
/// # Errors
/// [`HwError::NoContact`] when the search reaches the position from which the remaining
/// levels would no longer fit in the travel; device and transport errors with every frame
/// of the action recorded so far and the action's sample count attached
/// ([`HwError::partial_frames`]); `InvalidParam` for a bad speed or rotation.
///
/// Complexity: O(contact micro-steps + levels) device calls.
pub fn palpate_into(
    device: &mut dyn StrainDevice,
    config: &StrainGripperConfig,
    rotation_rad: f64,
    speed: f64,
    progress: &mut Progress,
    on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
) -> Result<RotationOutcome> {
    check_speed(speed, config)?;
    check_rotation(rotation_rad)?;
    let q = &config.acquisition;
    let travel = config.travel_per_microstep_m();
    let full = config.full_travel_microsteps();
    let reserve = (q.levels as u32 - 1).saturating_mul(q.microsteps_per_level);
    let search_limit = full.saturating_sub(reserve);

    let frame = |counts: u16, pos: u32, t: f64| Frame {
        time_s: t,
        pads: vec![PadReading {
            pad: BRIDGE_PAD.into(),
            unit: Unit::Volts,
            values: vec![config.counts_to_volts(counts)],
        }],
        joint_positions: vec![f64::from(pos) * travel, rotation_rad],
        joint_torques: vec![],
    };
    macro_rules! dev {
        ($e:expr) => {
            $e.map_err(|e: HwError| e.with_progress(&progress.frames, progress.samples))?
        };
    }

    dev!(device.set_speed(speed));
    let moved = dev!(device.open());
    progress.time_s += f64::from(moved) / speed;
    dev!(device.set_rotation(rotation_rad));
    let mut baseline = 0u16;
    for _ in 0..q.baseline_reads {
        let c = dev!(device.read_counts());
        progress.samples += 1;
        baseline = baseline.max(c);
    }
    let threshold = u32::from(baseline) + u32::from(q.contact_threshold_counts);
    let mut pos = 0u32;
    let mut stopped;
    loop {
        if pos >= search_limit {
            let _ = device.open();
            return Err(HwError::NoContact {
                microsteps: pos,
                travel_mm: f64::from(pos) * travel * 1e3,
                partial: progress.frames.clone(),
            });
        }
        dev!(device.close(1));
        pos += 1;
        progress.time_s += 1.0 / speed;
        let c = dev!(device.read_counts());
        progress.samples += 1;
        if u32::from(c) >= threshold {
            let f = frame(c, pos, progress.time_s);
            stopped = on_frame(&f).is_break();
            progress.frames.push(f);
            break;
        }
    }
    let contact = pos;
    for _ in 1..q.levels {
        if stopped {
            break;
        }
        dev!(device.close(q.microsteps_per_level));
        pos += q.microsteps_per_level;
        progress.time_s += f64::from(q.microsteps_per_level) / speed;
        let c = dev!(device.read_counts());
        progress.samples += 1;
        let f = frame(c, pos, progress.time_s);
        stopped = on_frame(&f).is_break();
        progress.frames.push(f);
    }
    let moved = dev!(device.open());
    progress.time_s += f64::from(moved) / speed;
    Ok(RotationOutcome {
        contact_microsteps: contact,
        stopped,
    })
}

/// What the simulator and the serial gripper share: specs, trial counter, and the frames
/// of the last failed action.
#[derive(Debug, Clone)]
pub(crate) struct GripperShell {
    pub name: String,
    pub config: StrainGripperConfig,
    pub joints: Vec<JointSpec>,
    pub pads: Vec<PadSpec>,
    pub trial: u32,
    pub last_partial: Vec<Frame>,
}

impl GripperShell {
    pub fn new(name: &str, config: StrainGripperConfig) -> Result<Self> {
        config.check()?;
        Ok(Self {
            name: name.into(),
            joints: config.joint_specs(),
            pads: vec![config.pad_spec()],
            config,
            trial: 0,
            last_partial: vec![],
        })
    }

    pub fn primitives() -> Vec<String> {
        vec![PALPATE.into(), PALPATE_ROTATIONS.into()]
    }

    /// Run an action, handing every frame to `on_frame`; on failure the error carries every
    /// frame of the action recorded so far (all rotations of `palpate_rotations`).
    pub fn execute(
        &mut self,
        device: &mut dyn StrainDevice,
        action: &Action,
        object: Option<ObjectId>,
        on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
    ) -> Result<Recording> {
        let rotations: &[f64] = match action.primitive.as_str() {
            PALPATE => {
                if action.configuration.len() != 1 {
                    return Err(Error::shape(
                        "configuration of `palpate`",
                        "[rotation_rad]",
                        format!("{} values", action.configuration.len()),
                    )
                    .into());
                }
                &action.configuration
            }
            PALPATE_ROTATIONS => {
                if action.configuration.is_empty() {
                    return Err(Error::Empty {
                        what: "configuration of `palpate_rotations` (the rotations)".into(),
                    }
                    .into());
                }
                &action.configuration
            }
            other => {
                return Err(Error::unsupported(
                    format!("action primitive `{other}` (known: {PALPATE}, {PALPATE_ROTATIONS})"),
                    self.name.clone(),
                )
                .into());
            }
        };
        check_speed(action.speed, &self.config)?;
        for &r in rotations {
            check_rotation(r)?;
        }
        let mut progress = Progress::default();
        for &r in rotations {
            let outcome = palpate_into(
                device,
                &self.config,
                r,
                action.speed,
                &mut progress,
                on_frame,
            )?;
            if outcome.stopped {
                break;
            }
        }
        let rec = Recording {
            device: self.name.clone(),
            object,
            action: action.clone(),
            trial: self.trial,
            frames: progress.frames,
        };
        self.trial += 1;
        Ok(rec)
    }

    /// [`GripperShell::execute`] for the core trait: keep the partial frames, map the error.
    pub fn execute_core(
        &mut self,
        device: &mut dyn StrainDevice,
        action: &Action,
        object: Option<ObjectId>,
        on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
    ) -> tactile_core::Result<Recording> {
        self.last_partial.clear();
        self.execute(device, action, object.clone(), on_frame)
            .map_err(|e| {
                self.last_partial = e.partial_frames().to_vec();
                e.into_core_for(&self.name, object, action, self.trial)
            })
    }
}
