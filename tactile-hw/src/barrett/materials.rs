//! The thesis's two object sets: the twenty polyurethane foams of Table 2.6 and the nine
//! objects of Table 2.5, with what the thesis found out about them.
//!
//! | fact | model | source |
//! |---|---|---|
//! | foams | type, dimensions (mm), density (kg/m³), CV40 (kPa) as labelled | T Table 2.6, R `foams` |
//! | datasheet tolerance | a physical sample's CV40 and density lie within ±15 % of the true nominal, uniformly ([`FoamSample::draw`], seeded) | R `foam_reference_tolerance`; the uniform law C |
//! | mislabels | N4072 behaves like ≈ 4.0 kPa (labelled 7.2); T1820 stiffer than its 2.0 kPa label (C: 3.0 kPa); RP50080 like RP2865 (6.5 kPa, labelled 8.0); their labels are kept as the datasets' ground truth | T §4.4 (Figure 4.17, Stoudek's measurements), R |
//! | memory foams | V and GV types recover slowly after a squeeze: residual strain `r₀ ε e^{−t/τ}` with `r₀` 0.5, `τ` 20 s; other foams `r₀` 0.02, `τ` 0.5 s | T §2.3 ("return to their original dimensions very slowly"); numbers C |
//! | objects | label, description, dimensions (mm); the blue cube is the blue die's material, the yellow cube the yellow sponge's; the YCB prism has three holes (the only non-homogeneous one) | T §2.3, Table 2.5 |
//! | object materials | every Table 2.5 object is soft (T §2.3: "I am going to focus on soft objects"); the thesis gives no material data, so each gets an argued [`ObjectMaterial`] through the foams' compression law: PU sponge (yellow sponge, yellow cube) CV40 2.5 kPa, 22 kg/m³ (a car-wash sponge, like the softest T/RP foams); blue die foam (blue die, blue cube) 5.0 kPa, 30 kg/m³; white die 4.0 kPa, 28 kg/m³; pink die 3.0 kPa, 25 kg/m³; dark blue die 6.0 kPa, 35 kg/m³; Kinova cube a slow-recovering foam 3.5 kPa, 45 kg/m³; the YCB foam brick (YCB object 061, 50 × 75 × 50 mm, 28 g) 150 kg/m³ from that mass, 6.0 kPa, its holes ignored | C (chosen before any result was looked at; only the shared materials and the YCB mass come from T / the YCB set) |
//! | lateral fit | the lateral configuration needs the smallest dimension ≤ 70 mm (the blue die 90 and the pink die 75 fall out) | T §2.2, §4.6, Table 2.5 footnote; R `objects_not_graspable_lateral` |
//!
//! | compression law | `σ(ε, ε̇) = CV40 · h(ε)/h(0.4) · (1 + c ln(ε̇/ε̇₀))` on loading, `(1 − η)` of it on unloading; `h(ε) = (1 − e^{−ε/0.05}) / (1 − ε/ε_D)` (elastic rise, plateau, densification) | shape: Gibson & Ashby, *Cellular Solids* (plateau + densification); `σ(0.4) = CV40` by CV40's definition (ISO 3386, T §2.3, §4.5) |
//! | densification | `ε_D = 1 − 1.4 ρ/ρ_s`, `ρ_s` = 1200 kg/m³ (solid PU), clamped to 0.5 … 0.95 | Gibson & Ashby; the clamp C (the rebonded RP27045 … RP50080 are chip foams, outside the law) |
//! | rate, hysteresis | `c` 0.05 (0.15 memory foams) per e-fold of strain rate, `ε̇₀` 0.01 /s; `η` 0.15 (0.35 memory foams) | C: flexible PU is mildly rate-sensitive, viscoelastic (memory) foam strongly |
//!
//! Stiffness and density act only through [`Foam::stress_kpa`] and [`Foam::residual_strain`]
//! (through [`super::sim::BarrettSim`]'s contact model); nothing here is read by a sensor
//! model.
//!
//! ```
//! use tactile_hw::barrett::materials::{foams, objects};
//! let f = foams();
//! assert_eq!(f.len(), 20);
//! let n = f.iter().find(|f| f.name == "N4072").unwrap();
//! assert_eq!((n.cv40_label_kpa, n.cv40_true_kpa), (7.2, 4.0));
//! let lateral: Vec<_> = objects().into_iter().filter(|o| !o.fits_lateral()).map(|o| o.label).collect();
//! assert_eq!(lateral, ["bbdie", "mpdie"]);
//! ```

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tactile_core::{Error, Result};

