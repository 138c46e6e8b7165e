//! Paper 4's shape estimation (section 3, Fig. 9): outer frame → Douglas–Peucker
//! significant points → up to 5 major points → sharp-edge decision → edge count → shape.

use ndarray::Array2;
use serde::{Deserialize, Serialize};
use tactile_core::{Error, ParamGuard, RasterScan};

use crate::outline::{mean_pitch, outer_frame};
use crate::simplify::{douglas_peucker_closed, paper_epsilon};
use crate::{FeatureError, Result};

/// The shape classes of paper 4 (0 sharp edges = circle).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShapeClass {
    /// No sharp edge.
    Circle,
    /// Three sharp edges.
    Triangle,
    /// Four sharp edges (any quadrilateral; paper 4's object is a square).
    Square,
    /// Five sharp edges.
    Pentagon,
    /// Any other count of sharp edges (1, 2, or more than 5 when
    /// [`ShapeParams::max_significant`] is raised above 5).
    Other(usize),
}

impl ShapeClass {
    /// The class of a sharp-edge count.
    ///
    /// ```
    /// use tactile_features::ShapeClass;
    /// assert_eq!(ShapeClass::from_sharp_edges(0), ShapeClass::Circle);
    /// assert_eq!(ShapeClass::from_sharp_edges(5), ShapeClass::Pentagon);
    /// assert_eq!(ShapeClass::from_sharp_edges(2), ShapeClass::Other(2));
    /// ```
    pub fn from_sharp_edges(n: usize) -> Self {
        match n {
            0 => ShapeClass::Circle,
            3 => ShapeClass::Triangle,
            4 => ShapeClass::Square,
            5 => ShapeClass::Pentagon,
            n => ShapeClass::Other(n),
        }
    }
}

/// Unchecked parameters of the shape estimator.
///
/// The sharp-edge decision (the paper only says it compares "the pressure reading values of
/// the taxels at that specified point (pixel) with its near points") is this rule: around a
/// significant point take the disc of radius R = max(`neighbourhood` × r_eq, 1.5 × the
/// larger pixel pitch), r_eq = √(object area / π). Its *fill* is the mean contact
/// occupancy of the pixels in the disc, where a pixel's occupancy is its mean taxel reading
/// above the air baseline divided by the object's median contrast, clipped to [0, 1]. On a
/// smooth boundary (a circle) the disc is about half full (≈ 0.45–0.5); at a corner of
/// interior angle α it is about α / 360° full (square 0.25, pentagon 0.30, plus a bias
/// because the frame pixels lie just inside the object). The point is a *sharp edge* when
/// its fill is at most `fill_max` and the simplified outline turns by at least
/// `min_turn_deg` there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShapeParams {
    /// T of paper 4's ε = T/100 × outline length (paper: T ∈ {3, 5, 10, 20, 30}). See the
    /// crate README for why the default is 3 and not the paper's 20.
    pub t_percent: f64,
    /// How many significant points (lowest fill first, merged within R) are examined
    /// (paper: 5).
    pub max_significant: usize,
    /// Disc radius of the fill measure, as a fraction of the object's equivalent radius.
    pub neighbourhood: f64,
    /// Largest fill of a sharp edge, in (0, 1).
    pub fill_max: f64,
    /// Smallest turning angle of the simplified outline at a sharp edge, degrees [0, 180).
    pub min_turn_deg: f64,
}

impl Default for ShapeParams {
    fn default() -> Self {
        Self {
            t_percent: 3.0,
            max_significant: 5,
            neighbourhood: 0.4,
            fill_max: 0.40,
            min_turn_deg: 30.0,
        }
    }
}

impl ParamGuard for ShapeParams {
    type Checked = ShapeEstimator;

    fn check(self) -> tactile_core::Result<ShapeEstimator> {
        if !(self.t_percent.is_finite() && self.t_percent >= 0.0) {
            return Err(Error::param(
                "t_percent",
                self.t_percent,
                "must be finite and >= 0 (paper 4 tried 3, 5, 10, 20, 30)",
            ));
        }
        if self.max_significant == 0 {
            return Err(Error::param("max_significant", 0, "must be at least 1"));
        }
        if !(self.neighbourhood.is_finite() && self.neighbourhood > 0.0) {
            return Err(Error::param(
                "neighbourhood",
                self.neighbourhood,
                "must be finite and > 0",
            ));
        }
        if !(self.fill_max > 0.0 && self.fill_max < 1.0) {
            return Err(Error::param("fill_max", self.fill_max, "must be in (0, 1)"));
        }
        if !(self.min_turn_deg >= 0.0 && self.min_turn_deg < 180.0) {
            return Err(Error::param(
                "min_turn_deg",
                self.min_turn_deg,
                "must be in [0, 180)",
            ));
        }
        Ok(ShapeEstimator { params: self })
    }
}

