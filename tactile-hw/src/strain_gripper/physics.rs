//! The measurement chain as pure functions: foam pads, contact area, finger cantilever,
//! Wheatstone bridge, amplifier, ADC, and the quasi-static equilibrium of motor, fingers,
//! pads and object.
//!
//! All functions are deterministic; noise is added by the simulator.

use super::objects::{ContactLaw, SimObject};
use super::spec::{FingerSpec, FoamLayer, PadStackSpec, StrainGripperConfig};

/// Strain of one foam layer under compressive stress `stress_pa`:
/// `ε = σ ε_d / (E ε_d + σ)`, the inverse of `σ = E ε / (1 − ε / ε_d)`.
///
/// ```
/// # use tactile_hw::strain_gripper::{physics::foam_strain, FoamLayer};
/// let l = FoamLayer { thickness_m: 0.01, modulus_pa: 20e3, densification_strain: 0.8 };
/// assert_eq!(foam_strain(0.0, &l), 0.0);
/// assert!((foam_strain(1.0, &l) - 1.0 / 20e3).abs() < 1e-8); // linear at small stress
/// assert!(foam_strain(1e9, &l) < 0.8); // never beyond densification
/// ```
pub fn foam_strain(stress_pa: f64, layer: &FoamLayer) -> f64 {
    if stress_pa <= 0.0 {
        return 0.0;
    }
    let ed = layer.densification_strain;
    stress_pa * ed / (layer.modulus_pa * ed + stress_pa)
}

/// Compression of the whole pad stack (both layers in series carry the same stress),
/// metres.
pub fn pad_compression_m(stress_pa: f64, pads: &PadStackSpec) -> f64 {
    pads.low_density.thickness_m * foam_strain(stress_pa, &pads.low_density)
        + pads.high_density.thickness_m * foam_strain(stress_pa, &pads.high_density)
}

/// Area over which an object pressed `compression_m` into the pad touches it, square
/// metres: an ellipse of semi-axes `√(2 ρ δ)` (the chord of a curved surface sunk `δ`
/// into the foam), each capped at the pad's semi-axis; a flat direction (`None` or
/// ρ ≥ 10 m) covers the pad at once.
pub fn contact_area_m2(
    compression_m: f64,
    radius_h_m: f64,
    radius_v_m: Option<f64>,
    pads: &PadStackSpec,
) -> f64 {
    let semi = |rho: Option<f64>, cap: f64| match rho {
        Some(r) if r < 10.0 => (2.0 * r * compression_m.max(0.0)).sqrt().min(cap),
        _ => cap,
    };
    std::f64::consts::PI
        * semi(Some(radius_h_m), pads.semi_axis_horizontal_m)
        * semi(radius_v_m, pads.semi_axis_vertical_m)
}

/// Surface strain at the gauge per newton of force applied `load_arm_m` from the root:
/// `ε/F = 6 (L − x_g) / (E w t²)` (Euler–Bernoulli cantilever; zero when the load acts
/// between root and gauge).
pub fn cantilever_strain_per_newton(finger: &FingerSpec, load_arm_m: f64) -> f64 {
    let arm = (load_arm_m - finger.gauge_position_m).max(0.0);
    6.0 * arm / (finger.youngs_modulus_pa * finger.width_m * finger.thickness_m.powi(2))
}

/// Stiffness of the finger at the load point, `3 E I / L³`, `I = w t³ / 12`, N/m.
pub fn cantilever_stiffness_n_per_m(finger: &FingerSpec, load_arm_m: f64) -> f64 {
    let i = finger.width_m * finger.thickness_m.powi(3) / 12.0;
    3.0 * finger.youngs_modulus_pa * i / load_arm_m.max(1e-4).powi(3)
}

