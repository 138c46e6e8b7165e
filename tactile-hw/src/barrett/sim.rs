//! The Barrett Hand simulator: [`BarrettSim`] squeezes a placed foam sample or Table 2.5
//! object with one action `(configuration, speed)` of §2.2 / §3.1 and records the
//! `/bhand_node` topics at 200 Hz (four pads, eight joint positions, eight efforts).
//!
//! One message (every `1 / publish_hz` s):
//! 1. contact at the current joints: each finger's two links are sampled (forward
//!    kinematics, [`super::kinematics::finger_points_mm`]) and every sample inside the block
//!    is indented `δ` into it; the local strain is `δ / h` (`h` the block's thickness along
//!    the squeeze), the local stress [`Foam::stress_kpa`] at the finger's strain rate (rigid objects: `E ε`), the force of a sample stress × (link width × sample spacing), along
//!    the face's normal (a link touches when any part of its width is over the block);
//! 2. the torques of those forces about the base and tip joints (the joint axes from the
//!    same FK); a base link whose contact torque reaches the motor's breakaway torque is
//!    blocked (the TorqueSwitch passes the motion to the tip), a tip whose torque reaches the
//!    tip's stall torque is blocked, and a finger with a sample at the densification strain
//!    rests on compacted foam (both links blocked); both blocked = stall;
//! 3. the pads get the true pressure (finger pads: the local stress under each cell of the
//!    distal link; palm: see the table), then one [`BarrettPad::read`] each (stale frames,
//!    offsets, drift, the reversed cell); the fingertip torque sensors read the tip torques;
//! 4. [`StopMonitor`] ends the recording (joint limit, taxel threshold, stall), else
//!    [`FingerMotion::step`] moves the fingers.
//!
//! Before closing the hand rests for `idle_s` (the thesis's recordings start before the
//! motion: §3.2.1 takes its baseline from the last 100 samples before first contact).
//!
//! | quantity | value | source |
//! |---|---|---|
//! | lateral (3) block | lying on the palm, its smallest dimension `h` along the palm normal `z`; the fingers press its top face (`z = D_W + h`) towards the palm; only the part over the palm, inside the knuckles (`|x|, |y| < A_1 −` half the link width), is compressed — the overhang bends away; a sample's indentation is the lesser of its depths below the top face and behind the knuckle-side (`+y`) face the fingers come from | T §2.2, §3.2.2; the overhang and the nearest-face depth C |
//! | opposite (1, 2) block | standing on the palm between F3 (`+y`) and F1/F2 (`−y`), `h` along `y` centred on the palm, the middle dimension along `z`, the largest along `x`; both sides squeeze it: a sample's strain is its own indentation plus the deepest one of the other side, over `h`; a sample's indentation is the lesser of its depths behind its side's face and below the top face (a fingertip curling over a block shorter than the finger lands on the top) | T §2.2 (Fig. 2.6a); placement and the nearest-face depth C |
//! | configuration 2 | the block is held `lift_without_palm_mm` (10 mm) above the palm (a top grasp from the arm): the palm pad is not loaded | T §2.2 footnote; the gap C |
//! | palm pressure | lateral: the fingers' total normal force over the palm cells under the block (the foam spreads the load); opposite with palm: `μ` (0.5) × the squeeze force over those cells (the curling fingers drag the block onto the palm) | C |
//! | link width | 3 × √0.3 cm² = 16.4 mm (the finger pad's three columns) | spec layout (C there) |
//! | samples | 11 per link; a sample's contact length the spacing (7 mm base link, 5.1 mm distal), at least `min_contact_mm` (5 mm) per link in contact (a rigid edge still loads a pad row) | C |
//! | motor | breakaway (base) torque 1.8 N·m = 15 N at the fingertip (A₂ + A₃ = 120 mm); tip stall torque 0.75 N·m = 15 N × A₃ | D (BH8-series datasheet, "15 N active fingertip force", quoted from memory); the lever C |
//! | densified foam | a finger with a sample at `ε_D` ([`Foam::densification_strain`]) is blocked: compacted foam is solid (the stress law itself caps at 0.99 `ε_D`, which would let a narrow fingertip poke through to the palm) | C (Gibson & Ashby: past densification the foam behaves as the solid) |
//! | objects | Table 2.5's dimensions as blocks of their [`super::materials::ObjectMaterial`] through the foams' compression law (the materials are argued: see [`super::materials`]); the YCB prism's holes are ignored (a solid prism) | T Table 2.5; materials C |
//! | placement | a person sets the block in the open hand by eye, without a fixture: each squeeze places its centre uniformly within ±`placement_mm` (4 mm) of the nominal position across the squeeze axis (lateral: both palm axes; opposite: along the fingers' spread axis `x` and off-centre between the two sides along `y`), drawn from the simulator's seed and the trial number | C (the size of an eye-placed offset; chosen before any result was looked at) |
//! | taxel threshold | 5 N/cm² on the raw values (half the range; the thesis's value is a script parameter it does not state) | C |
//! | memory | between squeezes of one sample a residual strain [`Foam::residual_strain`] after `rest_s` (30 s) thins the block (`h (1 − r)`) | T §2.3 via [`super::materials`]; the rest C |
//!
//! The true first contact (the first message with any link indented into the block) is
//! [`BarrettSim::last_contact_step`]: the index of that frame in the last recording, for
//! scoring an onset detector against.
//!
//! ```
//! use tactile_core::Gripper;
//! use tactile_hw::barrett::{BarrettSpec, materials::{foams, FoamSample},
//!     primitives::{Configuration, Speed, Squeeze}, sim::BarrettSim};
//! let mut sim = BarrettSim::new(BarrettSpec::default(), 7).unwrap();
//! let gv = foams().into_iter().find(|f| f.name == "GV5030").unwrap();
//! sim.place(FoamSample::draw(&gv, 0.15, 1).unwrap());
//! let a = Squeeze { configuration: Configuration::Lateral, speed: Speed::Fast }.to_action();
//! let rec = sim.execute(&a).unwrap();
//! rec.validate().unwrap();
//! let onset = sim.last_contact_step().unwrap();
//! assert!(onset >= 100 && onset < rec.frames.len());
//! assert_eq!(rec.frames[0].pads.len(), 4);
//! ```

