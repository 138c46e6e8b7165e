//! The paper's ten object classes: geometry seen by the fingers and force–deformation laws.
//!
//! Every number is a plausible physical value for the everyday object the paper names
//! (§4.2, Fig. 6; all < 10 cm across the squeeze), not a value fitted to any result:
//! sizes from common products, stiffnesses from the material and construction
//! (solid plastic shells are orders of magnitude stiffer than the foam pads; sponge and
//! wool are softer than the pads; apple flesh 1–3 MPa with Hertz contact).
//!
//! The rotation of an object about the vertical axis sets what the fingers meet: the
//! width along the squeeze direction is `2 h(θ)` with `h` the support function of the
//! object's horizontal cross-section, and the horizontal radius of curvature at the
//! contact is `ρ = h + h''` (evaluated with a 5° central difference, i.e. averaged over
//! the foam footprint, so flat faces give large but finite radii).

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use tactile_core::ObjectId;

/// Horizontal cross-section of an object (the plane the fingers squeeze in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A disc (can, ball).
    Circle {
        /// Radius, metres.
        radius_m: f64,
    },
    /// An ellipse (mouse, rubber duck); `θ = 0` squeezes across the major axis.
    Ellipse {
        /// Semi-major axis, metres.
        semi_major_m: f64,
        /// Semi-minor axis, metres.
        semi_minor_m: f64,
    },
    /// A rectangle with rounded corners (smartphone, sponge); `θ = 0` squeezes across the
    /// long side.
    RoundedRect {
        /// Half of the long side, metres.
        half_long_m: f64,
        /// Half of the short side, metres.
        half_short_m: f64,
        /// Corner radius, metres.
        corner_radius_m: f64,
    },
    /// A lobed near-circle (bell pepper, apple): support function `r (1 + a cos(nθ))`.
    Lobed {
        /// Mean radius, metres.
        radius_m: f64,
        /// Relative lobe amplitude `a` (convex while `a (n² − 1) < 1`).
        amplitude: f64,
        /// Number of lobes `n`.
        lobes: u32,
    },
}

impl Shape {
    /// Support function `h(θ)`: half of the width along the squeeze direction at rotation
    /// `angle_rad`, metres.
    pub fn half_width_m(&self, angle_rad: f64) -> f64 {
        match *self {
            Shape::Circle { radius_m } => radius_m,
            Shape::Ellipse {
                semi_major_m: a,
                semi_minor_m: b,
            } => ((a * angle_rad.cos()).powi(2) + (b * angle_rad.sin()).powi(2)).sqrt(),
            Shape::RoundedRect {
                half_long_m,
                half_short_m,
                corner_radius_m: rc,
            } => {
                (half_long_m - rc) * angle_rad.cos().abs()
                    + (half_short_m - rc) * angle_rad.sin().abs()
                    + rc
            }
            Shape::Lobed {
                radius_m,
                amplitude,
                lobes,
            } => radius_m * (1.0 + amplitude * (f64::from(lobes) * angle_rad).cos()),
        }
    }

    /// Width along the squeeze direction, metres (`h(θ) + h(θ + π)`).
    pub fn width_m(&self, angle_rad: f64) -> f64 {
        self.half_width_m(angle_rad) + self.half_width_m(angle_rad + std::f64::consts::PI)
    }

    /// Horizontal radius of curvature at the contact, metres, `h + h''` over a 5° central
    /// difference, clamped to 1 mm .. 10 m.
    pub fn curvature_radius_m(&self, angle_rad: f64) -> f64 {
        let d = 5f64.to_radians();
        let h0 = self.half_width_m(angle_rad);
        let hpp = (self.half_width_m(angle_rad + d) - 2.0 * h0 + self.half_width_m(angle_rad - d))
            / (d * d);
        (h0 + hpp).clamp(1e-3, 10.0)
    }

    fn scaled(&self, s: f64) -> Shape {
        match *self {
            Shape::Circle { radius_m } => Shape::Circle {
                radius_m: radius_m * s,
            },
            Shape::Ellipse {
                semi_major_m,
                semi_minor_m,
            } => Shape::Ellipse {
                semi_major_m: semi_major_m * s,
                semi_minor_m: semi_minor_m * s,
            },
            Shape::RoundedRect {
                half_long_m,
                half_short_m,
                corner_radius_m,
            } => Shape::RoundedRect {
                half_long_m: half_long_m * s,
                half_short_m: half_short_m * s,
                corner_radius_m: corner_radius_m * s,
            },
            Shape::Lobed {
                radius_m,
                amplitude,
                lobes,
            } => Shape::Lobed {
                radius_m: radius_m * s,
                amplitude,
                lobes,
            },
        }
    }
}

