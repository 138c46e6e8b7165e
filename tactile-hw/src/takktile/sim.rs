//! Contact mechanics of a flat rubber fingertip on a rigid flat object.
//!
//! Model (paper 4's setup, physics from first principles):
//!
//! 1. The finger's rubber surface is flat, `pad_x_mm × pad_y_mm`, centred on the tap
//!    point, at height `z` above the table. A rigid object (wood ≫ rubber) of thickness
//!    `t` indents it by `δ = max(0, t - z)` wherever the footprint overlaps the object.
//! 2. The rubber layer of thickness `h` is compressed uniaxially there, so the contact
//!    pressure is `p_c = E δ / h` (E = rubber Young's modulus) inside the overlap and 0
//!    elsewhere — a Winkler-foundation approximation of a thin elastic layer.
//! 3. The pressure reaching a sensor port spreads through the rubber: taxel `i` reads the
//!    contact pressure convolved with a normalised Gaussian kernel centred on the taxel,
//!    `p_i = ∫ p_c(x, y) K_i(x, y) dA`, with `σ_x² = (h/2)² + w_x²/12` and
//!    `σ_y² = (h/2)² + w_y²/12` (the stress bulb under a surface load widens by about the
//!    depth, i.e. a half-width of h/2, convolved with the uniform sensitivity of a
//!    `w_x × w_y` package). A taxel partly over the object therefore reads a partial
//!    increase, and taxels near the footprint's rim read less under full contact because
//!    the kernel is cut off at the rim.
//!
//! Because `p_c` is linear in `δ`, `p_i = (E δ / h) C_i` with the *coverage* `C_i` (the
//! kernel mass over the part of the footprint that touches the object, `0 ≤ C_i < 1`),
//! which [`ContactModel::coverage`] integrates numerically on a square grid of
//! `cell_mm` cells.
//!
//! # Checked against paper 4's Table 1 (issue 13) — an open discrepancy
//!
//! Table 1 is the only measured profile that survived (Fig. 8's edge / surface / air
//! profiles are lost): along the 6 cm circle's row y = 80 mm, pixels 558 and 559 read every
//! taxel's air value, pixel 560 (3 mm further) reads +3…+6 on *all six* taxels — the same
//! as the interior pixels 561–563 — and pixel 564 is air again but for one taxel at +1. The
//! real fingertip therefore goes from no contact to interior-level readings on all six
//! taxels within one 3 mm step. This model does not: with the flat 16 × 16 mm footprint and
//! the local spread (σ ≈ 2.6 × 2.8 mm) a tap crossing a straight edge first rises 7.5 mm
//! before the edge, its six readings differ by up to 20× between the columns in between,
//! and the last column reaches the interior level 9 mm after the edge (≈ 16 mm in all;
//! test `edge_transition_is_wider_than_table1`). Under the paper's every-taxel rule the simulated
//! labelled region is then the object eroded by ≈ 3 mm per side, probably more than the
//! real fingertip's. Table 1 points to a much smaller contact region (a rounded tip) whose
//! load the rubber carries to all six ports together (a common-mode, nearly hydrostatic
//! share, as in a confined, nearly incompressible layer). That model is **not**
//! implemented: a rounded tip's small contact carries far less force, so re-calibrating the
//! gain to Table 1's 4-unit rise would make one Table 1 unit ≈ 0.1 kPa (close to the
//! MPL115A2's 0.064 kPa LSB), and with it the ±1 kPa barometric drift of
//! [`super::drift`] would dwarf the contact rise — a change of the whole reproduction
//! that needs its own issue.

use tactile_core::{Error, Result};

use super::objects::SimObject;
use super::spec::{N_TAXELS, TakkTileSpec};

/// Default integration cell, mm (0.25 mm² cells; 1024 cells over the 16 × 16 mm pad).
pub const DEFAULT_CELL_MM: f64 = 0.5;

/// Pre-computed kernel weights of the six taxels over the finger footprint.
#[derive(Debug, Clone)]
pub struct ContactModel {
    offsets_mm: Vec<[f64; 2]>,
    weights: Vec<[f64; N_TAXELS]>,
    nx: usize,
    half_pad_mm: [f64; 2],
    stiffness_kpa_per_mm: f64,
}