use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tactile_core::{
    Action, Error, Frame, Gripper, JointSpec, ObjectId, PadSpec, Recording, Result, Sensor,
};

use super::kinematics::finger_frames;
use super::materials::{BarrettObject, Foam, FoamSample};
use super::primitives::{
    Blocked, Configuration, FingerMotion, SQUEEZE, Squeeze, StopMonitor, StopReason,
};
use super::sensors::{
    BarrettPad, FingertipTorque, PadImperfections, TorqueImperfections, joint_state_efforts,
};
use super::spec::{BarrettSpec, CELLS_PER_PAD, DEVICE_NAME, PadKind, joint};

/// What can be placed in the hand.
#[derive(Debug, Clone, PartialEq)]
pub enum Placed {
    /// A foam sample of Table 2.6.
    Foam(FoamSample),
    /// An object of Table 2.5 (a stiff block).
    Object(BarrettObject),
}

impl From<FoamSample> for Placed {
    fn from(s: FoamSample) -> Self {
        Placed::Foam(s)
    }
}

impl From<BarrettObject> for Placed {
    fn from(o: BarrettObject) -> Self {
        Placed::Object(o)
    }
}

impl Placed {
    /// Label (the foam type or the object label).
    pub fn label(&self) -> &'static str {
        match self {
            Placed::Foam(s) => s.foam.name,
            Placed::Object(o) => o.label,
        }
    }

    /// Dimensions, mm.
    pub fn dimensions_mm(&self) -> [f64; 3] {
        match self {
            Placed::Foam(s) => s.foam.dimensions_mm,
            Placed::Object(o) => o.dimensions_mm,
        }
    }

    /// Whether it fits under the lateral fingers (smallest dimension ≤ 70 mm, T §4.6).
    pub fn fits_lateral(&self) -> bool {
        self.dimensions_mm()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            <= BarrettObject::LATERAL_MAX_MM
    }
}

