//! The outer frame of an object in a classified pixel map (paper 4, section 3): the
//! boundary pixels of the object, ordered by their angle around the object's centre.

use std::collections::VecDeque;

use ndarray::Array2;
use tactile_core::Error;

use crate::{FeatureError, Result};

/// The outer frame of the largest object region of a pixel mask.
#[derive(Debug, Clone, PartialEq)]
pub struct OuterFrame {
    /// Boundary pixel centres `[x_mm, y_mm]`, ordered by angle around the centre
    /// (counter-clockwise in the x–y plane, starting just above −π).
    pub points_mm: Vec<[f64; 2]>,
    /// `(row, col)` of each point of `points_mm`.
    pub pixels: Vec<(usize, usize)>,
    /// Centroid of the region's pixel centres, `[x_mm, y_mm]`.
    pub centre_mm: [f64; 2],
    /// Number of pixels of the region.
    pub region_pixels: usize,
}

/// Check a rows × cols mask against its coordinate vectors.
pub(crate) fn check_grid(mask: &Array2<bool>, x_mm: &[f64], y_mm: &[f64]) -> Result<()> {
    let (rows, cols) = mask.dim();
    if y_mm.len() != rows {
        return Err(Error::shape("y coordinates vs mask rows", rows, y_mm.len()).into());
    }
    if x_mm.len() != cols {
        return Err(Error::shape("x coordinates vs mask columns", cols, x_mm.len()).into());
    }
    for (name, v) in [("x_mm", x_mm), ("y_mm", y_mm)] {
        if v.iter().any(|x| !x.is_finite()) || v.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::param(
                name,
                format!("{v:?}"),
                "coordinates must be finite and strictly increasing",
            )
            .into());
        }
    }
    Ok(())
}