/// The result of [`estimate_shape`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeEstimate {
    /// The outer frame, `[x_mm, y_mm]` ordered by angle around the centre.
    pub outline: Vec<[f64; 2]>,
    /// Indices into `outline` kept by the closed-ring Douglas–Peucker (the paper's
    /// significant points, Fig. 9 B).
    pub simplified: Vec<usize>,
    /// The tolerance used, mm.
    pub epsilon_mm: f64,
    /// Fill of the disc around each simplified vertex (see [`ShapeParams`]).
    pub fill: Vec<f64>,
    /// Turning angle of the simplified outline at each simplified vertex, degrees.
    pub turn_deg: Vec<f64>,
    /// The major points examined (Fig. 9 C), in outline order.
    pub significant: Vec<[f64; 2]>,
    /// Whether each point of `significant` is a sharp edge.
    pub sharp: Vec<bool>,
    /// Number of sharp edges.
    pub sharp_edges: usize,
    /// The estimated shape.
    pub shape: ShapeClass,
    /// True when the fill used the taxel readings; false when the scan showed no contrast
    /// between object and air and the binary mask was used instead.
    pub used_taxels: bool,
}

/// A checked shape estimator (from [`ShapeParams::check`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeEstimator {
    params: ShapeParams,
}

impl ShapeEstimator {
    /// The parameters.
    pub fn params(&self) -> &ShapeParams {
        &self.params
    }

    /// Estimate the shape of the object in `mask` (see [`estimate_shape`]).
    ///
    /// # Errors
    /// As [`estimate_shape`].
    pub fn estimate(&self, mask: &Array2<bool>, scan: &RasterScan) -> Result<ShapeEstimate> {
        let p = &self.params;
        scan.validate()?;
        if mask.dim() != (scan.rows(), scan.cols()) {
            return Err(Error::shape(
                "mask vs scan grid (rows, cols)",
                format!("{:?}", (scan.rows(), scan.cols())),
                format!("{:?}", mask.dim()),
            )
            .into());
        }
        if scan.n_taxels() == 0 {
            return Err(Error::Empty {
                what: "taxels of the scan".into(),
            }
            .into());
        }
        let frame = outer_frame(mask, &scan.x_mm, &scan.y_mm)?;
        let outline = frame.points_mm.clone();
        if outline.len() < 3 {
            return Err(FeatureError::ObjectTooSmall {
                points: outline.len(),
                min: 3,
            });
        }
        let epsilon_mm = paper_epsilon(&outline, p.t_percent);
        let simplified = douglas_peucker_closed(&outline, epsilon_mm);

        let (occ, used_taxels) = occupancy(mask, scan);
        let (px, py) = (mean_pitch(&scan.x_mm), mean_pitch(&scan.y_mm));
        let r_eq = (frame.region_pixels as f64 * px * py / std::f64::consts::PI).sqrt();
        let radius = (p.neighbourhood * r_eq).max(1.5 * px.max(py));
        let fill: Vec<f64> = simplified
            .iter()
            .map(|&i| disc_fill(&occ, scan, frame.pixels[i], radius))
            .collect();
        let m = simplified.len();
        let turn_deg: Vec<f64> = (0..m)
            .map(|k| {
                if m < 3 {
                    return 180.0;
                }
                let a = outline[simplified[(k + m - 1) % m]];
                let b = outline[simplified[k]];
                let c = outline[simplified[(k + 1) % m]];
                let u = [b[0] - a[0], b[1] - a[1]];
                let w = [c[0] - b[0], c[1] - b[1]];
                let cross = u[0] * w[1] - u[1] * w[0];
                let dot = u[0] * w[0] + u[1] * w[1];
                cross.abs().atan2(dot).to_degrees()
            })
            .collect();

        // lowest fill first, merging points closer than the disc radius
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| fill[a].total_cmp(&fill[b]).then(a.cmp(&b)));
        let mut chosen: Vec<usize> = Vec::new();
        for k in order {
            if chosen.len() == p.max_significant {
                break;
            }
            let q = outline[simplified[k]];
            let near = chosen.iter().any(|&j| {
                let o = outline[simplified[j]];
                ((q[0] - o[0]).powi(2) + (q[1] - o[1]).powi(2)).sqrt() <= radius
            });
            if !near {
                chosen.push(k);
            }
        }
        chosen.sort_unstable();
        let significant = chosen.iter().map(|&k| outline[simplified[k]]).collect();
        let sharp: Vec<bool> = chosen
            .iter()
            .map(|&k| fill[k] <= p.fill_max && turn_deg[k] >= p.min_turn_deg)
            .collect();
        let sharp_edges = sharp.iter().filter(|&&s| s).count();
        Ok(ShapeEstimate {
            outline,
            simplified,
            epsilon_mm,
            fill,
            turn_deg,
            significant,
            sharp,
            sharp_edges,
            shape: ShapeClass::from_sharp_edges(sharp_edges),
            used_taxels,
        })
    }
}