/// The simulator's argued choices (module table).
#[derive(Debug, Clone, PartialEq)]
pub struct BarrettSimConfig {
    /// Taxel stop threshold on the raw values, N/cm².
    pub taxel_threshold_n_per_cm2: f64,
    /// Rest before the fingers start closing, s.
    pub idle_s: f64,
    /// Base-joint torque at which the TorqueSwitch breaks away, N·m.
    pub breakaway_nm: f64,
    /// Tip-joint stall torque, N·m.
    pub tip_stall_nm: f64,
    /// Contact width of a link, mm.
    pub link_width_mm: f64,
    /// Samples per link.
    pub samples_per_link: usize,
    /// Least contact length of a link in contact, mm.
    pub min_contact_mm: f64,
    /// Half-width of the uniform placement offset of a squeezed block, mm.
    pub placement_mm: f64,
    /// Gap between the block and the palm in configuration 2, mm.
    pub lift_without_palm_mm: f64,
    /// Friction coefficient dragging an opposite-grasped block onto the palm.
    pub palm_friction: f64,
    /// Rest between two squeezes of the same sample, s (memory-foam recovery).
    pub rest_s: f64,
    /// The pads' imperfections.
    pub pads: PadImperfections,
    /// The torque sensors' imperfections.
    pub torque: TorqueImperfections,
}

impl Default for BarrettSimConfig {
    fn default() -> Self {
        Self {
            taxel_threshold_n_per_cm2: 5.0,
            idle_s: 1.0,
            breakaway_nm: 1.8,
            tip_stall_nm: 0.75,
            link_width_mm: 3.0 * (0.3f64 * 100.0).sqrt(),
            samples_per_link: 11,
            min_contact_mm: 5.0,
            placement_mm: 4.0,
            lift_without_palm_mm: 10.0,
            palm_friction: 0.5,
            rest_s: 30.0,
            pads: PadImperfections::default(),
            torque: TorqueImperfections::default(),
        }
    }
}

impl BarrettSimConfig {
    /// Check the numbers.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] naming the bad field.
    pub fn validate(&self) -> Result<()> {
        for (n, v) in [
            ("taxel_threshold_n_per_cm2", self.taxel_threshold_n_per_cm2),
            ("breakaway_nm", self.breakaway_nm),
            ("tip_stall_nm", self.tip_stall_nm),
            ("link_width_mm", self.link_width_mm),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::param(n, v, "must be positive and finite"));
            }
        }
        for (n, v) in [
            ("idle_s", self.idle_s),
            ("min_contact_mm", self.min_contact_mm),
            ("lift_without_palm_mm", self.lift_without_palm_mm),
            ("palm_friction", self.palm_friction),
            ("rest_s", self.rest_s),
            ("placement_mm", self.placement_mm),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::param(n, v, "must be finite and >= 0"));
            }
        }
        if self.samples_per_link < 2 {
            return Err(Error::param(
                "samples_per_link",
                self.samples_per_link,
                "at least 2 (both ends of a link)",
            ));
        }
        self.pads.validate()
    }
}

/// The block as placed for one configuration (wrist frame, mm).
#[derive(Debug, Clone, Copy)]
struct Block {
    lateral: bool,
    /// Thickness along the squeeze axis (after residual strain), mm.
    h: f64,
    /// Half extents of the compressed part across the squeeze: lateral (x, y), opposite (x).
    half_x: f64,
    half_y: f64,
    /// Opposite: z range.
    z: [f64; 2],
    /// Lateral: the top face.
    top: f64,
    /// Half the link width, mm.
    reach: f64,
    /// Placement offset of the block's centre, mm (x, y).
    centre: [f64; 2],
}