/// Output of the Wheatstone bridge, volts, for the paper's arrangement: active gauges R1
/// and R2 (one per finger, both in tension when squeezing) in *opposite* arms, R3 and R4
/// passive on the gripper body:
///
/// `V = V_ex [ R2/(R2 + R4) − R3/(R1 + R3) ] = V_ex [ (1 + x2)/(2 + x2) − 1/(2 + x1) ]`
/// with `x_i = GF ε_i` and all nominal resistances equal. For `x1 = x2 = x` this is
/// `V_ex x / (2 + x) ≈ V_ex GF ε / 2`: the two fingers add.
///
/// ```
/// # use tactile_hw::strain_gripper::physics::bridge_output_v;
/// assert_eq!(bridge_output_v(5.0, 2.0, 0.0, 0.0), 0.0);
/// let v = bridge_output_v(5.0, 2.0, 1e-3, 1e-3);
/// assert!((v - 5.0 * 2e-3 / 2.002).abs() < 1e-12);
/// ```
pub fn bridge_output_v(excitation_v: f64, gauge_factor: f64, strain_1: f64, strain_2: f64) -> f64 {
    let x1 = gauge_factor * strain_1;
    let x2 = gauge_factor * strain_2;
    excitation_v * ((1.0 + x2) / (2.0 + x2) - 1.0 / (2.0 + x1))
}

/// ADC code of an input voltage: `floor(V 2^bits / V_ref)` clamped to `0 ..= 2^bits − 1`.
///
/// ```
/// # use tactile_hw::strain_gripper::{physics::adc_counts, StrainGripperConfig};
/// let c = StrainGripperConfig::default();
/// assert_eq!(adc_counts(-0.3, &c), 0);
/// assert_eq!(adc_counts(0.005, &c), 1);
/// assert_eq!(adc_counts(9.0, &c), 1023);
/// ```
pub fn adc_counts(volts: f64, config: &StrainGripperConfig) -> u16 {
    let max = f64::from(config.max_counts());
    let c = (volts / config.lsb_v()).floor();
    if c.is_nan() {
        0
    } else {
        c.clamp(0.0, max) as u16
    }
}

/// Amplifier output for a bridge voltage: `G V_b + offset + noise`, clamped to the
/// output swing `low .. V+ − headroom`.
pub fn amplifier_output_v(bridge_v: f64, noise_v: f64, config: &StrainGripperConfig) -> f64 {
    let a = &config.amplifier;
    (config.amplifier_gain() * bridge_v + a.output_offset_v + noise_v)
        .clamp(a.output_low_v, a.supply_v - a.output_headroom_v)
}

/// Where one placement of an object meets the fingers.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactGeometry {
    /// Object width along the squeeze, metres.
    pub width_m: f64,
    /// Horizontal contact radius, metres.
    pub radius_h_m: f64,
    /// Vertical contact radius, metres (`None` = flat).
    pub radius_v_m: Option<f64>,
    /// Force–deformation law of the object.
    pub law: ContactLaw,
    /// Lever arm of each finger (root to the contact point), metres.
    pub load_arm_m: [f64; 2],
}

impl ContactGeometry {
    /// Geometry of `object` at rotation `angle_rad`, contact `load_arm_m` from the roots.
    pub fn new(object: &SimObject, angle_rad: f64, load_arm_m: [f64; 2]) -> Self {
        Self {
            width_m: object.shape.width_m(angle_rad),
            radius_h_m: object.shape.curvature_radius_m(angle_rad),
            radius_v_m: object.vertical_radius_m,
            law: object.law.clone(),
            load_arm_m,
        }
    }
}

/// The quasi-static state of the chain at one motor position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Force of each finger on the object, newtons.
    pub force_n: f64,
    /// Contact stress in the pads, pascals.
    pub stress_pa: f64,
    /// Compression of each pad, metres.
    pub pad_compression_m: f64,
    /// Loss of width of the object, metres.
    pub object_deformation_m: f64,
    /// Lag of the rotor behind its commanded angle under the load torque, radians.
    pub lag_rad: f64,
}

/// Outcome of [`solve_equilibrium`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solution {
    /// The pads have not reached the object: no force.
    Free,
    /// Loaded equilibrium.
    Loaded(Equilibrium),
    /// The load torque would exceed the holding torque: the rotor pulls out (slips). The
    /// state at the holding torque is given.
    PullOut(Equilibrium),
}

struct Chain<'a> {
    c: &'a StrainGripperConfig,
    g: &'a ContactGeometry,
    compliance_m_per_n: f64,
}