/// One foam type of Table 2.6.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Foam {
    /// Type name, e.g. `"GV5030"`.
    pub name: &'static str,
    /// Dimensions, mm.
    pub dimensions_mm: [f64; 3],
    /// Density as labelled, kg/m³.
    pub density_label_kg_m3: f64,
    /// CV40 as labelled (the datasets' ground truth), kPa.
    pub cv40_label_kpa: f64,
    /// CV40 the material really has (differs from the label for the three mislabels), kPa.
    pub cv40_true_kpa: f64,
    /// A V / GV memory foam (slow recovery).
    pub memory: bool,
}

impl Foam {
    /// Whether the label is known to be wrong.
    pub fn mislabelled(&self) -> bool {
        self.cv40_label_kpa != self.cv40_true_kpa
    }

    /// Densification strain `ε_D` from the density (module table).
    pub fn densification_strain(density_kg_m3: f64) -> f64 {
        (1.0 - 1.4 * density_kg_m3 / 1200.0).clamp(0.5, 0.95)
    }

    /// Compressive stress of a sample with `cv40_kpa` and `density_kg_m3` at `strain`
    /// (0 … 1), strain rate `strain_rate_per_s` (> 0 loading, < 0 unloading, 0 at rest),
    /// kPa (module table). At and beyond `ε_D` it returns the stress at 0.99 ε_D.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN input.
    pub fn stress_kpa(
        &self,
        cv40_kpa: f64,
        density_kg_m3: f64,
        strain: f64,
        strain_rate_per_s: f64,
    ) -> Result<f64> {
        for (col, v) in [cv40_kpa, density_kg_m3, strain, strain_rate_per_s]
            .into_iter()
            .enumerate()
        {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what: format!("stress of foam {} (cv40, density, strain, rate)", self.name),
                    row: 0,
                    col,
                    value: v,
                });
            }
        }
        let eps_d = Self::densification_strain(density_kg_m3);
        let h = |e: f64| (1.0 - (-e / 0.05).exp()) / (1.0 - e / eps_d);
        let e = strain.clamp(0.0, 0.99 * eps_d);
        let (c, eta) = if self.memory {
            (0.15, 0.35)
        } else {
            (0.05, 0.15)
        };
        let rate = strain_rate_per_s.abs().max(0.01);
        let rate_factor = 1.0 + c * (rate / 0.01).ln();
        let hyst = if strain_rate_per_s < 0.0 {
            1.0 - eta
        } else {
            1.0
        };
        Ok(cv40_kpa * h(e) / h(0.4f64.min(0.99 * eps_d)) * rate_factor * hyst)
    }

    /// Residual compression strain `rest_s` seconds after a squeeze that reached
    /// `peak_strain` (module table).
    pub fn residual_strain(&self, peak_strain: f64, rest_s: f64) -> f64 {
        let (r0, tau) = if self.memory {
            (0.5, 20.0)
        } else {
            (0.02, 0.5)
        };
        r0 * peak_strain.clamp(0.0, 1.0) * (-rest_s.max(0.0) / tau).exp()
    }
}