/// How an object deforms under the squeeze force `F` of the two fingers; every law gives
/// the total loss of width `d(F)` in closed form and is monotone in `F`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ContactLaw {
    /// Linear elastic body: `d = F / k` (solid plastic, electronics).
    Linear {
        /// Stiffness across the squeeze, N/m.
        stiffness_n_per_m: f64,
    },
    /// Thin shell: linear until it buckles (dents), then much softer:
    /// `d = F/k` for `F ≤ F_b`, `F_b/k + (F − F_b)/k_post` beyond (elastic idealisation:
    /// the dent does not stay).
    Shell {
        /// Pre-buckling stiffness, N/m.
        stiffness_n_per_m: f64,
        /// Buckling force, newtons.
        buckling_force_n: f64,
        /// Post-buckling stiffness, N/m.
        post_buckling_stiffness_n_per_m: f64,
    },
    /// Hertz contact of a solid elastic body with a flat on each side:
    /// `d = 2 (9 F² / (16 R E*²))^(1/3)`, `E* = E / (1 − ν²)`, `R = √(ρ_h ρ_v)`.
    Hertz {
        /// Young's modulus of the flesh or elastomer, pascals.
        youngs_modulus_pa: f64,
        /// Poisson's ratio.
        poisson_ratio: f64,
    },
    /// Soft cellular body compressed through its width at the pad's contact stress σ,
    /// with the same densifying law as the foam pads: `d = W σ ε_d / (E ε_d + σ)`.
    Cellular {
        /// Compressive modulus, pascals.
        modulus_pa: f64,
        /// Densification strain (0..1).
        densification_strain: f64,
    },
}

impl ContactLaw {
    /// Total loss of width, metres, under finger force `force_n` transmitted at contact
    /// stress `stress_pa`, for an object `width_m` wide with contact radii `radius_h_m`
    /// (horizontal) and `radius_v_m` (vertical; `None` = flat).
    pub fn deformation_m(
        &self,
        force_n: f64,
        stress_pa: f64,
        width_m: f64,
        radius_h_m: f64,
        radius_v_m: Option<f64>,
    ) -> f64 {
        if force_n <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Linear { stiffness_n_per_m } => force_n / stiffness_n_per_m,
            ContactLaw::Shell {
                stiffness_n_per_m,
                buckling_force_n,
                post_buckling_stiffness_n_per_m,
            } => {
                if force_n <= buckling_force_n {
                    force_n / stiffness_n_per_m
                } else {
                    buckling_force_n / stiffness_n_per_m
                        + (force_n - buckling_force_n) / post_buckling_stiffness_n_per_m
                }
            }
            ContactLaw::Hertz {
                youngs_modulus_pa,
                poisson_ratio,
            } => {
                let e_star = youngs_modulus_pa / (1.0 - poisson_ratio * poisson_ratio);
                let r = (radius_h_m * radius_v_m.unwrap_or(10.0)).sqrt();
                2.0 * (9.0 * force_n * force_n / (16.0 * r * e_star * e_star)).cbrt()
            }
            ContactLaw::Cellular {
                modulus_pa,
                densification_strain,
            } => {
                width_m * stress_pa * densification_strain
                    / (modulus_pa * densification_strain + stress_pa)
            }
        }
    }

    fn stiffened(&self, s: f64) -> ContactLaw {
        match *self {
            ContactLaw::Linear { stiffness_n_per_m } => ContactLaw::Linear {
                stiffness_n_per_m: stiffness_n_per_m * s,
            },
            ContactLaw::Shell {
                stiffness_n_per_m,
                buckling_force_n,
                post_buckling_stiffness_n_per_m,
            } => ContactLaw::Shell {
                stiffness_n_per_m: stiffness_n_per_m * s,
                buckling_force_n: buckling_force_n * s,
                post_buckling_stiffness_n_per_m: post_buckling_stiffness_n_per_m * s,
            },
            ContactLaw::Hertz {
                youngs_modulus_pa,
                poisson_ratio,
            } => ContactLaw::Hertz {
                youngs_modulus_pa: youngs_modulus_pa * s,
                poisson_ratio,
            },
            ContactLaw::Cellular {
                modulus_pa,
                densification_strain,
            } => ContactLaw::Cellular {
                modulus_pa: modulus_pa * s,
                densification_strain,
            },
        }
    }
}