impl Chain<'_> {
    fn force(&self, stress: f64) -> (f64, f64) {
        let comp = pad_compression_m(stress, &self.c.pads);
        let area = contact_area_m2(comp, self.g.radius_h_m, self.g.radius_v_m, &self.c.pads);
        (stress * area, comp)
    }

    /// Commanded motor angle (beyond the angle of first touch) that yields `stress`.
    fn motor_angle_beyond_touch(&self, stress: f64) -> (f64, Equilibrium) {
        let (f, comp) = self.force(stress);
        let d_obj = self.g.law.deformation_m(
            f,
            stress,
            self.g.width_m,
            self.g.radius_h_m,
            self.g.radius_v_m,
        );
        let squeeze = 2.0 * comp + f * self.compliance_m_per_n + d_obj;
        let r = self.c.transmission.pinion_radius_m;
        let torque = 2.0 * r * f;
        let ratio = (torque / self.c.motor.holding_torque_nm).min(1.0);
        let lag = ratio.asin() / f64::from(self.c.motor.rotor_teeth);
        (
            0.5 * squeeze / r + lag,
            Equilibrium {
                force_n: f,
                stress_pa: stress,
                pad_compression_m: comp,
                object_deformation_m: d_obj,
                lag_rad: lag,
            },
        )
    }
}

/// Motor angle at which the pads first touch the object, radians from fully open.
pub fn touch_angle_rad(config: &StrainGripperConfig, geometry: &ContactGeometry) -> f64 {
    0.5 * (config.transmission.opening_gap_m - geometry.width_m)
        / config.transmission.pinion_radius_m
}

fn chain<'a>(config: &'a StrainGripperConfig, geometry: &'a ContactGeometry) -> Chain<'a> {
    Chain {
        c: config,
        g: geometry,
        compliance_m_per_n: geometry
            .load_arm_m
            .iter()
            .map(|&l| 1.0 / cantilever_stiffness_n_per_m(&config.finger, l))
            .sum(),
    }
}

