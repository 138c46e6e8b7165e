//! The simulated gripper: the physics of [`super::physics`] behind [`StrainDevice`], and
//! the core [`Gripper`] on top.

use std::ops::ControlFlow;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use tactile_core::{Action, Error, Frame, Gripper, JointSpec, PadSpec, Recording};

use super::acquisition::{GripperShell, PALPATE, StrainDevice};
use super::objects::{SimObject, palpation_angles};
use super::physics::{
    ContactGeometry, Equilibrium, Solution, adc_counts, amplifier_output_v, bridge_output_v,
    cantilever_strain_per_newton, pull_out_stress_pa, solve_equilibrium_with_limit,
};
use super::spec::StrainGripperConfig;
use crate::{HwError, Result};

/// One placement of the object by the operator (drawn at every [`StrainDevice::set_rotation`]).
#[derive(Debug, Clone, PartialEq)]
struct Placement {
    geometry: ContactGeometry,
    pull_out_stress_pa: f64,
}

fn solve(config: &StrainGripperConfig, p: &Placement, angle_rad: f64) -> Solution {
    solve_equilibrium_with_limit(config, &p.geometry, angle_rad, p.pull_out_stress_pa)
}

/// The simulated hardware: motor position (commanded and slipped), object placement,
/// gauge peak strains and the noise generator. Implements [`StrainDevice`]; the serial
/// emulator serves exactly this.
///
/// Random draws, in order: at `set_rotation` the operator's rotation error and the two
/// contact heights; at every `read_counts` the squeeze jitter and the amplifier noise.
/// Nothing else is random, so the same seed and the same call sequence give the same
/// numbers.
#[derive(Debug, Clone)]
pub struct StrainGripperPhysics {
    config: StrainGripperConfig,
    rng: ChaCha8Rng,
    object: Option<SimObject>,
    placement: Option<Placement>,
    position_microsteps: u32,
    slipped_microsteps: u32,
    peak_strain: [f64; 2],
}

impl StrainGripperPhysics {
    /// A gripper with no object, fully open, noise drawn from `seed`.
    ///
    /// # Errors
    /// `InvalidParam` (in [`HwError::Core`]) for a bad configuration.
    pub fn new(config: StrainGripperConfig, seed: u64) -> Result<Self> {
        config.check()?;
        Ok(Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
            object: None,
            placement: None,
            position_microsteps: 0,
            slipped_microsteps: 0,
            peak_strain: [0.0; 2],
        })
    }

    /// The configuration.
    pub fn config(&self) -> &StrainGripperConfig {
        &self.config
    }

    /// Put `object` between the fingers (opens them first). `None` removes it.
    pub fn place(&mut self, object: Option<SimObject>) {
        self.object = object;
        self.placement = None;
        self.position_microsteps = 0;
        self.slipped_microsteps = 0;
        self.peak_strain = [0.0; 2];
    }

    /// The object between the fingers.
    pub fn object(&self) -> Option<&SimObject> {
        self.object.as_ref()
    }

    /// Commanded position, micro-steps from open.
    pub fn position_microsteps(&self) -> u32 {
        self.position_microsteps
    }

    /// Micro-steps lost to rotor pull-out since the fingers last opened.
    pub fn slipped_microsteps(&self) -> u32 {
        self.slipped_microsteps
    }

    fn actual_angle_rad(&self) -> f64 {
        f64::from(self.position_microsteps - self.slipped_microsteps) * self.config.microstep_rad()
    }

    fn strains(&self, eq: &Equilibrium, g: &ContactGeometry) -> [f64; 2] {
        [0, 1].map(|i| {
            eq.force_n * cantilever_strain_per_newton(&self.config.finger, g.load_arm_m[i])
        })
    }

    /// The noise-free equilibrium at the current motor position (None before placement).
    pub fn equilibrium(&self) -> Option<Equilibrium> {
        let p = self.placement.as_ref()?;
        match solve(&self.config, p, self.actual_angle_rad()) {
            Solution::Free => None,
            Solution::Loaded(e) | Solution::PullOut(e) => Some(e),
        }
    }

    /// Bridge-channel voltage at the current state without noise or quantisation, volts.
    pub fn noiseless_output_v(&self) -> f64 {
        self.output_v(0.0, 0.0)
    }

    fn output_v(&self, jitter_rad: f64, noise_v: f64) -> f64 {
        let strain = match &self.placement {
            Some(p) => match solve(&self.config, p, self.actual_angle_rad() + jitter_rad) {
                Solution::Free => [0.0; 2],
                Solution::Loaded(e) | Solution::PullOut(e) => self.strains(&e, &p.geometry),
            },
            None => [0.0; 2],
        };
        // Hysteresis: below the peak since the last opening, the gauge reads high by a
        // fraction of the drop.
        let h = self.config.gauge.hysteresis_fraction;
        let read = [0, 1].map(|i| strain[i] + h * (self.peak_strain[i] - strain[i]).max(0.0));
        let vb = bridge_output_v(
            self.config.amplifier.supply_v,
            self.config.gauge.gauge_factor,
            read[0],
            read[1],
        );
        amplifier_output_v(vb, noise_v, &self.config)
    }

    fn step_one(&mut self) {
        self.position_microsteps += 1;
        let Some(p) = &self.placement else { return };
        let cycle = 4 * self.config.motor.microsteps_per_full_step;
        loop {
            match solve(&self.config, p, self.actual_angle_rad()) {
                Solution::PullOut(_) => {
                    // The rotor falls back one electrical cycle (4 full steps), but not
                    // behind the open position (an object wider than the opening).
                    let room = self.position_microsteps - self.slipped_microsteps;
                    if room == 0 {
                        break;
                    }
                    self.slipped_microsteps += cycle.min(room);
                }
                Solution::Loaded(e) => {
                    let s = self.strains(&e, &p.geometry);
                    self.peak_strain = [0, 1].map(|i| self.peak_strain[i].max(s[i]));
                    break;
                }
                Solution::Free => break,
            }
        }
    }
}