/// One physical object of the catalog.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimObject {
    /// Class and instance, e.g. `apple` / `apple_03`.
    pub id: ObjectId,
    /// Horizontal cross-section.
    pub shape: Shape,
    /// Vertical radius of curvature at the contact, metres; `None` for a flat (vertical
    /// generator: can, bottle, phone, sponge).
    pub vertical_radius_m: Option<f64>,
    /// Force–deformation law.
    pub law: ContactLaw,
    /// True for non-round objects, palpated at four random non-coinciding angles instead of
    /// 0°/45°/90°/135° (paper §3.3, §4.2: "such as a Smartphone").
    pub irregular: bool,
}

/// The paper's class names, in the paper's order (Fig. 6 a–j).
pub const PAPER1_CLASSES: [&str; 10] = [
    "mouse",
    "glue",
    "rubber_duck",
    "smartphone",
    "bell_pepper",
    "wool",
    "stress_ball",
    "sponge",
    "soda_can",
    "apple",
];

/// The nominal (average) object of a paper-1 class, or `None` for an unknown class name.
///
/// Nominal values (sources: typical products and material data):
///
/// | class | cross-section | vertical ρ | law |
/// |---|---|---|---|
/// | mouse | ellipse 45 × 30 mm (semi-axes) | 30 mm | linear 40 N/mm (ABS shell) |
/// | glue | circle r 19 mm | flat | shell 4 N/mm, buckles 15 N (HDPE bottle) |
/// | rubber_duck | ellipse 45 × 38 mm (semi-axes) | 40 mm | shell 1.5 N/mm, 20 N (hollow PVC) |
/// | smartphone | rounded rect 72 × 9 mm, r 4 mm | flat | linear 500 N/mm |
/// | bell_pepper | 4 lobes, r 40 mm, a 0.05 | 40 mm | shell 10 N/mm, 40 N (hollow fruit wall) |
/// | wool | circle r 35 mm | 35 mm | cellular 3 kPa, ε_d 0.7 |
/// | stress_ball | circle r 32 mm | 32 mm | Hertz 60 kPa, ν 0.45 (PU foam elastomer) |
/// | sponge | rounded rect 80 × 55 mm, r 3 mm (< 10 cm across the diagonal too) | flat | cellular 30 kPa, ε_d 0.75 |
/// | soda_can | circle r 33 mm | flat | shell 15 N/mm, 25 N (empty Al can) |
/// | apple | 5 lobes, r 37.5 mm, a 0.02 | 37.5 mm | Hertz 2.5 MPa, ν 0.35 |
///
/// ```
/// # use tactile_hw::strain_gripper::nominal_object;
/// let apple = nominal_object("apple").unwrap();
/// assert!((apple.shape.width_m(0.0) - 0.075).abs() < 1e-9); // odd lobe count: 2 r
/// assert!(nominal_object("banana").is_none());
/// ```
pub fn nominal_object(class: &str) -> Option<SimObject> {
    use ContactLaw::*;
    use Shape::*;
    let mm = 1e-3;
    let n_per_mm = 1e3;
    let (shape, vr, law, irregular) = match class {
        "mouse" => (
            Ellipse {
                semi_major_m: 45.0 * mm,
                semi_minor_m: 30.0 * mm,
            },
            Some(30.0 * mm),
            Linear {
                stiffness_n_per_m: 40.0 * n_per_mm,
            },
            true,
        ),
        "glue" => (
            Circle {
                radius_m: 19.0 * mm,
            },
            None,
            Shell {
                stiffness_n_per_m: 4.0 * n_per_mm,
                buckling_force_n: 15.0,
                post_buckling_stiffness_n_per_m: 1.5 * n_per_mm,
            },
            false,
        ),
        "rubber_duck" => (
            Ellipse {
                semi_major_m: 45.0 * mm,
                semi_minor_m: 38.0 * mm,
            },
            Some(40.0 * mm),
            Shell {
                stiffness_n_per_m: 1.5 * n_per_mm,
                buckling_force_n: 20.0,
                post_buckling_stiffness_n_per_m: 1.0 * n_per_mm,
            },
            true,
        ),
        "smartphone" => (
            RoundedRect {
                half_long_m: 36.0 * mm,
                half_short_m: 4.5 * mm,
                corner_radius_m: 4.0 * mm,
            },
            None,
            Linear {
                stiffness_n_per_m: 500.0 * n_per_mm,
            },
            true,
        ),
        "bell_pepper" => (
            Lobed {
                radius_m: 40.0 * mm,
                amplitude: 0.05,
                lobes: 4,
            },
            Some(40.0 * mm),
            Shell {
                stiffness_n_per_m: 10.0 * n_per_mm,
                buckling_force_n: 40.0,
                post_buckling_stiffness_n_per_m: 3.0 * n_per_mm,
            },
            false,
        ),
        "wool" => (
            Circle {
                radius_m: 35.0 * mm,
            },
            Some(35.0 * mm),
            Cellular {
                modulus_pa: 3e3,
                densification_strain: 0.7,
            },
            false,
        ),
        "stress_ball" => (
            Circle {
                radius_m: 32.0 * mm,
            },
            Some(32.0 * mm),
            Hertz {
                youngs_modulus_pa: 60e3,
                poisson_ratio: 0.45,
            },
            false,
        ),
        "sponge" => (
            RoundedRect {
                half_long_m: 40.0 * mm,
                half_short_m: 27.5 * mm,
                corner_radius_m: 3.0 * mm,
            },
            None,
            Cellular {
                modulus_pa: 30e3,
                densification_strain: 0.75,
            },
            true,
        ),
        "soda_can" => (
            Circle {
                radius_m: 33.0 * mm,
            },
            None,
            Shell {
                stiffness_n_per_m: 15.0 * n_per_mm,
                buckling_force_n: 25.0,
                post_buckling_stiffness_n_per_m: 2.0 * n_per_mm,
            },
            false,
        ),
        "apple" => (
            Lobed {
                radius_m: 37.5 * mm,
                amplitude: 0.02,
                lobes: 5,
            },
            Some(37.5 * mm),
            Hertz {
                youngs_modulus_pa: 2.5e6,
                poisson_ratio: 0.35,
            },
            false,
        ),
        _ => return None,
    };
    Some(SimObject {
        id: ObjectId {
            class: class.into(),
            instance: format!("{class}_nominal"),
        },
        shape,
        vertical_radius_m: vr,
        law,
        irregular,
    })
}