/// Table 2.6 (in the thesis's order) with the three known mislabels.
pub fn foams() -> Vec<Foam> {
    const T: [(&str, [f64; 3], f64, f64); 20] = [
        ("V4515", [118.0, 120.0, 40.0], 45.0, 1.5),
        ("V5015", [119.0, 120.0, 42.0], 50.0, 1.5),
        ("GV5030", [118.0, 119.0, 40.0], 50.0, 3.0),
        ("GV5040", [118.0, 118.0, 39.0], 50.0, 4.0),
        ("N4072", [118.0, 117.0, 37.0], 40.0, 7.2),
        ("NF2140", [105.0, 100.0, 50.0], 21.0, 4.0),
        ("T1820", [125.0, 125.0, 50.0], 18.0, 2.0),
        ("T2030", [125.0, 120.0, 40.0], 20.0, 3.0),
        ("T3240", [123.0, 123.0, 50.0], 32.0, 4.0),
        ("T2545", [125.0, 125.0, 50.0], 25.0, 4.5),
        ("RL3529", [119.0, 118.0, 40.0], 35.0, 2.9),
        ("RL4040", [117.0, 120.0, 40.0], 40.0, 4.0),
        ("RL5045", [118.0, 118.0, 39.0], 50.0, 4.5),
        ("RP1725", [118.0, 120.0, 41.0], 17.0, 2.5),
        ("RP2440", [118.0, 120.0, 38.0], 24.0, 4.0),
        ("RP27045", [117.0, 119.0, 39.0], 270.0, 4.5),
        ("RP30048", [123.0, 121.0, 39.0], 300.0, 4.8),
        ("RP3555", [117.0, 119.0, 39.0], 35.0, 5.5),
        ("RP2865", [118.0, 118.0, 38.0], 28.0, 6.5),
        ("RP50080", [121.0, 118.0, 39.0], 500.0, 8.0),
    ];
    T.iter()
        .map(|&(name, dimensions_mm, rho, cv40)| Foam {
            name,
            dimensions_mm,
            density_label_kg_m3: rho,
            cv40_label_kpa: cv40,
            cv40_true_kpa: match name {
                "N4072" => 4.0,
                "T1820" => 3.0,
                "RP50080" => 6.5,
                _ => cv40,
            },
            memory: name.starts_with('V') || name.starts_with("GV"),
        })
        .collect()
}

/// One physical foam sample: its true properties within the datasheet tolerance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FoamSample {
    /// The type.
    pub foam: Foam,
    /// This sample's CV40, kPa.
    pub cv40_kpa: f64,
    /// This sample's density, kg/m³.
    pub density_kg_m3: f64,
}

impl FoamSample {
    /// Draw a sample of `foam` with `tolerance` (0.15 = ±15 %), seeded.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a tolerance outside 0 … 1.
    pub fn draw(foam: &Foam, tolerance: f64, seed: u64) -> Result<Self> {
        if !(0.0..1.0).contains(&tolerance) {
            return Err(Error::param(
                "tolerance",
                tolerance,
                "a fraction in 0 ..< 1",
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut factor = || 1.0 + tolerance * (2.0 * rng.random::<f64>() - 1.0);
        Ok(Self {
            cv40_kpa: foam.cv40_true_kpa * factor(),
            density_kg_m3: foam.density_label_kg_m3 * factor(),
            foam: foam.clone(),
        })
    }
}

/// One object of Table 2.5.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BarrettObject {
    /// Label of the datasets, e.g. `"kinova"`.
    pub label: &'static str,
    /// Description in the thesis.
    pub description: &'static str,
    /// Dimensions, mm.
    pub dimensions_mm: [f64; 3],
    /// Label of the object made of the same material, if any.
    pub same_material_as: Option<&'static str>,
    /// Through holes (the YCB prism's three).
    pub holes: u8,
    /// What it is made of (module table: argued, Table 2.5 gives no material data).
    pub material: ObjectMaterial,
}

/// The material of a Table 2.5 object: the thesis gives none, so these are argued choices
/// (module table), acting through the same compression law as the foams.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ObjectMaterial {
    /// Short name, e.g. `"PU sponge"`.
    pub name: &'static str,
    /// Compression stress at 40 %, kPa.
    pub cv40_kpa: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Slow (memory-foam) recovery.
    pub memory: bool,
}

impl ObjectMaterial {
    /// The material as a [`Foam`] for the compression law (label = truth: no datasheet).
    pub fn as_foam(&self, label: &'static str, dimensions_mm: [f64; 3]) -> Foam {
        Foam {
            name: label,
            dimensions_mm,
            density_label_kg_m3: self.density_kg_m3,
            cv40_label_kpa: self.cv40_kpa,
            cv40_true_kpa: self.cv40_kpa,
            memory: self.memory,
        }
    }
}

/// Open-cell polyurethane sponge (the yellow sponge and the cube cut from it).
pub const PU_SPONGE: ObjectMaterial = ObjectMaterial {
    name: "PU sponge",
    cv40_kpa: 2.5,
    density_kg_m3: 22.0,
    memory: false,
};
/// The blue foam die and the cube cut from it.
pub const BLUE_DIE_FOAM: ObjectMaterial = ObjectMaterial {
    name: "blue die foam",
    cv40_kpa: 5.0,
    density_kg_m3: 30.0,
    memory: false,
};

impl BarrettObject {
    /// Largest smallest-dimension that still fits under the lateral fingers, mm (T §4.6).
    pub const LATERAL_MAX_MM: f64 = 70.0;