impl StrainDevice for StrainGripperPhysics {
    fn port(&self) -> &str {
        "simulator"
    }

    fn open(&mut self) -> Result<u32> {
        let moved = self.position_microsteps;
        self.position_microsteps = 0;
        self.slipped_microsteps = 0;
        self.peak_strain = [0.0; 2];
        Ok(moved)
    }

    fn set_rotation(&mut self, rotation_rad: f64) -> Result<()> {
        if !rotation_rad.is_finite() {
            return Err(Error::param("rotation_rad", rotation_rad, "must be finite").into());
        }
        let Some(object) = &self.object else {
            return Err(Error::Device {
                device: "strain-gauge-gripper-sim".into(),
                reason: "no object placed; call place() first".into(),
            }
            .into());
        };
        let p = &self.config.placement;
        let z: [f64; 3] = [0; 3].map(|_| StandardNormal.sample(&mut self.rng));
        let angle = rotation_rad + p.rotation_std_rad * z[0];
        let arm = |z: f64| {
            (self.config.finger.length_m + p.contact_height_std_m * z)
                .max(self.config.finger.gauge_position_m + 1e-3)
        };
        let geometry = ContactGeometry::new(object, angle, [arm(z[1]), arm(z[2])]);
        self.placement = Some(Placement {
            pull_out_stress_pa: pull_out_stress_pa(&self.config, &geometry),
            geometry,
        });
        Ok(())
    }

    fn close(&mut self, microsteps: u32) -> Result<()> {
        let limit = self.config.full_travel_microsteps();
        let target = self.position_microsteps.saturating_add(microsteps);
        if target > limit {
            return Err(HwError::TravelLimit {
                requested_microsteps: target,
                limit_microsteps: limit,
                partial: vec![],
            });
        }
        for _ in 0..microsteps {
            self.step_one();
        }
        Ok(())
    }

    fn read_counts(&mut self) -> Result<u16> {
        let zj: f64 = StandardNormal.sample(&mut self.rng);
        let zn: f64 = StandardNormal.sample(&mut self.rng);
        let jitter_rad = self.config.placement.squeeze_jitter_std_m * zj
            / self.config.transmission.pinion_radius_m;
        let v = self.output_v(jitter_rad, self.config.amplifier_noise_rms_v() * zn);
        Ok(adc_counts(v, &self.config))
    }
}

/// Paper 1's gripper, simulated: a core [`Gripper`] over [`StrainGripperPhysics`].
///
/// Primitives (see the frame contract in [`crate::strain_gripper`]): `"palpate"` with
/// `configuration = [rotation_rad]` and `"palpate_rotations"` with the rotations;
/// `speed` in micro-steps per second.
///
/// ```
/// use tactile_core::{Action, Gripper};
/// use tactile_hw::strain_gripper::{nominal_object, StrainGaugeGripperSim, StrainGripperConfig};
/// let mut g = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 1).unwrap();
/// g.place(&nominal_object("apple").unwrap());
/// let rec = g.execute(&Action { primitive: "palpate".into(), configuration: vec![0.0], speed: 200.0 }).unwrap();
/// assert_eq!(rec.frames.len(), 10);
/// assert_eq!(rec.frames[0].pads[0].pad, "bridge");
/// assert!(rec.frames[9].pads[0].values[0] > rec.frames[0].pads[0].values[0]);
/// ```
#[derive(Debug, Clone)]
pub struct StrainGaugeGripperSim {
    shell: GripperShell,
    physics: StrainGripperPhysics,
}