/// Relative standard deviation of the size of instances within a class (C: 5 %).
pub const INSTANCE_SIZE_REL_STD: f64 = 0.05;
/// Relative standard deviation of the stiffness of instances within a class (C: 15 %;
/// fruit firmness and foam density vary by this much between samples).
pub const INSTANCE_STIFFNESS_REL_STD: f64 = 0.15;

/// The paper's catalog: 10 classes × 10 physical instances (`apple_01` … `apple_10`), each
/// instance the nominal object scaled in size by `exp(N(0, 0.05))` and in stiffness by
/// `exp(N(0, 0.15))`, drawn from `seed` (same seed → same catalog).
///
/// Complexity: O(100).
///
/// ```
/// # use tactile_hw::strain_gripper::paper1_catalog;
/// let c = paper1_catalog(7);
/// assert_eq!(c.len(), 100);
/// assert_eq!(c[92].id.instance, "apple_03");
/// assert_eq!(c, paper1_catalog(7));
/// assert_ne!(c, paper1_catalog(8));
/// ```
pub fn paper1_catalog(seed: u64) -> Vec<SimObject> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = Normal::new(0.0, INSTANCE_SIZE_REL_STD).expect("valid std");
    let stiff = Normal::new(0.0, INSTANCE_STIFFNESS_REL_STD).expect("valid std");
    let mut out = Vec::with_capacity(100);
    for class in PAPER1_CLASSES {
        let nominal = nominal_object(class).expect("every paper-1 class has a nominal object");
        for t in 1..=10 {
            let s: f64 = size.sample(&mut rng);
            let k: f64 = stiff.sample(&mut rng);
            let (s, k) = (s.exp(), k.exp());
            out.push(SimObject {
                id: ObjectId {
                    class: class.into(),
                    instance: format!("{class}_{t:02}"),
                },
                shape: nominal.shape.scaled(s),
                vertical_radius_m: nominal.vertical_radius_m.map(|r| r * s),
                law: nominal.law.stiffened(k),
                irregular: nominal.irregular,
            });
        }
    }
    out
}