/// Mean spacing of a coordinate vector (1 when it has a single entry).
pub(crate) fn mean_pitch(v: &[f64]) -> f64 {
    if v.len() < 2 {
        1.0
    } else {
        (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64
    }
}

/// The largest 8-connected region of `mask` (ties: the one met first in row-major order),
/// as a rows × cols membership map and its pixel count.
pub(crate) fn largest_region(mask: &Array2<bool>) -> (Array2<bool>, usize) {
    let (rows, cols) = mask.dim();
    let mut label = Array2::<u32>::zeros((rows, cols));
    let mut best = (0u32, 0usize);
    let mut next = 0u32;
    let mut queue = VecDeque::new();
    for r in 0..rows {
        for c in 0..cols {
            if !mask[[r, c]] || label[[r, c]] != 0 {
                continue;
            }
            next += 1;
            label[[r, c]] = next;
            queue.push_back((r, c));
            let mut size = 0;
            while let Some((pr, pc)) = queue.pop_front() {
                size += 1;
                for dr in -1i64..=1 {
                    for dc in -1i64..=1 {
                        let (nr, nc) = (pr as i64 + dr, pc as i64 + dc);
                        if nr < 0 || nc < 0 || nr >= rows as i64 || nc >= cols as i64 {
                            continue;
                        }
                        let (nr, nc) = (nr as usize, nc as usize);
                        if mask[[nr, nc]] && label[[nr, nc]] == 0 {
                            label[[nr, nc]] = next;
                            queue.push_back((nr, nc));
                        }
                    }
                }
            }
            if size > best.1 {
                best = (next, size);
            }
        }
    }
    (label.mapv(|l| l == best.0 && l != 0), best.1)
}

/// Extract the outer frame of the largest object region of a classified pixel map.
///
/// Paper 4 forms the DP data series from "the outer frame of the target shape neglecting
/// the inner points … by calculating the distance from the centre point of the shape".
/// Here:
/// 1. the region is the largest 8-connected set of `true` pixels (other blobs, e.g. stray
///    misclassified pixels, are ignored);
/// 2. *outside* is the background 4-connected to the border of the grid (off-grid counts as
///    outside); holes inside the object are therefore not outside, and their rims are not
///    part of the frame;
/// 3. a region pixel is on the frame when one of its 4-neighbours is outside;
/// 4. frame pixels are ordered by the angle of (pixel − centroid), computed on grid indices
///    scaled by the mean pitch of each axis (exact integer arithmetic, so a whole-pixel
///    shift of the mask gives the same order); the angle order equals the order in mm on a
///    uniform grid (a positive axis scaling keeps the cyclic order of directions);
/// 5. ties — several frame pixels on one ray from the centre — keep only the farthest
///    pixel: the frame is the outline as seen from the centre. For a concave object the
///    parts of the boundary hidden behind a nearer part of the same ray survive only where
///    their angle differs, so deep concavities come out as a radial zig-zag; the method
///    (like the paper's) assumes a roughly star-shaped object.
///
/// # Arguments
/// `mask` is rows × cols, `mask[[r, c]]` the pixel at `(x_mm[c], y_mm[r])`; the coordinate
/// vectors must be finite and strictly increasing.
///
/// # Returns
/// The [`OuterFrame`]; a one-pixel object has a one-point frame.
///
/// # Errors
/// [`FeatureError::EmptyMask`] when no pixel is `true`; [`Error::ShapeMismatch`] /
/// [`Error::InvalidParam`] for coordinates that do not fit the mask.
///
/// # Complexity
/// O(rows × cols) plus O(B log B) for B frame pixels.
///
/// # Example
/// ```
/// use tactile_core::ndarray::Array2;
/// use tactile_features::outer_frame;
/// let mut mask = Array2::from_elem((5, 5), false);
/// for r in 1..4 { for c in 1..4 { mask[[r, c]] = true; } }
/// let x: Vec<f64> = (0..5).map(|c| 3.0 * c as f64).collect();
/// let y: Vec<f64> = (0..5).map(|r| 5.0 * r as f64).collect();
/// let f = outer_frame(&mask, &x, &y).unwrap();
/// assert_eq!(f.points_mm.len(), 8); // the 3 x 3 block minus its centre
/// assert_eq!(f.centre_mm, [6.0, 10.0]);
/// ```
pub fn outer_frame(mask: &Array2<bool>, x_mm: &[f64], y_mm: &[f64]) -> Result<OuterFrame> {
    check_grid(mask, x_mm, y_mm)?;
    let (rows, cols) = mask.dim();
    if !mask.iter().any(|&m| m) {
        return Err(FeatureError::EmptyMask { rows, cols });
    }
    let (region, n) = largest_region(mask);

    // background 4-connected to the border
    let mut outside = Array2::from_elem((rows, cols), false);
    let mut queue = VecDeque::new();
    for r in 0..rows {
        for c in 0..cols {
            if (r == 0 || c == 0 || r + 1 == rows || c + 1 == cols) && !region[[r, c]] {
                outside[[r, c]] = true;
                queue.push_back((r, c));
            }
        }
    }
    while let Some((r, c)) = queue.pop_front() {
        for (nr, nc) in neighbours4(r, c, rows, cols).into_iter().flatten() {
            if !region[[nr, nc]] && !outside[[nr, nc]] {
                outside[[nr, nc]] = true;
                queue.push_back((nr, nc));
            }
        }
    }

    let (mut sum_r, mut sum_c) = (0i64, 0i64);
    let (mut sum_x, mut sum_y) = (0.0, 0.0);
    let mut frame = Vec::new();
    for ((r, c), &inside) in region.indexed_iter() {
        if !inside {
            continue;
        }
        sum_r += r as i64;
        sum_c += c as i64;
        sum_x += x_mm[c];
        sum_y += y_mm[r];
        let n4 = neighbours4(r, c, rows, cols);
        if n4.iter().any(|nb| match nb {
            None => true,
            Some((nr, nc)) => outside[[*nr, *nc]],
        }) {
            frame.push((r, c));
        }
    }
    let (px, py) = (mean_pitch(x_mm), mean_pitch(y_mm));
    let n_i = n as i64;
    // (n * index - sum) is exact in i64 and shift-invariant
    let mut keyed: Vec<(f64, f64, (usize, usize))> = frame
        .into_iter()
        .map(|(r, c)| {
            let dx = (n_i * c as i64 - sum_c) as f64 * px;
            let dy = (n_i * r as i64 - sum_r) as f64 * py;
            (dy.atan2(dx), dx * dx + dy * dy, (r, c))
        })
        .collect();
    // by angle, then farthest first; then keep the first of each angle
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
    keyed.dedup_by(|later, first| later.0 == first.0);
    let pixels: Vec<(usize, usize)> = keyed.iter().map(|k| k.2).collect();
    let points_mm = pixels.iter().map(|&(r, c)| [x_mm[c], y_mm[r]]).collect();
    Ok(OuterFrame {
        points_mm,
        pixels,
        centre_mm: [sum_x / n as f64, sum_y / n as f64],
        region_pixels: n,
    })
}

fn neighbours4(r: usize, c: usize, rows: usize, cols: usize) -> [Option<(usize, usize)>; 4] {
    [
        r.checked_sub(1).map(|r| (r, c)),
        (r + 1 < rows).then_some((r + 1, c)),
        c.checked_sub(1).map(|c| (r, c)),
        (c + 1 < cols).then_some((r, c + 1)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize) -> Vec<f64> {
        (0..n).map(|i| i as f64).collect()
    }

    #[test]
    fn empty_and_mismatched_inputs_are_errors() {
        let m = Array2::from_elem((3, 4), false);
        assert!(matches!(
            outer_frame(&m, &grid(4), &grid(3)),
            Err(FeatureError::EmptyMask { rows: 3, cols: 4 })
        ));
        let m0 = Array2::from_elem((0, 0), false);
        assert!(matches!(
            outer_frame(&m0, &[], &[]),
            Err(FeatureError::EmptyMask { .. })
        ));
        let mut m = m;
        m[[1, 1]] = true;
        assert!(matches!(
            outer_frame(&m, &grid(3), &grid(3)),
            Err(FeatureError::Core(Error::ShapeMismatch { .. }))
        ));
        assert!(matches!(
            outer_frame(&m, &[0.0, 2.0, 1.0, 3.0], &grid(3)),
            Err(FeatureError::Core(Error::InvalidParam { .. }))
        ));
    }

    #[test]
    fn one_pixel_object_has_a_one_point_frame() {
        let mut m = Array2::from_elem((3, 3), false);
        m[[1, 2]] = true;
        let f = outer_frame(&m, &grid(3), &grid(3)).unwrap();
        assert_eq!(f.pixels, vec![(1, 2)]);
        assert_eq!(f.centre_mm, [2.0, 1.0]);
    }

    #[test]
    fn keeps_the_largest_region_and_ignores_holes() {
        let mut m = Array2::from_elem((7, 9), false);
        for r in 1..6 {
            for c in 1..6 {
                m[[r, c]] = true;
            }
        }
        m[[3, 3]] = false; // a hole
        m[[0, 8]] = true; // a stray pixel
        let f = outer_frame(&m, &grid(9), &grid(7)).unwrap();
        assert_eq!(f.region_pixels, 24);
        // the 16 rim pixels of the 5 x 5 block (the hole's rim is not outer frame)
        assert_eq!(f.pixels.len(), 16);
        assert!(!f.pixels.contains(&(0, 8)));
        assert!(!f.pixels.contains(&(2, 3)));
        // angles increase
        let ang: Vec<f64> = f
            .points_mm
            .iter()
            .map(|p| (p[1] - 3.0).atan2(p[0] - 3.0))
            .collect();
        assert!(ang.windows(2).all(|w| w[0] < w[1]), "{ang:?}");
    }

    #[test]
    fn touching_the_border_is_outer_frame() {
        let m = Array2::from_elem((3, 3), true);
        let f = outer_frame(&m, &grid(3), &grid(3)).unwrap();
        assert_eq!(f.pixels.len(), 8);
    }

    #[test]
    fn ties_on_a_ray_keep_the_farthest_pixel() {
        // a one-pixel-wide bar: every pixel lies on the ray at 0 or at pi from the centre
        let mut m = Array2::from_elem((3, 7), false);
        for c in 1..6 {
            m[[1, c]] = true;
        }
        let f = outer_frame(&m, &grid(7), &grid(3)).unwrap();
        assert_eq!(f.pixels, vec![(1, 5), (1, 1)]);
        assert_eq!(f.region_pixels, 5);
    }

    #[test]
    fn anisotropic_pitch_keeps_the_angular_order() {
        let mut m = Array2::from_elem((9, 9), false);
        for r in 2..7 {
            for c in 1..8 {
                m[[r, c]] = true;
            }
        }
        let x: Vec<f64> = (0..9).map(|c| 3.0 * c as f64).collect();
        let y: Vec<f64> = (0..9).map(|r| 5.0 * r as f64).collect();
        let f = outer_frame(&m, &x, &y).unwrap();
        let ang: Vec<f64> = f
            .points_mm
            .iter()
            .map(|p| (p[1] - f.centre_mm[1]).atan2(p[0] - f.centre_mm[0]))
            .collect();
        assert!(ang.windows(2).all(|w| w[0] < w[1]), "{ang:?}");
        assert_eq!(f.pixels.len(), 2 * 7 + 2 * 3);
    }
}