impl StrainGaugeGripperSim {
    /// A simulated gripper with no object; noise and operator variation from `seed`.
    ///
    /// # Errors
    /// `InvalidParam` for a bad configuration.
    pub fn new(config: StrainGripperConfig, seed: u64) -> Result<Self> {
        Ok(Self {
            shell: GripperShell::new("strain-gauge-gripper-sim", config.clone())?,
            physics: StrainGripperPhysics::new(config, seed)?,
        })
    }

    /// Place `object` between the fingers (resets the trial counter).
    pub fn place(&mut self, object: &SimObject) {
        self.physics.place(Some(object.clone()));
        self.shell.trial = 0;
    }

    /// The simulated hardware.
    pub fn physics(&self) -> &StrainGripperPhysics {
        &self.physics
    }

    /// The configuration.
    pub fn config(&self) -> &StrainGripperConfig {
        &self.shell.config
    }

    /// [`Gripper::execute`] with the device error type, whose error keeps every frame
    /// recorded before the failure.
    ///
    /// # Errors
    /// As [`super::acquisition::palpate`]; `Unsupported` for an unknown primitive.
    pub fn execute_hw(&mut self, action: &Action) -> Result<Recording> {
        let object = self.physics.object().map(|o| o.id.clone());
        self.shell
            .execute(&mut self.physics, action, object, &mut |_| {
                ControlFlow::Continue(())
            })
    }
}

impl Gripper for StrainGaugeGripperSim {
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
        let object = self.physics.object().map(|o| o.id.clone());
        self.shell
            .execute_core(&mut self.physics, action, object, &mut |_| {
                ControlFlow::Continue(())
            })
    }

    /// Streams the frames as the simulated palpation reads them; a `Break` stops the
    /// palpation physically (the fingers open, later rotations are not palpated).
    fn execute_streaming(
        &mut self,
        action: &Action,
        on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
    ) -> tactile_core::Result<Recording> {
        let object = self.physics.object().map(|o| o.id.clone());
        self.shell
            .execute_core(&mut self.physics, action, object, on_frame)
    }
}