/// The four palpation angles of an object, radians: 0, π/4, π/2, 3π/4 (the pairs
/// 0°/180° … 135°/315° of §3.3) for round objects; for irregular ones four random angles
/// in `[0, π)` at least 15° apart (mod π), drawn from `rng` (§4.2: "taking care that none of
/// these points coincided").
///
/// ```
/// # use tactile_hw::strain_gripper::{nominal_object, palpation_angles};
/// # use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let a = palpation_angles(&nominal_object("apple").unwrap(), &mut rng);
/// assert!((a[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// let p = palpation_angles(&nominal_object("smartphone").unwrap(), &mut rng);
/// assert!(p.iter().all(|x| (0.0..std::f64::consts::PI).contains(x)));
/// ```
pub fn palpation_angles(object: &SimObject, rng: &mut impl Rng) -> [f64; 4] {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    if !object.irregular {
        return [0.0, FRAC_PI_4, FRAC_PI_2, 3.0 * FRAC_PI_4];
    }
    let min_sep = 15f64.to_radians();
    let mut out: Vec<f64> = Vec::with_capacity(4);
    while out.len() < 4 {
        let a = rng.random_range(0.0..PI);
        let clear = out.iter().all(|&b| {
            let d = (a - b).rem_euclid(PI);
            d.min(PI - d) >= min_sep
        });
        if clear {
            out.push(a);
        }
    }
    [out[0], out[1], out[2], out[3]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_class_has_a_nominal_object_under_10_cm() {
        for c in PAPER1_CLASSES {
            let o = nominal_object(c).unwrap();
            for k in 0..36 {
                let a = f64::from(k) * 5f64.to_radians();
                let w = o.shape.width_m(a);
                assert!(w > 0.005 && w < 0.100, "{c} width {w} at {a}");
                let r = o.shape.curvature_radius_m(a);
                assert!(r > 0.0 && r.is_finite());
            }
        }
    }

    #[test]
    fn non_round_shapes_vary_with_angle() {
        let phone = nominal_object("smartphone").unwrap();
        assert!((phone.shape.width_m(0.0) - 0.072).abs() < 1e-9);
        assert!((phone.shape.width_m(std::f64::consts::FRAC_PI_2) - 0.009).abs() < 1e-9);
        let mouse = nominal_object("mouse").unwrap();
        assert!(mouse.shape.width_m(0.0) > mouse.shape.width_m(1.5));
        // A circle's curvature radius is its radius.
        let can = nominal_object("soda_can").unwrap();
        assert!((can.shape.curvature_radius_m(0.3) - 0.033).abs() < 1e-9);
    }

    #[test]
    fn laws_are_monotone_and_zero_at_zero() {
        for c in PAPER1_CLASSES {
            let o = nominal_object(c).unwrap();
            let w = o.shape.width_m(0.0);
            let r = o.shape.curvature_radius_m(0.0);
            assert_eq!(
                o.law.deformation_m(0.0, 0.0, w, r, o.vertical_radius_m),
                0.0
            );
            let mut last = 0.0;
            for i in 1..50 {
                let f = f64::from(i) * 0.5;
                let d = o
                    .law
                    .deformation_m(f, f * 2000.0, w, r, o.vertical_radius_m);
                assert!(d >= last, "{c}: {d} < {last}");
                last = d;
            }
        }
    }

    #[test]
    fn catalog_varies_between_instances() {
        let c = paper1_catalog(3);
        let apples: Vec<_> = c.iter().filter(|o| o.id.class == "apple").collect();
        assert_eq!(apples.len(), 10);
        assert_ne!(apples[0].shape, apples[1].shape);
        assert_ne!(apples[0].law, apples[1].law);
    }

    #[test]
    fn irregular_angles_do_not_coincide() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let phone = nominal_object("smartphone").unwrap();
        for _ in 0..50 {
            let a = palpation_angles(&phone, &mut rng);
            for i in 0..4 {
                for j in 0..i {
                    let d = (a[i] - a[j]).rem_euclid(std::f64::consts::PI);
                    assert!(d.min(std::f64::consts::PI - d) >= 15f64.to_radians() - 1e-12);
                }
            }
        }
    }
}