impl Block {
    /// Indentation of `p` into the block from finger `k`'s side (0 when outside).
    fn indent(&self, k: usize, p: &Point3<f64>) -> f64 {
        let p = Point3::new(p.x - self.centre[0], p.y - self.centre[1], p.z);
        // a link is `reach` wide: it touches when its edge is over the block
        if p.x.abs() >= self.half_x + self.reach {
            return 0.0;
        }
        if self.lateral {
            if p.y.abs() >= self.half_y || p.z >= self.top {
                return 0.0;
            }
            // the fingers come from the knuckles' side (+y): a link entering over that
            // edge indents the side face, one coming from above the top face
            (self.top - p.z).min(self.half_y - p.y)
        } else {
            if p.z < self.z[0] || p.z > self.z[1] {
                return 0.0;
            }
            // F3 (k = 2) presses the +y face, F1/F2 the −y face; a fingertip curling over
            // a block shorter than the finger comes down on its top face instead: the
            // indentation is the lesser depth (as in the lateral case)
            let d = if k == 2 {
                self.h / 2.0 - p.y
            } else {
                p.y + self.h / 2.0
            };
            d.min(self.z[1] - p.z).max(0.0)
        }
    }

    /// Outward normal of the face finger `k` presses.
    fn normal(&self, k: usize) -> Vector3<f64> {
        if self.lateral {
            Vector3::z()
        } else if k == 2 {
            Vector3::y()
        } else {
            -Vector3::y()
        }
    }
}

/// One finger's contact at one instant.
#[derive(Debug, Clone, Default)]
struct FingerContact {
    touching: bool,
    tau_base_nm: f64,
    tau_tip_nm: f64,
    force_n: f64,
    peak_strain: f64,
    /// A sample reached the densification strain: the link rests on compacted foam.
    solid: bool,
    pad: Vec<f64>,
}

/// The Barrett Hand BH8-282 simulator (module docs).
#[derive(Debug, Clone)]
pub struct BarrettSim {
    spec: BarrettSpec,
    config: BarrettSimConfig,
    joints: Vec<JointSpec>,
    pad_specs: Vec<PadSpec>,
    pads: Vec<BarrettPad>,
    torque: FingertipTorque,
    placed: Option<Placed>,
    residual: f64,
    trial: u32,
    last_contact: Option<usize>,
    last_stop: Option<StopReason>,
    /// Seed of the current session's placements.
    session: u64,
}

impl BarrettSim {
    /// A simulator with the default [`BarrettSimConfig`], seeded.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad spec.
    pub fn new(spec: BarrettSpec, seed: u64) -> Result<Self> {
        Self::with_config(spec, BarrettSimConfig::default(), seed)
    }

    /// A simulator with explicit choices, seeded (the pads' offsets and drift, the torque
    /// offsets and all noise come from `seed`).
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad spec or config.
    pub fn with_config(spec: BarrettSpec, config: BarrettSimConfig, seed: u64) -> Result<Self> {
        spec.validate()?;
        config.validate()?;
        let pads = PadKind::ALL
            .iter()
            .map(|k| BarrettPad::new(&spec, *k, config.pads.clone(), 0.0, seed))
            .collect::<Result<Vec<_>>>()?;
        let torque = FingertipTorque::new(&spec, config.torque.clone(), seed)?;
        Ok(Self {
            joints: spec.joints()?,
            pad_specs: spec.pad_specs(),
            pads,
            torque,
            spec,
            config,
            placed: None,
            residual: 0.0,
            trial: 0,
            last_contact: None,
            last_stop: None,
            session: seed,
        })
    }