/// Acquire the paper's dataset: every object of `catalog` (e.g.
/// [`super::paper1_catalog`]) palpated at its four angles
/// ([`palpation_angles`], random angles for irregular objects drawn from `seed`), one
/// `"palpate"` recording per (object, rotation), object-major: `catalog.len() × 4`
/// recordings, `trial` = rotation index 0..4, `object` set. One simulator with `seed`
/// measures all objects in order, so the result is deterministic in (`config`, `catalog`,
/// `seed`).
///
/// # Errors
/// A bad configuration or `speed`; [`HwError::NoContact`] for an object thinner than the
/// closed gap.
///
/// Complexity: O(objects × 4 × (contact search + 10 levels)) equilibrium solves.
///
/// ```
/// use tactile_hw::strain_gripper::{acquire_dataset, paper1_catalog, StrainGripperConfig};
/// let catalog: Vec<_> = paper1_catalog(1).into_iter().take(2).collect();
/// let recs = acquire_dataset(&StrainGripperConfig::default(), &catalog, 200.0, 9).unwrap();
/// assert_eq!(recs.len(), 8);
/// assert_eq!(recs[5].object.as_ref().unwrap().instance, "mouse_02");
/// ```
pub fn acquire_dataset(
    config: &StrainGripperConfig,
    catalog: &[SimObject],
    speed: f64,
    seed: u64,
) -> Result<Vec<Recording>> {
    let mut sim = StrainGaugeGripperSim::new(config.clone(), seed)?;
    let mut angle_rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9E37_79B9_7F4A_7C15);
    let mut out = Vec::with_capacity(catalog.len() * 4);
    for object in catalog {
        sim.place(object);
        for angle in palpation_angles(object, &mut angle_rng) {
            out.push(sim.execute_hw(&Action {
                primitive: PALPATE.into(),
                configuration: vec![angle],
                speed,
            })?);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::objects::nominal_object;
    use super::*;

    fn palpate(sim: &mut StrainGaugeGripperSim, angle: f64) -> Vec<f64> {
        sim.execute_hw(&Action {
            primitive: PALPATE.into(),
            configuration: vec![angle],
            speed: 200.0,
        })
        .unwrap()
        .frames
        .iter()
        .map(|f| f.pads[0].values[0])
        .collect()
    }

    #[test]
    fn no_object_is_an_error_not_a_panic() {
        let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 0).unwrap();
        let r = sim.execute(&Action {
            primitive: PALPATE.into(),
            configuration: vec![0.0],
            speed: 200.0,
        });
        assert!(matches!(r, Err(Error::Device { .. })), "{r:?}");
    }

    #[test]
    fn bad_actions_are_rejected_before_moving() {
        let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 0).unwrap();
        sim.place(&nominal_object("apple").unwrap());
        let mut a = Action {
            primitive: "squeeze".into(),
            configuration: vec![0.0],
            speed: 200.0,
        };
        assert!(matches!(sim.execute(&a), Err(Error::Unsupported { .. })));
        a.primitive = PALPATE.into();
        a.speed = 0.0;
        assert!(matches!(sim.execute(&a), Err(Error::InvalidParam { .. })));
        a.speed = 200.0;
        a.configuration = vec![f64::NAN];
        assert!(matches!(sim.execute(&a), Err(Error::InvalidParam { .. })));
        a.configuration = vec![0.0, 1.0];
        assert!(matches!(sim.execute(&a), Err(Error::ShapeMismatch { .. })));
        a.primitive = "palpate_rotations".into();
        a.configuration = vec![];
        assert!(matches!(sim.execute(&a), Err(Error::Empty { .. })));
        assert_eq!(sim.physics().position_microsteps(), 0);
    }

    #[test]
    fn soft_objects_read_lower_than_stiff_ones() {
        let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 2).unwrap();
        sim.place(&nominal_object("wool").unwrap());
        let wool = palpate(&mut sim, 0.0);
        sim.place(&nominal_object("soda_can").unwrap());
        let can = palpate(&mut sim, 0.0);
        assert!(wool[9] < can[9], "wool {wool:?} can {can:?}");
    }

    #[test]
    fn rotations_concatenate_in_order_with_increasing_time() {
        let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 4).unwrap();
        sim.place(&nominal_object("apple").unwrap());
        let rec = sim
            .execute(&Action {
                primitive: "palpate_rotations".into(),
                configuration: vec![0.0, 0.5, 1.0, 1.5],
                speed: 400.0,
            })
            .unwrap();
        assert_eq!(rec.frames.len(), 40);
        rec.validate().unwrap();
        assert_eq!(rec.frames[10].joint_positions[1], 0.5);
        assert_eq!(rec.frames[39].joint_positions[1], 1.5);
        assert!(rec.frames[10].time_s > rec.frames[9].time_s);
        assert_eq!(rec.object.as_ref().unwrap().class, "apple");
    }

    #[test]
    fn streaming_can_stop_after_the_fewest_touches() {
        let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 6).unwrap();
        sim.place(&nominal_object("apple").unwrap());
        let mut seen = 0;
        let rec = sim
            .execute_streaming(
                &Action {
                    primitive: "palpate_rotations".into(),
                    configuration: vec![0.0, 1.0],
                    speed: 200.0,
                },
                &mut |_| {
                    seen += 1;
                    if seen == 3 {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                },
            )
            .unwrap();
        assert_eq!(seen, 3);
        assert_eq!(rec.frames.len(), 3);
        // The fingers were opened after the stop.
        assert_eq!(sim.physics().position_microsteps(), 0);
    }

    #[test]
    fn hysteresis_reads_high_after_the_rotor_slips_back() {
        let mut with = StrainGripperConfig::default();
        with.amplifier.noise_density_v_per_sqrt_hz = 0.0;
        with.placement.squeeze_jitter_std_m = 0.0;
        // Low gain, so the amplifier does not clip at the pull-out force.
        with.amplifier.gain_resistor_ohm = 300.0;
        let mut without = with.clone();
        without.gauge.hysteresis_fraction = 0.0;
        let phone = nominal_object("smartphone").unwrap();
        let mut a = StrainGripperPhysics::new(with, 1).unwrap();
        let mut b = StrainGripperPhysics::new(without, 1).unwrap();
        for p in [&mut a, &mut b] {
            p.place(Some(phone.clone()));
            p.set_rotation(0.0).unwrap();
        }
        // Close until the motor has pulled out at least once.
        while a.slipped_microsteps() == 0 {
            a.close(1).unwrap();
            b.close(1).unwrap();
        }
        assert_eq!(a.slipped_microsteps(), b.slipped_microsteps());
        let (va, vb) = (a.noiseless_output_v(), b.noiseless_output_v());
        assert!(va > vb, "with hysteresis {va}, without {vb}");
        // A few % of the peak, not more.
        assert!(va - vb < 0.1 * va);
    }

    #[test]
    fn object_wider_than_the_opening_does_not_hang() {
        let mut p = StrainGripperPhysics::new(StrainGripperConfig::default(), 0).unwrap();
        let mut huge = nominal_object("smartphone").unwrap();
        huge.shape = super::super::objects::Shape::Circle { radius_m: 0.08 };
        p.place(Some(huge));
        assert!(p.set_rotation(f64::NAN).is_err());
        p.set_rotation(0.0).unwrap();
        p.close(3).unwrap();
        assert!(p.read_counts().unwrap() > 0);
    }
}