/// Pad stress at which the load torque `2 r F` reaches the motor's holding torque, pascals
/// (bisection on the increasing `F(σ) = σ A(δ(σ))`). Depends only on the placement, so
/// callers that solve many positions compute it once.
pub fn pull_out_stress_pa(config: &StrainGripperConfig, geometry: &ContactGeometry) -> f64 {
    let chain = chain(config, geometry);
    let f_lim = config.motor.holding_torque_nm / (2.0 * config.transmission.pinion_radius_m);
    let mut hi = 1e3;
    while chain.force(hi).0 < f_lim && hi < 1e12 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if chain.force(mid).0 < f_lim {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Solve the quasi-static chain motor → pinion/racks → fingers (cantilevers) → foam pads →
/// object at the actual rotor angle `motor_angle_rad` (commanded angle minus slipped
/// cycles), radians from fully open.
///
/// Every element's deflection is closed form in the pad stress σ (foam strain, contact
/// area, `F = σ A`, finger `F / k`, object `d(F)`, rotor lag `asin(2 r F / T_hold) / Z`),
/// and the commanded angle they add up to is increasing in σ, so σ is found by bisection
/// (52 halvings) below the stress at which the load torque reaches the holding torque
/// ([`pull_out_stress_pa`]).
///
/// Complexity: O(110) evaluations of the closed forms; O(52) with
/// [`solve_equilibrium_with_limit`].
pub fn solve_equilibrium(
    config: &StrainGripperConfig,
    geometry: &ContactGeometry,
    motor_angle_rad: f64,
) -> Solution {
    if motor_angle_rad <= touch_angle_rad(config, geometry) {
        return Solution::Free;
    }
    let limit = pull_out_stress_pa(config, geometry);
    solve_equilibrium_with_limit(config, geometry, motor_angle_rad, limit)
}

/// [`solve_equilibrium`] with the pull-out stress already computed by
/// [`pull_out_stress_pa`] for this `geometry`.
pub fn solve_equilibrium_with_limit(
    config: &StrainGripperConfig,
    geometry: &ContactGeometry,
    motor_angle_rad: f64,
    pull_out_stress_pa: f64,
) -> Solution {
    let beyond = motor_angle_rad - touch_angle_rad(config, geometry);
    if beyond.is_nan() || beyond <= 0.0 {
        return Solution::Free;
    }
    let chain = chain(config, geometry);
    let (angle_lim, eq_lim) = chain.motor_angle_beyond_touch(pull_out_stress_pa);
    if beyond > angle_lim {
        return Solution::PullOut(eq_lim);
    }
    let (mut lo, mut hi) = (0.0, pull_out_stress_pa);
    for _ in 0..52 {
        let mid = 0.5 * (lo + hi);
        if chain.motor_angle_beyond_touch(mid).0 < beyond {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Solution::Loaded(chain.motor_angle_beyond_touch(0.5 * (lo + hi)).1)
}

#[cfg(test)]
mod tests {
    use super::super::objects::nominal_object;
    use super::*;

    fn geom(class: &str) -> ContactGeometry {
        ContactGeometry::new(&nominal_object(class).unwrap(), 0.0, [0.06, 0.06])
    }

    #[test]
    fn free_before_touch_then_force_grows() {
        let c = StrainGripperConfig::default();
        let g = geom("apple");
        let touch = touch_angle_rad(&c, &g);
        assert_eq!(solve_equilibrium(&c, &g, touch - 1e-3), Solution::Free);
        let mut last = 0.0;
        for k in 1..40 {
            let a = touch + f64::from(k) * c.microstep_rad() * 4.0;
            let f = match solve_equilibrium(&c, &g, a) {
                Solution::Loaded(e) => e.force_n,
                Solution::PullOut(e) => e.force_n,
                Solution::Free => panic!("free after touch"),
            };
            assert!(f >= last);
            last = f;
        }
        assert!(last > 0.1);
    }

    #[test]
    fn equilibrium_adds_up_to_the_commanded_angle() {
        let c = StrainGripperConfig::default();
        let g = geom("stress_ball");
        let a = touch_angle_rad(&c, &g) + 0.1;
        let Solution::Loaded(e) = solve_equilibrium(&c, &g, a) else {
            panic!("expected a loaded state")
        };
        let k = cantilever_stiffness_n_per_m(&c.finger, 0.06);
        let squeeze = 2.0 * e.pad_compression_m + 2.0 * e.force_n / k + e.object_deformation_m;
        let back =
            touch_angle_rad(&c, &g) + 0.5 * squeeze / c.transmission.pinion_radius_m + e.lag_rad;
        assert!((back - a).abs() < 1e-9, "{back} vs {a}");
    }

    #[test]
    fn stiff_object_pulls_the_motor_out_eventually() {
        let c = StrainGripperConfig::default();
        let g = geom("smartphone");
        let a = touch_angle_rad(&c, &g) + 2.0;
        match solve_equilibrium(&c, &g, a) {
            Solution::PullOut(e) => {
                let f_lim = c.motor.holding_torque_nm / (2.0 * c.transmission.pinion_radius_m);
                assert!((e.force_n - f_lim).abs() / f_lim < 1e-6);
            }
            other => panic!("expected pull-out, got {other:?}"),
        }
    }

    #[test]
    fn cantilever_numbers() {
        let c = StrainGripperConfig::default();
        // 6 · 0.05 / (3.5e9 · 0.02 · 0.004²) = 2.679e-4 per newton.
        let s = cantilever_strain_per_newton(&c.finger, 0.06);
        assert!((s - 2.678_571e-4).abs() < 1e-9);
        assert_eq!(cantilever_strain_per_newton(&c.finger, 0.005), 0.0);
        // 3 E w t³ / 12 / L³ = 5185 N/m.
        let k = cantilever_stiffness_n_per_m(&c.finger, 0.06);
        assert!((k - 5185.185).abs() < 0.01);
    }

    #[test]
    fn contact_area_caps_at_the_pad() {
        let c = StrainGripperConfig::default();
        let full = std::f64::consts::PI * 0.010 * 0.015;
        assert!((contact_area_m2(0.0, 1.0, None, &c.pads)).abs() < 1e-15);
        assert!((contact_area_m2(0.01, 0.04, Some(0.04), &c.pads) - full).abs() < 1e-12);
        assert!((contact_area_m2(0.0, 20.0, None, &c.pads) - full).abs() < 1e-12);
    }

    #[test]
    fn amplifier_clamps_to_its_swing() {
        let c = StrainGripperConfig::default();
        assert_eq!(amplifier_output_v(1.0, 0.0, &c), 4.1);
        assert_eq!(amplifier_output_v(0.0, 0.0, &c), 0.0);
    }
}