/// Per-pixel contact occupancy in [0, 1] from the taxel readings (see [`ShapeParams`]);
/// falls back to the binary mask when the object shows no contrast over the air.
fn occupancy(mask: &Array2<bool>, scan: &RasterScan) -> (Array2<f64>, bool) {
    let (rows, cols, nt) = scan.taxels.dim();
    let median = |mut v: Vec<f64>| -> Option<f64> {
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        Some(if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        })
    };
    let baseline: Vec<f64> = (0..nt)
        .map(|t| {
            let air: Vec<f64> = mask
                .indexed_iter()
                .filter(|(_, m)| !**m)
                .map(|((r, c), _)| scan.taxels[[r, c, t]])
                .collect();
            median(air).unwrap_or_else(|| {
                scan.taxels
                    .index_axis(ndarray::Axis(2), t)
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min)
            })
        })
        .collect();
    let contrast = Array2::from_shape_fn((rows, cols), |(r, c)| {
        (0..nt)
            .map(|t| scan.taxels[[r, c, t]] - baseline[t])
            .sum::<f64>()
            / nt as f64
    });
    let object = median(
        mask.indexed_iter()
            .filter(|(_, m)| **m)
            .map(|(rc, _)| contrast[rc])
            .collect(),
    )
    .unwrap_or(0.0);
    if object.is_finite() && object > 1e-12 {
        (contrast.mapv(|v| (v / object).clamp(0.0, 1.0)), true)
    } else {
        (mask.mapv(|m| if m { 1.0 } else { 0.0 }), false)
    }
}

/// Mean occupancy of the pixels whose centres lie within `radius` mm of pixel `at`.
fn disc_fill(occ: &Array2<f64>, scan: &RasterScan, at: (usize, usize), radius: f64) -> f64 {
    let (r0, c0) = at;
    let (x0, y0) = (scan.x_mm[c0], scan.y_mm[r0]);
    let (mut sum, mut count) = (0.0, 0usize);
    for (r, &y) in scan.y_mm.iter().enumerate() {
        if (y - y0).abs() > radius {
            continue;
        }
        for (c, &x) in scan.x_mm.iter().enumerate() {
            if (x - x0).powi(2) + (y - y0).powi(2) <= radius * radius {
                sum += occ[[r, c]];
                count += 1;
            }
        }
    }
    // the pixel itself is always inside, so count >= 1
    sum / count.max(1) as f64
}

/// Estimate the shape of the object in a classified pixel map, paper 4's way.
///
/// From "Tactile object recognition robotic system using supervised machine learning"
/// (paper 4), section 3 and Fig. 9:
/// 1. the outer frame of the largest object region, ordered by angle around its centre
///    ([`outer_frame`]);
/// 2. closed-ring Douglas–Peucker ([`douglas_peucker_closed`]) with
///    ε = T/100 × outline length ([`paper_epsilon`]) gives the significant points;
/// 3. the significant points with the lowest disc fill (up to
///    [`ShapeParams::max_significant`], merged within the disc radius) are the major points;
/// 4. each is a sharp edge or not by the rule documented on [`ShapeParams`];
/// 5. the count of sharp edges gives the [`ShapeClass`] (0 = circle).
///
/// # Arguments
/// `mask` is the rows × cols object map of `scan` (from [`crate::ThresholdRule`] or a
/// classifier), `scan` supplies the coordinates and the taxel readings.
///
/// # Errors
/// [`FeatureError::EmptyMask`] without object pixels; [`FeatureError::ObjectTooSmall`] when
/// the outer frame has fewer than 3 points (a 1- or 2-pixel object); [`Error::ShapeMismatch`]
/// when the mask does not match the scan grid or the scan has no taxels; the scan's own
/// validation errors; [`Error::InvalidParam`] for bad parameters.
///
/// # Complexity
/// O(rows × cols × (1 + S)) for S significant points, plus the DP.
///
/// # Example
/// ```
/// use tactile_core::{RasterScan, Unit, ndarray::{Array2, Array3}};
/// use tactile_features::{estimate_shape, ShapeClass, ShapeParams};
/// // a 1 mm grid with a disc of radius 12 mm
/// let n = 40;
/// let coords: Vec<f64> = (0..n).map(|i| i as f64).collect();
/// let mask = Array2::from_shape_fn((n, n), |(r, c)| {
///     (r as f64 - 19.5).powi(2) + (c as f64 - 19.5).powi(2) <= 144.0
/// });
/// let taxels = Array3::from_shape_fn((n, n, 6), |(r, c, _)| if mask[[r, c]] { 110.0 } else { 100.0 });
/// let scan = RasterScan::new(coords.clone(), coords, taxels, Unit::Kilopascal).unwrap();
/// let est = estimate_shape(&mask, &scan, &ShapeParams::default()).unwrap();
/// assert_eq!(est.shape, ShapeClass::Circle);
/// assert_eq!(est.sharp_edges, 0);
/// ```
pub fn estimate_shape(
    mask: &Array2<bool>,
    scan: &RasterScan,
    params: &ShapeParams,
) -> Result<ShapeEstimate> {
    params.check()?.estimate(mask, scan)
}