    /// Whether the lateral configuration can squeeze it.
    pub fn fits_lateral(&self) -> bool {
        self.dimensions_mm
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            <= Self::LATERAL_MAX_MM
    }
}

/// Table 2.5.
pub fn objects() -> Vec<BarrettObject> {
    let o = |label, description, d: f64, same, material| BarrettObject {
        label,
        description,
        dimensions_mm: [d; 3],
        same_material_as: same,
        holes: 0,
        material,
    };
    let foam = |name, cv40_kpa, density_kg_m3, memory| ObjectMaterial {
        name,
        cv40_kpa,
        density_kg_m3,
        memory,
    };
    vec![
        o(
            "kinova",
            "Kinova cube",
            56.0,
            None,
            foam("Kinova cube foam", 3.5, 45.0, true),
        ),
        o("bdielcube", "Blue cube", 56.0, Some("bbdie"), BLUE_DIE_FOAM),
        o(
            "yspongecube",
            "Yellow cube",
            56.0,
            Some("yellowsponge"),
            PU_SPONGE,
        ),
        o("bbdie", "Blue die", 90.0, Some("bdielcube"), BLUE_DIE_FOAM),
        o(
            "germandie",
            "White die",
            59.0,
            None,
            foam("white die foam", 4.0, 28.0, false),
        ),
        o(
            "mpdie",
            "Pink die",
            75.0,
            None,
            foam("pink die foam", 3.0, 25.0, false),
        ),
        o(
            "sbdie",
            "Darkblue die",
            43.0,
            None,
            foam("dark blue die foam", 6.0, 35.0, false),
        ),
        BarrettObject {
            label: "ycb",
            description: "YCB object (prism with three holes)",
            dimensions_mm: [75.0, 50.0, 50.0],
            same_material_as: None,
            holes: 3,
            material: foam("YCB foam brick", 6.0, 150.0, false),
        },
        BarrettObject {
            label: "yellowsponge",
            description: "Yellow sponge",
            dimensions_mm: [195.0, 135.0, 65.0],
            same_material_as: Some("yspongecube"),
            holes: 0,
            material: PU_SPONGE,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2_6_and_the_mislabels() {
        let f = foams();
        let mis: Vec<_> = f
            .iter()
            .filter(|f| f.mislabelled())
            .map(|f| f.name)
            .collect();
        assert_eq!(mis, ["N4072", "T1820", "RP50080"]);
        let mem: Vec<_> = f.iter().filter(|f| f.memory).map(|f| f.name).collect();
        assert_eq!(mem, ["V4515", "V5015", "GV5030", "GV5040"]);
        let rp = f.iter().find(|f| f.name == "RP50080").unwrap();
        assert_eq!(
            (rp.density_label_kg_m3, rp.dimensions_mm),
            (500.0, [121.0, 118.0, 39.0])
        );
    }

    #[test]
    fn samples_stay_within_tolerance_and_are_seeded() {
        let f = &foams()[2];
        for seed in 0..200 {
            let s = FoamSample::draw(f, 0.15, seed).unwrap();
            assert!((s.cv40_kpa / 3.0 - 1.0).abs() <= 0.15 + 1e-12);
            assert!((s.density_kg_m3 / 50.0 - 1.0).abs() <= 0.15 + 1e-12);
        }
        assert_eq!(
            FoamSample::draw(f, 0.15, 3).unwrap(),
            FoamSample::draw(f, 0.15, 3).unwrap()
        );
        assert!(FoamSample::draw(f, 1.5, 3).is_err());
        assert!(FoamSample::draw(f, f64::NAN, 3).is_err());
    }

    #[test]
    fn memory_foams_recover_slowly() {
        let f = foams();
        let gv = f.iter().find(|f| f.name == "GV5030").unwrap();
        let rl = f.iter().find(|f| f.name == "RL4040").unwrap();
        // 10 s after a 50 % squeeze: 0.5 × 0.5 × e^{−0.5} = 0.152; RL: 0.02 × 0.5 × e^{−20} ≈ 0
        assert!((gv.residual_strain(0.5, 10.0) - 0.25 * (-0.5f64).exp()).abs() < 1e-12);
        assert!(rl.residual_strain(0.5, 10.0) < 1e-9);
    }

    #[test]
    fn stress_law_meets_cv40_and_orders_by_rate_density_and_direction() {
        let f = foams();
        let gv = f.iter().find(|f| f.name == "GV5030").unwrap();
        let rl = f.iter().find(|f| f.name == "RL4040").unwrap();
        // at 40 % and the reference rate the law gives CV40 by definition
        assert!((rl.stress_kpa(4.0, 40.0, 0.4, 0.01).unwrap() - 4.0).abs() < 1e-12);
        let slow = gv.stress_kpa(3.0, 50.0, 0.3, 0.05).unwrap();
        let fast = gv.stress_kpa(3.0, 50.0, 0.3, 0.2).unwrap();
        let back = gv.stress_kpa(3.0, 50.0, 0.3, -0.05).unwrap();
        // memory foam: ln(4) × 0.15 = 20.8 % stiffer at 4× the rate; 35 % less on unloading
        assert!((fast / slow - (1.0 + 0.15 * 20f64.ln()) / (1.0 + 0.15 * 5f64.ln())).abs() < 1e-12);
        assert!((back / slow - 0.65).abs() < 1e-12);
        // monotonic in strain; densification makes 70 % far stiffer than 40 %
        let mut last = 0.0;
        for i in 0..=90 {
            let s = rl.stress_kpa(4.0, 40.0, i as f64 / 100.0, 0.01).unwrap();
            assert!(s >= last);
            last = s;
        }
        assert!(rl.stress_kpa(4.0, 40.0, 0.7, 0.01).unwrap() > 2.0 * 4.0);
        // denser foam densifies earlier
        assert!(Foam::densification_strain(300.0) < Foam::densification_strain(20.0));
        assert!(rl.stress_kpa(4.0, f64::NAN, 0.4, 0.01).is_err());
    }

    #[test]
    fn table_2_5() {
        let o = objects();
        assert_eq!(o.len(), 9);
        assert_eq!(o.iter().filter(|o| o.holes > 0).count(), 1);
        for x in &o {
            assert!(x.material.cv40_kpa > 0.0 && x.material.density_kg_m3 > 0.0);
            if let Some(m) = x.same_material_as {
                let y = o.iter().find(|y| y.label == m).unwrap();
                assert_eq!(y.same_material_as, Some(x.label));
                // the cubes were cut from the same material (T §2.3)
                assert_eq!(y.material, x.material);
            }
        }
    }
}