    /// Start a new recording session on the same hand: the pads' and torque sensors' noise
    /// and the placement offsets restart from `session_seed`, while everything physical of
    /// the hand — per-cell offsets, drift coefficients, the reversed cell, the torque
    /// offsets, all drawn from the seed of [`BarrettSim::new`] — stays. Use one simulator
    /// seed per hand and one session seed per series of squeezes; simulators built with
    /// different seeds are different hands.
    pub fn new_session(&mut self, session_seed: u64) {
        for p in &mut self.pads {
            p.reseed_noise(session_seed);
        }
        self.torque.reseed_noise(session_seed);
        self.session = session_seed;
    }

    /// Place a foam sample or an object in the hand (a fresh, fully recovered one).
    pub fn place(&mut self, object: impl Into<Placed>) {
        self.placed = Some(object.into());
        self.residual = 0.0;
        self.trial = 0;
    }

    /// What is placed.
    pub fn placed(&self) -> Option<&Placed> {
        self.placed.as_ref()
    }

    /// Index of the frame of the true first contact in the last recording (`None`: no
    /// contact, or nothing executed yet).
    pub fn last_contact_step(&self) -> Option<usize> {
        self.last_contact
    }

    /// Why the last recording ended (`None` before the first).
    pub fn last_stop(&self) -> Option<StopReason> {
        self.last_stop
    }

    /// The choices in use.
    pub fn config(&self) -> &BarrettSimConfig {
        &self.config
    }

    fn block(&self, placed: &Placed, configuration: Configuration, centre: [f64; 2]) -> Block {
        let mut d = placed.dimensions_mm();
        d.sort_by(f64::total_cmp);
        let h = d[0] * (1.0 - self.residual);
        let dw = self.spec.dh.d_w_mm;
        let reach = self.config.link_width_mm / 2.0;
        // the knuckles' inner edge: the base joints sit A_1 from the palm centre
        let knuckle = self.spec.dh.a1_mm - reach;
        match configuration {
            Configuration::Lateral => Block {
                lateral: true,
                h,
                half_x: (d[2] / 2.0).min(knuckle),
                half_y: (d[1] / 2.0).min(knuckle),
                z: [dw, dw + h],
                top: dw + h,
                reach,
                centre,
            },
            c => {
                let lift = if c.uses_palm() {
                    0.0
                } else {
                    self.config.lift_without_palm_mm
                };
                Block {
                    lateral: false,
                    h,
                    half_x: d[2] / 2.0,
                    half_y: h / 2.0,
                    z: [dw + lift, dw + lift + d[1]],
                    top: dw + lift + d[1],
                    reach,
                    centre,
                }
            }
        }
    }

    /// Local stress at strain `e` and rate, kPa.
    fn stress_kpa(placed: &Placed, e: f64, rate: f64) -> Result<f64> {
        match placed {
            Placed::Foam(s) => s.foam.stress_kpa(s.cv40_kpa, s.density_kg_m3, e, rate),
            Placed::Object(o) => {
                let m = o.material;
                m.as_foam(o.label, o.dimensions_mm)
                    .stress_kpa(m.cv40_kpa, m.density_kg_m3, e, rate)
            }
        }
    }

    /// The block centre's placement offset for trial `trial` (module table), mm.
    fn placement(&self, trial: u32) -> [f64; 2] {
        let mut rng = ChaCha8Rng::seed_from_u64(
            self.session ^ (u64::from(trial) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15),
        );
        let w = self.config.placement_mm;
        [0, 1].map(|_| w * (2.0 * rng.random::<f64>() - 1.0))
    }

