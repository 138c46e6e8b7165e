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
/// Paper 4 only says the edge decision compares "the pressure reading values of the taxels
/// at that specified point (pixel) with its near points", deciding "whether it's a sharp
/// edge, as in a square, or fine edge, as in a circle". The rule implemented here:
///
/// * **reach** L = `neighbourhood` × r_eq, where r_eq = √(object area / π) is the
///   equivalent radius (area = region pixels × pitch_x × pitch_y);
/// * **local turning angle** of a frame point: the angle between the chords to the first
///   frame points at least L away on either side along the ring. On a circle of radius r it
///   is about L / r rad (0.5 rad ≈ 29° for the default), at a corner of a polygon it is the
///   exterior angle (pentagon 72°, square 90°, triangle ≥ 90°) as long as L is shorter than
///   the sides;
/// * each Douglas–Peucker vertex is moved to the frame point with the largest local turning
///   angle within L of it (comparison with its near points);
/// * **disc fill** from the taxel readings: a pixel's occupancy is its mean taxel reading
///   above the air baseline (per-taxel median over the mask's air pixels) divided by the
///   object's median contrast, clipped to [0, 1]; the fill of a point is the mean
///   occupancy of the pixels within R = max(L, 1.5 × the larger pitch). On a straight edge
///   or a smooth curve the disc is about half full (more when the mask is eroded relative
///   to the readings, as with the strict every-taxel rule), at a convex corner of interior
///   angle α about α / 360° full, at a concave corner (a notch) more than half; the
///   reference is the median fill over all frame points;
/// * the vertices with the largest turning angle (merged when closer than max(L, R)) are
///   the significant points, at most `max_significant`;
/// * a significant point is a **sharp edge** when its turning angle is at least
///   `min_turn_deg` and its fill at most `fill_ratio` × the reference.
///
/// The defaults (T = 5, L = 0.5 r_eq, 52°, ratio 1, 5 points) were chosen from first
/// principles (52° lies between the circle's ≈ 29° and the pentagon's 72°) and checked on
/// rasterized ideal shapes (`tests/shape_experiment.rs`, table in the README); they were
/// not fitted to the paper's results.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShapeParams {
    /// T of paper 4's ε = T/100 × outline length (paper: T ∈ {3, 5, 10, 20, 30}; default
    /// 5). See the crate README for why the default is not the paper's best, 20.
    pub t_percent: f64,
    /// How many significant points (lowest fill first, merged within R) are examined
    /// (paper: 5).
    pub max_significant: usize,
    /// Reach L of the local turning angle, as a fraction of the object's equivalent radius
    /// (default 0.5).
    pub neighbourhood: f64,
    /// A sharp edge's disc fill is at most `fill_ratio` × the median fill of all frame
    /// points (default 1: less full than a typical boundary point, which a convex corner
    /// is and a concave one is not). Must be > 0.
    pub fill_ratio: f64,
    /// Smallest local turning angle of a sharp edge, degrees in [0, 180) (default 52).
    pub min_turn_deg: f64,
}

impl Default for ShapeParams {
    fn default() -> Self {
        Self {
            t_percent: 5.0,
            max_significant: 5,
            neighbourhood: 0.5,
            fill_ratio: 1.0,
            min_turn_deg: 52.0,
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
        if !(self.fill_ratio.is_finite() && self.fill_ratio > 0.0) {
            return Err(Error::param(
                "fill_ratio",
                self.fill_ratio,
                "must be finite and > 0",
            ));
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
    /// Disc fill at each simplified vertex (see [`ShapeParams`]).
    pub fill: Vec<f64>,
    /// Local turning angle of the outer frame at each simplified vertex, degrees (see
    /// [`ShapeParams`]).
    pub turn_deg: Vec<f64>,
    /// The major points examined (Fig. 9 C), in outline order.
    pub significant: Vec<[f64; 2]>,
    /// Whether each point of `significant` is a sharp edge.
    pub sharp: Vec<bool>,
    /// Number of sharp edges.
    pub sharp_edges: usize,
    /// The estimated shape.
    pub shape: ShapeClass,
    /// Median disc fill over all frame points (the level of a typical boundary point).
    pub boundary_fill: f64,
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
        let reach = p.neighbourhood * r_eq;
        let dist =
            |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        let n_out = outline.len();
        // local turning angle of every frame point: chords to the first frame points at
        // least `reach` away on either side along the ring (at most half the ring each way)
        let frame_turn: Vec<f64> = (0..n_out)
            .map(|i| {
                let v = outline[i];
                let walk = |step: usize| {
                    let mut j = i;
                    for _ in 0..n_out / 2 {
                        j = (j + step) % n_out;
                        if dist(outline[j], v) >= reach {
                            break;
                        }
                    }
                    outline[j]
                };
                let a = walk(n_out - 1);
                let c = walk(1);
                let u = [v[0] - a[0], v[1] - a[1]];
                let w = [c[0] - v[0], c[1] - v[1]];
                let cross = u[0] * w[1] - u[1] * w[0];
                let dot = u[0] * w[0] + u[1] * w[1];
                cross.abs().atan2(dot).to_degrees()
            })
            .collect();
        // snap each simplified vertex to the sharpest frame point within `reach` of it
        let snapped: Vec<usize> = simplified
            .iter()
            .map(|&i| {
                (0..n_out)
                    .filter(|&j| dist(outline[j], outline[i]) < reach)
                    .max_by(|&a, &b| frame_turn[a].total_cmp(&frame_turn[b]).then(b.cmp(&a)))
                    .unwrap_or(i)
            })
            .collect();
        let turn_deg: Vec<f64> = snapped.iter().map(|&j| frame_turn[j]).collect();
        let frame_fill: Vec<f64> = frame
            .pixels
            .iter()
            .map(|&q| disc_fill(&occ, scan, q, radius))
            .collect();
        let boundary_fill = median(frame_fill.clone()).unwrap_or(0.5);
        let fill: Vec<f64> = snapped.iter().map(|&j| frame_fill[j]).collect();
        let m = simplified.len();

        // sharpest first, merging points closer than the reach
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| turn_deg[b].total_cmp(&turn_deg[a]).then(a.cmp(&b)));
        let mut chosen: Vec<usize> = Vec::new();
        for k in order {
            if chosen.len() == p.max_significant {
                break;
            }
            let q = outline[snapped[k]];
            if !chosen
                .iter()
                .any(|&j| dist(q, outline[snapped[j]]) < reach.max(radius))
            {
                chosen.push(k);
            }
        }
        chosen.sort_by_key(|&k| snapped[k]);
        let significant = chosen.iter().map(|&k| outline[snapped[k]]).collect();
        let sharp: Vec<bool> = chosen
            .iter()
            .map(|&k| turn_deg[k] >= p.min_turn_deg && fill[k] <= p.fill_ratio * boundary_fill)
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
            boundary_fill,
            used_taxels,
        })
    }
}

fn median(mut v: Vec<f64>) -> Option<f64> {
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
}

/// Per-pixel contact occupancy in [0, 1] from the taxel readings (see [`ShapeParams`]);
/// falls back to the binary mask when the object shows no contrast over the air.
fn occupancy(mask: &Array2<bool>, scan: &RasterScan) -> (Array2<f64>, bool) {
    let (rows, cols, nt) = scan.taxels.dim();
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
/// 3. the sharpest significant points (up to [`ShapeParams::max_significant`], paper: 5)
///    are the major points (Fig. 9 C);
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