impl ContactModel {
    /// Build the model for `spec` with integration cells of `cell_mm`.
    ///
    /// Complexity: O(cells) = O(pad area / cell_mm²).
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad spec or a `cell_mm` that is not positive or gives
    /// fewer than 4 cells across the pad.
    pub fn new(spec: &TakkTileSpec, cell_mm: f64) -> Result<Self> {
        spec.check()?;
        if !(cell_mm > 0.0 && cell_mm.is_finite())
            || cell_mm * 4.0 > spec.pad_x_mm.min(spec.pad_y_mm)
        {
            return Err(Error::param(
                "cell_mm",
                cell_mm,
                "must be positive and at most a quarter of the pad size",
            ));
        }
        let nx = (spec.pad_x_mm / cell_mm).round() as usize;
        let ny = (spec.pad_y_mm / cell_mm).round() as usize;
        let (dx, dy) = (spec.pad_x_mm / nx as f64, spec.pad_y_mm / ny as f64);
        let half_h = spec.rubber_thickness_mm / 2.0;
        let sx2 = half_h * half_h + spec.taxel_x_mm * spec.taxel_x_mm / 12.0;
        let sy2 = half_h * half_h + spec.taxel_y_mm * spec.taxel_y_mm / 12.0;
        let norm = dx * dy / (std::f64::consts::TAU * (sx2 * sy2).sqrt());
        let taxels = spec.taxel_offsets_mm();
        let mut offsets_mm = Vec::with_capacity(nx * ny);
        let mut weights = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let x = -spec.pad_x_mm / 2.0 + (i as f64 + 0.5) * dx;
                let y = -spec.pad_y_mm / 2.0 + (j as f64 + 0.5) * dy;
                offsets_mm.push([x, y]);
                weights.push(std::array::from_fn(|t| {
                    let (ex, ey) = (x - taxels[t][0], y - taxels[t][1]);
                    norm * (-(ex * ex / sx2 + ey * ey / sy2) / 2.0).exp()
                }));
            }
        }
        Ok(Self {
            offsets_mm,
            weights,
            nx,
            half_pad_mm: [spec.pad_x_mm / 2.0, spec.pad_y_mm / 2.0],
            stiffness_kpa_per_mm: spec.rubber_modulus_kpa / spec.rubber_thickness_mm,
        })
    }

    /// The kernel mass of each taxel over the part of the footprint (finger centred at
    /// `(x_mm, y_mm)`) that lies over `object`; zeros without an object.
    ///
    /// ```
    /// use tactile_hw::takktile::{ContactModel, ObjectKind, SimObject, TakkTileSpec};
    /// let m = ContactModel::new(&TakkTileSpec::paper_units(), 0.5).unwrap();
    /// let sq = SimObject::placed(ObjectKind::Square, [50.0, 50.0], 0.0).unwrap();
    /// let full = m.coverage(Some(&sq), 50.0, 50.0);
    /// assert!(full.iter().all(|&c| c > 0.6 && c < 1.0));
    /// assert_eq!(m.coverage(Some(&sq), 90.0, 90.0), [0.0; 6]);
    /// // Finger centred on the square's right edge: the left column reads more.
    /// let edge = m.coverage(Some(&sq), 70.0, 50.0);
    /// assert!(edge[0] > edge[1] && edge[1] > edge[2]);
    /// ```
    ///
    /// Complexity: O(cell rows × object vertices + cells) when the footprint overlaps the
    /// object's bounding box, O(1) otherwise.
    pub fn coverage(&self, object: Option<&SimObject>, x_mm: f64, y_mm: f64) -> [f64; N_TAXELS] {
        let mut c = [0.0; N_TAXELS];
        let Some(obj) = object else { return c };
        let [x0, y0, x1, y1] = obj.bbox_mm();
        let [hx, hy] = self.half_pad_mm;
        if x_mm + hx < x0 || x_mm - hx > x1 || y_mm + hy < y0 || y_mm - hy > y1 {
            return c;
        }
        // Row by row: the outline's crossings of the row, then a sweep over its cells
        // (cells are row-major with x increasing), O(rows x vertices + cells).
        let mut xs = Vec::new();
        for (offs, ws) in self
            .offsets_mm
            .chunks(self.nx)
            .zip(self.weights.chunks(self.nx))
        {
            obj.row_crossings(y_mm + offs[0][1], &mut xs);
            if xs.is_empty() {
                continue;
            }
            let mut k = 0; // crossings at or left of the current cell
            for (o, w) in offs.iter().zip(ws) {
                let x = x_mm + o[0];
                while k < xs.len() && xs[k] <= x {
                    k += 1;
                }
                if (xs.len() - k) % 2 == 1 {
                    for t in 0..N_TAXELS {
                        c[t] += w[t];
                    }
                }
            }
        }
        c
    }

    /// The footprint's reach from the tap point: half of the pad's diagonal, mm. A tap
    /// farther than this from an object does not touch it.
    pub fn reach_mm(&self) -> f64 {
        self.half_pad_mm[0].hypot(self.half_pad_mm[1])
    }

    /// `E / h`, kPa of contact pressure per mm of indentation.
    pub fn stiffness_kpa_per_mm(&self) -> f64 {
        self.stiffness_kpa_per_mm
    }

    /// The gauge pressure reaching each taxel for a coverage and an indentation.
    pub fn pressure_kpa(&self, coverage: &[f64; N_TAXELS], indentation_mm: f64) -> [f64; N_TAXELS] {
        let p = self.stiffness_kpa_per_mm * indentation_mm.max(0.0);
        coverage.map(|c| p * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::takktile::objects::ObjectKind;

    fn model() -> ContactModel {
        ContactModel::new(&TakkTileSpec::paper_units(), DEFAULT_CELL_MM).unwrap()
    }

    #[test]
    fn rejects_bad_cell() {
        let s = TakkTileSpec::paper_units();
        assert!(ContactModel::new(&s, 0.0).is_err());
        assert!(ContactModel::new(&s, f64::NAN).is_err());
        assert!(ContactModel::new(&s, 5.0).is_err());
    }

    #[test]
    fn no_object_and_far_object_give_zero() {
        let m = model();
        assert_eq!(m.coverage(None, 0.0, 0.0), [0.0; 6]);
        let c = SimObject::placed(ObjectKind::Circle, [50.0, 50.0], 0.0).unwrap();
        // Circle edge at x = 80; footprint half-width 8 mm.
        assert_eq!(m.coverage(Some(&c), 88.1, 50.0), [0.0; 6]);
        assert!(m.coverage(Some(&c), 87.0, 50.0)[2] > 0.0);
    }

    #[test]
    fn full_contact_coverage_is_symmetric_and_below_one() {
        let m = model();
        let big = SimObject::polygon(
            "plate",
            &[[-50.0, -50.0], [50.0, -50.0], [50.0, 50.0], [-50.0, 50.0]],
            5.0,
            [0.0, 0.0],
            0.0,
        )
        .unwrap();
        let c = m.coverage(Some(&big), 0.0, 0.0);
        // Mirror symmetry of the layout: corners equal, middles equal.
        for (a, b) in [(0, 2), (0, 3), (0, 5), (1, 4)] {
            assert!((c[a] - c[b]).abs() < 1e-12);
        }
        assert!(c[1] > c[0]);
        assert!(c.iter().all(|&v| v > 0.5 && v < 1.0));
        // A flat plate indented 0.2 mm: p = 734 * 0.2 / 4.8 = 30.58 kPa times coverage.
        let p = m.pressure_kpa(&c, 0.2);
        assert!((p[1] / c[1] - 30.583_333).abs() < 1e-4);
        assert_eq!(m.pressure_kpa(&c, -1.0), [0.0; 6]);
    }

    #[test]
    fn row_sweep_equals_point_tests() {
        let m = model();
        let c = SimObject::placed(ObjectKind::Circle, [40.0, 40.0], 0.2).unwrap();
        for (x, y) in [(40.0, 40.0), (68.0, 45.0), (25.0, 14.0), (47.3, 70.1)] {
            let mut direct = [0.0; 6];
            for (o, w) in m.offsets_mm.iter().zip(&m.weights) {
                if c.contains(x + o[0], y + o[1]) {
                    for t in 0..6 {
                        direct[t] += w[t];
                    }
                }
            }
            assert_eq!(m.coverage(Some(&c), x, y), direct);
        }
    }

    #[test]
    fn edge_transition_is_wider_than_table1() {
        // A plate whose left edge is at x = 50 (see the module docs' Table 1 check).
        let m = model();
        let plate = SimObject::polygon(
            "plate",
            &[
                [50.0, -100.0],
                [300.0, -100.0],
                [300.0, 200.0],
                [50.0, 200.0],
            ],
            5.0,
            [0.0, 0.0],
            0.0,
        )
        .unwrap();
        let interior = m.coverage(Some(&plate), 150.0, 50.0);
        let at = |dx: f64| m.coverage(Some(&plate), 50.0 + dx, 50.0);
        assert_eq!(at(-9.0), [0.0; 6]);
        assert!(at(-7.5).iter().any(|&c| c > 0.0));
        // on the edge the columns differ by more than 20x
        let e = at(0.0);
        assert!(e[2] > 20.0 * e[0], "{e:?}");
        // one 3 mm step inside, the far column is still below a third of its interior level
        assert!(at(3.0)[0] < interior[0] / 3.0);
        for (c, i) in at(9.0).iter().zip(interior) {
            assert!(*c > 0.99 * i);
        }
    }

    #[test]
    fn coverage_integrates_the_kernel_like_a_finer_grid() {
        // Convergence: 0.5 mm cells agree with 0.25 mm cells to 1 % at a half-covered pad.
        let s = TakkTileSpec::paper_units();
        let coarse = ContactModel::new(&s, 0.5).unwrap();
        let fine = ContactModel::new(&s, 0.25).unwrap();
        let sq = SimObject::placed(ObjectKind::Square, [50.0, 50.0], 0.3).unwrap();
        let (a, b) = (
            coarse.coverage(Some(&sq), 68.0, 55.0),
            fine.coverage(Some(&sq), 68.0, 55.0),
        );
        for t in 0..6 {
            assert!((a[t] - b[t]).abs() < 0.01, "{a:?} vs {b:?}");
        }
    }
}