    /// The sample points of finger `k`'s base and distal links and the joint axes.
    #[allow(clippy::type_complexity)]
    fn finger_geometry(
        &self,
        k: usize,
        q: &[f64; 8],
    ) -> Result<(
        Vec<Point3<f64>>,
        Vec<Point3<f64>>,
        [Point3<f64>; 2],
        [Vector3<f64>; 2],
    )> {
        let (b, t) = joint::FINGER[k];
        let spread = match k {
            0 => q[joint::F1_SPREAD],
            1 => q[joint::F2_SPREAD],
            _ => 0.0,
        };
        let f = finger_frames(&self.spec.dh, k as u8 + 1, spread, q[b], q[t])?;
        let o = |m: &nalgebra::Matrix4<f64>| Point3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
        let z = |m: &nalgebra::Matrix4<f64>| Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]);
        let n = self.config.samples_per_link;
        let line = |a: Point3<f64>, c: Point3<f64>| -> Vec<Point3<f64>> {
            (0..n)
                .map(|i| a + (c - a) * (i as f64 / (n - 1) as f64))
                .collect()
        };
        let (o2, o3, o4) = (o(&f[1]), o(&f[2]), o(&f[3]));
        Ok((line(o2, o3), line(o3, o4), [o2, o3], [z(&f[1]), z(&f[2])]))
    }

    /// Contact of every finger at joints `q`; `prev_strain` the fingers' peak strains of the
    /// last message (for the strain rate).
    fn contact(
        &self,
        placed: &Placed,
        block: &Block,
        q: &[f64; 8],
        prev_strain: &[f64; 3],
        dt: f64,
    ) -> Result<[FingerContact; 3]> {
        let mut geo = Vec::with_capacity(3);
        let mut indents = Vec::with_capacity(3);
        for k in 0..3 {
            let g = self.finger_geometry(k, q)?;
            let base: Vec<f64> = g.0.iter().map(|p| block.indent(k, p)).collect();
            let tip: Vec<f64> = g.1.iter().map(|p| block.indent(k, p)).collect();
            indents.push((base, tip));
            geo.push(g);
        }
        // opposite: the deepest indentation of the other side adds to a sample's strain
        let deepest = |ks: &[usize]| {
            ks.iter()
                .flat_map(|&k| indents[k].0.iter().chain(indents[k].1.iter()))
                .fold(0.0f64, |m, v| m.max(*v))
        };
        let other = if block.lateral {
            [0.0; 3]
        } else {
            let d3 = deepest(&[2]);
            let d12 = deepest(&[0, 1]);
            [d3, d3, d12]
        };
        let w = self.config.link_width_mm;
        let mut out: [FingerContact; 3] = Default::default();
        for k in 0..3 {
            let (base_pts, tip_pts, origins, axes) = &geo[k];
            let (base_d, tip_d) = &indents[k];
            let touching = base_d.iter().chain(tip_d.iter()).any(|d| *d > 0.0);
            let strain_of = |d: f64| {
                if d > 0.0 {
                    (d + other[k]) / block.h
                } else {
                    0.0
                }
            };
            let peak = base_d
                .iter()
                .chain(tip_d.iter())
                .map(|d| strain_of(*d))
                .fold(0.0f64, f64::max);
            let rate = (peak - prev_strain[k]) / dt;
            let normal = block.normal(k);
            let mut tau = [0.0f64; 2];
            let mut force = 0.0;
            let link_len = |pts: &[Point3<f64>]| (pts[pts.len() - 1] - pts[0]).norm();
            for (link, (pts, ds)) in [(base_pts, base_d), (tip_pts, tip_d)]
                .into_iter()
                .enumerate()
            {
                let spacing = link_len(pts) / (pts.len() - 1) as f64;
                let in_contact = ds.iter().filter(|d| **d > 0.0).count();
                if in_contact == 0 {
                    continue;
                }
                // at least min_contact_mm of the link carries load
                let len = (spacing * in_contact as f64).max(self.config.min_contact_mm);
                let per_sample = len / in_contact as f64;
                for (p, d) in pts.iter().zip(ds.iter()) {
                    if *d <= 0.0 {
                        continue;
                    }
                    let sigma = Self::stress_kpa(placed, strain_of(*d), rate)?;
                    let f_n = sigma * w * per_sample * 1e-3; // kPa × mm² = mN
                    let fv = normal * f_n;
                    force += f_n;
                    // base joint: every link; tip joint: the distal link only
                    tau[0] += (p - origins[0]).cross(&fv).dot(&axes[0]) * 1e-3;
                    if link == 1 {
                        tau[1] += (p - origins[1]).cross(&fv).dot(&axes[1]) * 1e-3;
                    }
                }
            }
            // the finger pad: the local stress under each cell of the distal link
            let layout = &self.pad_specs[k + 1].layout;
            let (o3, o4) = (tip_pts[0], tip_pts[tip_pts.len() - 1]);
            let along = (o4 - o3).norm();
            let mut pad = vec![0.0; CELLS_PER_PAD];
            if touching {
                for (c, cell) in layout.cells.iter().enumerate() {
                    let p = o3 + (o4 - o3) * (cell.y_mm / along).min(1.0);
                    let d = block.indent(k, &p);
                    if d > 0.0 {
                        // kPa → N/cm² (1 N/cm² = 10 kPa)
                        pad[c] = Self::stress_kpa(placed, strain_of(d), rate)? / 10.0;
                    }
                }
            }
            let density = match placed {
                Placed::Foam(s) => s.density_kg_m3,
                Placed::Object(o) => o.material.density_kg_m3,
            };
            let solid = peak >= Foam::densification_strain(density);
            out[k] = FingerContact {
                touching,
                solid,
                tau_base_nm: tau[0].abs(),
                tau_tip_nm: tau[1].abs(),
                force_n: force,
                peak_strain: peak,
                pad,
            };
        }
        Ok(out)
    }

    /// Palm pressure (module table), N/cm².
    fn palm_pressure(&self, block: &Block, configuration: Configuration, force_n: f64) -> Vec<f64> {
        let load = match configuration {
            Configuration::Lateral => force_n,
            Configuration::Opposite => self.config.palm_friction * force_n,
            Configuration::OppositeWithoutPalm => 0.0,
        };
        let cells = &self.pad_specs[0].layout.cells;
        let under: Vec<bool> = cells
            .iter()
            .map(|c| {
                (c.x_mm - block.centre[0]).abs() <= block.half_x
                    && (c.y_mm - block.centre[1]).abs() <= block.half_y
            })
            .collect();
        let area_cm2: f64 = cells
            .iter()
            .zip(&under)
            .filter(|(_, u)| **u)
            .map(|(c, _)| c.area_mm2 / 100.0)
            .sum();
        under
            .iter()
            .map(|u| {
                if *u && area_cm2 > 0.0 {
                    load / area_cm2
                } else {
                    0.0
                }
            })
            .collect()
    }

    fn run(
        &mut self,
        action: &Action,
        on_frame: &mut dyn FnMut(&Frame) -> std::ops::ControlFlow<()>,
    ) -> Result<Recording> {
        let squeeze = Squeeze::from_action(action)?;
        let Some(placed) = self.placed.clone() else {
            return Err(Error::param(
                "object",
                "none",
                "no object in the hand: call BarrettSim::place first",
            ));
        };
        if squeeze.configuration == Configuration::Lateral && !placed.fits_lateral() {
            return Err(Error::param(
                "object",
                placed.label(),
                format!(
                    "does not fit under the lateral fingers (smallest dimension {} mm > {} mm)",
                    placed
                        .dimensions_mm()
                        .iter()
                        .copied()
                        .fold(f64::INFINITY, f64::min),
                    BarrettObject::LATERAL_MAX_MM
                ),
            ));
        }
        let block = self.block(&placed, squeeze.configuration, self.placement(self.trial));
        let dt = 1.0 / self.spec.publish_hz;
        let speed = squeeze.speed.rad_s();
        let idle = (self.config.idle_s * self.spec.publish_hz).round() as usize;
        let mut motion = FingerMotion::new(&self.spec, squeeze);
        let mut stop = StopMonitor::new(self.config.taxel_threshold_n_per_cm2)?;
        let mut prev_strain = [0.0; 3];
        let mut peak_strain = 0.0f64;
        let mut moved = [0.0; 8];
        let mut frames = Vec::new();
        let mut first_contact = None;
        let mut reason = None;
        // bound: idle + the base travel and then the tip's, twice over, at this speed
        let travel = self.spec.base_range_rad[1] + self.spec.tip_range_rad[1];
        let max_steps = idle + (2.0 * travel / (speed * dt)).ceil() as usize + 1;
        for n in 0..max_steps {
            let q = *motion.joints();
            let contact = self.contact(&placed, &block, &q, &prev_strain, dt)?;
            if first_contact.is_none() && contact.iter().any(|c| c.touching) {
                first_contact = Some(n);
            }
            let force: f64 = contact.iter().map(|c| c.force_n).sum();
            let palm = self.palm_pressure(&block, squeeze.configuration, force);
            self.pads[0].set_pressure(&palm)?;
            for k in 0..3 {
                self.pads[k + 1].set_pressure(&contact[k].pad)?;
                prev_strain[k] = contact[k].peak_strain;
                peak_strain = peak_strain.max(contact[k].peak_strain);
            }
            let pads = self
                .pads
                .iter_mut()
                .map(|p| p.read())
                .collect::<Result<Vec<_>>>()?;
            let moving = n >= idle;
            let tips = [
                contact[0].tau_tip_nm,
                contact[1].tau_tip_nm,
                contact[2].tau_tip_nm,
            ];
            let tip_nm = self.torque.read(&tips, if moving { speed } else { 0.0 })?;
            let frame = Frame {
                time_s: n as f64 * dt,
                pads,
                joint_positions: q.to_vec(),
                joint_torques: joint_state_efforts(&tip_nm).to_vec(),
            };
            let halt = on_frame(&frame).is_break();
            let values: Vec<&[f64]> = frame.pads.iter().map(|p| p.values.as_slice()).collect();
            if moving && n > idle {
                reason = stop.check(&self.spec, &q, &moved, speed * dt, &values);
            }
            frames.push(frame);
            if halt || reason.is_some() {
                break;
            }
            if moving {
                let blocked = [0, 1, 2].map(|k| Blocked {
                    base: contact[k].solid || contact[k].tau_base_nm >= self.config.breakaway_nm,
                    tip: contact[k].solid || contact[k].tau_tip_nm >= self.config.tip_stall_nm,
                });
                moved = motion.step(dt, blocked);
            }
        }
        self.last_contact = first_contact;
        self.last_stop = reason;
        self.residual = match &placed {
            Placed::Foam(s) => s.foam.residual_strain(peak_strain, self.config.rest_s),
            Placed::Object(o) => o
                .material
                .as_foam(o.label, o.dimensions_mm)
                .residual_strain(peak_strain, self.config.rest_s),
        };
        let trial = self.trial;
        self.trial += 1;
        Ok(Recording {
            device: DEVICE_NAME.into(),
            object: Some(ObjectId {
                class: placed.label().into(),
                instance: placed.label().into(),
            }),
            action: action.clone(),
            trial,
            frames,
        })
    }
}

impl Gripper for BarrettSim {
    fn name(&self) -> &str {
        DEVICE_NAME
    }

    fn joints(&self) -> &[JointSpec] {
        &self.joints
    }

    fn pads(&self) -> &[PadSpec] {
        &self.pad_specs
    }

    fn primitives(&self) -> Vec<String> {
        vec![SQUEEZE.into()]
    }

    /// Squeeze the placed object (module docs).
    ///
    /// # Errors
    /// [`Error::Unsupported`] / [`Error::InvalidParam`] for an action that is not a
    /// [`Squeeze`]; [`Error::InvalidParam`] (`object`) with nothing placed or an object that
    /// does not fit the lateral configuration.
    fn execute(&mut self, action: &Action) -> Result<Recording> {
        self.run(action, &mut |_| std::ops::ControlFlow::Continue(()))
    }

    fn execute_streaming(
        &mut self,
        action: &Action,
        on_frame: &mut dyn FnMut(&Frame) -> std::ops::ControlFlow<()>,
    ) -> Result<Recording> {
        self.run(action, on_frame)
    }
}
