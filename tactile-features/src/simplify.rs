//! Douglas–Peucker polyline simplification (paper 4, section 3), for open polylines and for
//! closed rings, plus the paper's tolerance rule ε = T/100 × outline length.
//!
//! Both functions return *indices* into the input, so callers can look up anything attached
//! to a point (its pixel, its taxel readings).
//!
//! Distances are measured to the *segment* (not the infinite line) between the two kept
//! points, so the guarantee "every dropped point lies within ε of the simplified segment
//! that covers it" holds exactly. `rdp` and OpenCV measure to the infinite line; the two
//! agree whenever the farthest point projects inside the segment, which is the usual case
//! (see the golden tests).

/// A segment prepared for many distance queries.
struct Seg {
    a: [f64; 2],
    b: [f64; 2],
    dx: f64,
    dy: f64,
    len2: f64,
}

impl Seg {
    #[inline(always)]
    fn new(a: [f64; 2], b: [f64; 2]) -> Self {
        let dx = b[0] - a[0];
        let dy = b[1] - a[1];
        Self {
            a,
            b,
            dx,
            dy,
            len2: dx * dx + dy * dy,
        }
    }

    /// The score of a distance-squared limit (see [`Seg::score`]).
    #[inline(always)]
    fn limit(&self, eps2: f64) -> f64 {
        if self.len2 > 0.0 {
            eps2 * self.len2
        } else {
            eps2
        }
    }

    /// Squared distance from `p` to the segment, times L = |b − a|² when L > 0 (no
    /// division): cross² inside the segment's slab, the squared endpoint distance × L
    /// outside; the squared distance to `a` for a point-segment.
    #[inline(always)]
    fn score(&self, p: [f64; 2]) -> f64 {
        let px = p[0] - self.a[0];
        let py = p[1] - self.a[1];
        if self.len2 > 0.0 {
            let t = px * self.dx + py * self.dy;
            if t <= 0.0 {
                (px * px + py * py) * self.len2
            } else if t >= self.len2 {
                let qx = p[0] - self.b[0];
                let qy = p[1] - self.b[1];
                (qx * qx + qy * qy) * self.len2
            } else {
                let c = px * self.dy - py * self.dx;
                c * c
            }
        } else {
            px * px + py * py
        }
    }

    /// Raise `best` to the highest score in `pts` above it; returns the offset of that
    /// point in `pts` (the first on ties), if any.
    #[inline]
    fn farthest(&self, pts: &[[f64; 2]], best: &mut f64) -> Option<usize> {
        if self.len2 > 0.0 {
            self.farthest_long(pts, best)
        } else {
            let mut found = None;
            let mut b = *best;
            for (k, &p) in pts.iter().enumerate() {
                let s = self.score(p);
                if s > b {
                    b = s;
                    found = Some(k);
                }
            }
            *best = b;
            found
        }
    }

    /// [`Seg::farthest`] for L > 0: the slab distance unless the point projects outside
    /// the segment (rare), then [`Seg::score`]; the same value as `score`.
    #[inline]
    fn farthest_long(&self, pts: &[[f64; 2]], best: &mut f64) -> Option<usize> {
        let (ax, ay, dx, dy, len2) = (self.a[0], self.a[1], self.dx, self.dy, self.len2);
        argmax_above(pts, best, |p| {
            let px = p[0] - ax;
            let py = p[1] - ay;
            let t = px * dx + py * dy;
            if t > 0.0 && t < len2 {
                let c = px * dy - py * dx;
                c * c
            } else {
                self.score(p)
            }
        })
    }

    /// True when every point of `pts` scores within `limit` (early exit; NaN is outside).
    fn all_within(&self, pts: &[[f64; 2]], limit: f64) -> bool {
        pts.iter().all(|&p| self.score(p) <= limit)
    }
}

/// Raise `best` to the highest `score` in `pts` above it and return the offset of that
/// point (the first on ties), if any; a NaN score never wins.
///
/// Two running maxima, over the even and over the odd offsets (each keeping its first
/// maximum by a strict `>`), so consecutive points do not wait on each other's compare;
/// they are merged by the higher score and then the lower offset, which is exactly the
/// sequential "first strict maximum".
#[inline(always)]
fn argmax_above(
    pts: &[[f64; 2]],
    best: &mut f64,
    score: impl Fn([f64; 2]) -> f64,
) -> Option<usize> {
    let init = *best;
    let (mut b0, mut b1) = (init, init);
    let (mut f0, mut f1) = (usize::MAX, usize::MAX);
    let pairs = pts.chunks_exact(2);
    let tail = pairs.remainder();
    for (k, pair) in pairs.enumerate() {
        let s0 = score(pair[0]);
        let s1 = score(pair[1]);
        if s0 > b0 {
            b0 = s0;
            f0 = 2 * k;
        }
        if s1 > b1 {
            b1 = s1;
            f1 = 2 * k + 1;
        }
    }
    let (mut b, mut found) = match (f0 != usize::MAX, f1 != usize::MAX) {
        (false, false) => (init, None),
        (true, false) => (b0, Some(f0)),
        (false, true) => (b1, Some(f1)),
        (true, true) if b1 > b0 || (b1 == b0 && f1 < f0) => (b1, Some(f1)),
        (true, true) => (b0, Some(f0)),
    };
    if let Some(&p) = tail.first() {
        let s = score(p);
        if s > b {
            b = s;
            found = Some(pts.len() - 1);
        }
    }
    *best = b;
    found
}

/// Run DP on the virtual index range `lo..=hi` of `points` (virtual index v is point
/// `v % n`, so a range may wrap once past the end of a ring), pushing the virtual indices
/// of the kept interior points onto `kept` in no particular order (endpoints are the
/// caller's business; each index at most once). Iterative with an explicit stack.
fn dp_mark(
    points: &[[f64; 2]],
    lo: usize,
    hi: usize,
    eps2: f64,
    kept: &mut Vec<usize>,
    stack: &mut Vec<(usize, usize)>,
) {
    let n = points.len();
    stack.clear();
    if hi > lo + 1 {
        stack.push((lo, hi));
    }
    while let Some((s, e)) = stack.pop() {
        let seg = Seg::new(points[s % n], points[e % n]);
        let mut best_s = seg.limit(eps2);
        // interior s+1..e as at most two real slices
        let found = if e <= n || s + 1 >= n {
            let off = if e <= n { 0 } else { n };
            seg.farthest(&points[s + 1 - off..e - off], &mut best_s)
                .map(|k| s + 1 + k)
        } else {
            let first = seg
                .farthest(&points[s + 1..n], &mut best_s)
                .map(|k| s + 1 + k);
            seg.farthest(&points[..e - n], &mut best_s)
                .map(|k| n + k)
                .or(first)
        };
        if let Some(best) = found {
            kept.push(best);
            if best > s + 1 {
                stack.push((s, best));
            }
            if e > best + 1 {
                stack.push((best, e));
            }
        }
    }
}

/// Douglas–Peucker simplification of an open polyline; returns the kept indices.
///
/// From Douglas & Peucker (1973), used by paper 4 (section 3) to find the significant
/// points of an object's outer frame.
///
/// # Arguments
/// * `points` — the polyline, `[x, y]` in any consistent unit.
/// * `epsilon` — tolerance in the same unit. Points at distance ≤ ε from the segment that
///   replaces them are dropped.
///
/// # Returns
/// Strictly increasing indices, always starting with `0` and ending with `len − 1` (for a
/// non-empty input); every dropped point lies within ε of the segment between the kept
/// indices that enclose it. With `epsilon <= 0` (or NaN) or fewer than 3 points, all
/// indices are returned. Non-finite coordinates never panic but give an unspecified
/// selection (validate first if that matters).
///
/// # Complexity
/// O(N log N) time for typical outlines, O(N²) worst case; O(N) memory. Iterative with an
/// explicit stack (no recursion, so no stack overflow at 10⁶ points).
///
/// # Example
/// ```
/// use tactile_features::douglas_peucker;
/// let line = [[0.0, 0.0], [1.0, 0.1], [2.0, -0.1], [3.0, 5.0], [4.0, 6.0], [5.0, 7.0]];
/// assert_eq!(douglas_peucker(&line, 1.0), vec![0, 2, 3, 5]);
/// assert_eq!(douglas_peucker(&line, 0.0).len(), 6);
/// ```
pub fn douglas_peucker(points: &[[f64; 2]], epsilon: f64) -> Vec<usize> {
    let n = points.len();
    // NaN epsilon falls in here as well
    if n < 3 || epsilon.is_nan() || epsilon <= 0.0 {
        return (0..n).collect();
    }
    let mut kept = vec![0, n - 1];
    let mut stack = Vec::with_capacity(64);
    dp_mark(points, 0, n - 1, epsilon * epsilon, &mut kept, &mut stack);
    kept.sort_unstable();
    kept
}

/// Douglas–Peucker simplification of a closed ring (the OpenCV-like variant); returns the
/// kept indices in increasing order.
///
/// DP on a ring is not unique: running the open algorithm from an arbitrary start point
/// (what `rdp`, shapely and `geo` do on a closed line string) keeps that start point even
/// when it is not a corner, so a clean pentagon comes out with 6 edges. This variant does
/// what OpenCV's `approxPolyDP(closed = true)` does at heart: it first splits the ring at
/// two far-apart points — `a`, the point farthest from point 0, and `b`, the point farthest
/// from `a` (first index on ties) — then simplifies the two arcs `a → b` and `b → a`
/// (wrapping) as open polylines; a clean-up pass then drops every kept vertex whose
/// neighbourhood between its two kept neighbours lies within ε of the segment joining them
/// (OpenCV has a similar final pass). A clean k-gon gives its k corners, whatever the
/// start point. Distances are to segments (see the module docs), and the clean-up never
/// breaks the ε guarantee, so it is looser than OpenCV's and may leave a vertex OpenCV
/// drops.
///
/// # Arguments
/// * `ring` — the ring's points in order, *without* repeating the first point at the end
///   (a repeated closing point is detected and ignored; it is never returned).
/// * `epsilon` — tolerance, as in [`douglas_peucker`].
///
/// # Returns
/// Increasing indices of the kept vertices; the simplified polygon has as many edges as
/// indices. All indices for `epsilon <= 0` (or NaN) or fewer than 3 distinct points; `[0]`
/// when every point coincides. At least two indices otherwise (`a` and `b`).
///
/// # Complexity
/// As [`douglas_peucker`], plus two O(N) passes and O(N) per clean-up
/// pass (usually one or two passes; O(N·K) worst case for K kept vertices).
///
/// # Example
/// ```
/// use tactile_features::douglas_peucker_closed;
/// // a square sampled with a mid-point on every side
/// let ring = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0],
///             [1.0, 2.0], [0.0, 2.0], [0.0, 1.0]];
/// assert_eq!(douglas_peucker_closed(&ring, 0.1), vec![0, 2, 4, 6]);
/// ```
pub fn douglas_peucker_closed(ring: &[[f64; 2]], epsilon: f64) -> Vec<usize> {
    let mut n = ring.len();
    if n >= 2 && ring[0] == ring[n - 1] {
        n -= 1;
    }
    let ring = &ring[..n];
    if n < 3 || epsilon.is_nan() || epsilon <= 0.0 {
        return (0..n).collect();
    }
    let far_from = |o: usize| -> (usize, f64) {
        let p = ring[o];
        let mut best_d2 = 0.0;
        let best = argmax_above(ring, &mut best_d2, |q| {
            (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)
        });
        (best.unwrap_or(o), best_d2)
    };
    let (a, d0) = far_from(0);
    if d0 == 0.0 || d0.is_nan() {
        return vec![0];
    }
    let (b, _) = far_from(a);
    // virtual indices: arc a -> b, then arc b -> a + n (wrapping once)
    let bv = if b > a { b } else { b + n };
    let eps2 = epsilon * epsilon;
    let mut kept = vec![a, bv];
    let mut stack = Vec::with_capacity(64);
    dp_mark(ring, a, bv, eps2, &mut kept, &mut stack);
    dp_mark(ring, bv, a + n, eps2, &mut kept, &mut stack);
    // kept indices in ring order starting at `a`: sort the virtual indices a..a + n, then
    // fold them back into the ring
    kept.sort_unstable();
    for v in &mut kept {
        *v %= n;
    }
    prune_ring(ring, &mut kept, eps2);
    let mut out = kept;
    out.sort_unstable();
    out
}

/// Clean-up pass of the closed variant: drop a kept vertex when every ring point between
/// its two kept neighbours (the vertex included) lies within ε of the segment joining the
/// neighbours, until nothing changes; never below 3 vertices. This keeps the ε guarantee
/// and removes the non-corner vertex that DP keeps when an edge is parallel to the chord
/// it is split from (a regular pentagon's edge is parallel to a diagonal).
fn prune_ring(ring: &[[f64; 2]], kept: &mut Vec<usize>, eps2: f64) {
    loop {
        let mut changed = false;
        let mut k = 0;
        while kept.len() > 3 && k < kept.len() {
            let m = kept.len();
            let (s, e) = (kept[(k + m - 1) % m], kept[(k + 1) % m]);
            let seg = Seg::new(ring[s], ring[e]);
            let lim = seg.limit(eps2);
            // the span strictly between s and e, possibly wrapping past the end
            let ok = if s < e {
                seg.all_within(&ring[s + 1..e], lim)
            } else {
                seg.all_within(&ring[s + 1..], lim) && seg.all_within(&ring[..e], lim)
            };
            if ok {
                kept.remove(k);
                changed = true;
            } else {
                k += 1;
            }
        }
        if !changed {
            break;
        }
    }
}

/// Length of an outline as paper 4 defines it: Σ_{i=1}^{N−1} D(P_{i+1}, P_i), the N − 1
/// consecutive Euclidean distances (the closing segment is *not* included).
///
/// ```
/// use tactile_features::outline_length;
/// assert_eq!(outline_length(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]]), 6.0);
/// assert_eq!(outline_length(&[[1.0, 1.0]]), 0.0);
/// ```
pub fn outline_length(points: &[[f64; 2]]) -> f64 {
    points
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum()
}

/// Paper 4's tolerance: ε = T/100 × [`outline_length`]; the paper tried
/// T ∈ {3, 5, 10, 20, 30}.
///
/// ```
/// use tactile_features::paper_epsilon;
/// assert_eq!(paper_epsilon(&[[0.0, 0.0], [10.0, 0.0]], 20.0), 2.0);
/// ```
pub fn paper_epsilon(points: &[[f64; 2]], t_percent: f64) -> f64 {
    t_percent / 100.0 * outline_length(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_cases_return_all_indices() {
        assert!(douglas_peucker(&[], 1.0).is_empty());
        assert_eq!(douglas_peucker(&[[0.0, 0.0]], 1.0), vec![0]);
        assert_eq!(douglas_peucker(&[[0.0, 0.0], [1.0, 1.0]], 1.0), vec![0, 1]);
        let three = [[0.0, 0.0], [1.0, 5.0], [2.0, 0.0]];
        assert_eq!(douglas_peucker(&three, 0.0), vec![0, 1, 2]);
        assert_eq!(douglas_peucker(&three, -1.0), vec![0, 1, 2]);
        assert_eq!(douglas_peucker(&three, f64::NAN), vec![0, 1, 2]);
        assert_eq!(douglas_peucker(&three, 10.0), vec![0, 2]);
        assert!(douglas_peucker_closed(&[], 1.0).is_empty());
        assert_eq!(douglas_peucker_closed(&three, 0.0), vec![0, 1, 2]);
    }

    #[test]
    fn two_lane_argmax_is_the_first_strict_maximum() {
        // the x coordinate is the score; NaN never wins, ties go to the lower offset
        let naive = |xs: &[f64], init: f64| {
            let mut b = init;
            let mut f = None;
            for (k, &x) in xs.iter().enumerate() {
                if x > b {
                    b = x;
                    f = Some(k);
                }
            }
            (f, b)
        };
        let nan = f64::NAN;
        let cases: [&[f64]; 10] = [
            &[],
            &[1.0],
            &[nan],
            &[1.0, 3.0, 3.0, 2.0],
            &[1.0, 2.0, 3.0, 3.0, 0.0],
            &[3.0, 1.0, 2.0, 3.0],
            &[1.0, 2.0, 1.0, 2.0, 2.0],
            &[nan, 0.5, nan, 0.7, 0.7],
            &[0.1, 0.2, 0.3, 0.4, 0.4, 0.4, 0.5],
            &[5.0, 5.0, 5.0, 5.0, 5.0],
        ];
        for xs in cases {
            let pts: Vec<[f64; 2]> = xs.iter().map(|&x| [x, 0.0]).collect();
            for init in [0.0, 0.45, 2.0, 5.0] {
                let mut b = init;
                let f = argmax_above(&pts, &mut b, |p| p[0]);
                assert_eq!((f, b), naive(xs, init), "{xs:?} above {init}");
            }
        }
    }

    #[test]
    fn nan_points_do_not_panic() {
        let pts = [
            [0.0, 0.0],
            [f64::NAN, 1.0],
            [2.0, 0.0],
            [3.0, f64::INFINITY],
        ];
        let k = douglas_peucker(&pts, 0.5);
        assert_eq!((k[0], *k.last().unwrap()), (0, 3));
        let _ = douglas_peucker_closed(&pts, 0.5);
    }

    #[test]
    fn coincident_points_and_degenerate_segments() {
        let same = [[1.0, 1.0]; 5];
        assert_eq!(douglas_peucker(&same, 0.5), vec![0, 4]);
        assert_eq!(douglas_peucker_closed(&same, 0.5), vec![0]);
        // closed line string given as an open one: start == end, distance to a point
        let loop_ = [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [0.0, 0.0]];
        assert_eq!(douglas_peucker(&loop_, 1.0), vec![0, 1, 2, 3]);
    }

    #[test]
    fn distance_is_to_the_segment_not_the_line() {
        // the middle point is on the line through the ends but beyond the segment
        let pts = [[0.0, 0.0], [3.0, 0.0], [1.0, 0.0]];
        assert_eq!(douglas_peucker(&pts, 1.0), vec![0, 1, 2]);
        assert_eq!(douglas_peucker(&pts, 2.5), vec![0, 2]);
    }

    #[test]
    fn closed_ring_ignores_a_repeated_closing_point() {
        let ring = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [0.0, 0.0]];
        assert_eq!(douglas_peucker_closed(&ring, 0.1), vec![0, 1, 2, 3]);
    }

    #[test]
    fn closed_ring_of_a_clean_square_starting_mid_side_keeps_only_corners() {
        // start in the middle of the bottom side: open DP would keep index 0
        let ring = [
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [2.0, 2.0],
            [1.0, 2.0],
            [0.0, 2.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ];
        assert_eq!(douglas_peucker_closed(&ring, 0.1), vec![1, 3, 5, 7]);
        let mut open = ring.to_vec();
        open.push(ring[0]);
        assert_eq!(douglas_peucker(&open, 0.1), vec![0, 1, 3, 5, 7, 8]);
    }

    #[test]
    fn epsilon_rule_uses_n_minus_one_distances() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(outline_length(&sq), 3.0);
        assert!((paper_epsilon(&sq, 20.0) - 0.6).abs() < 1e-12);
        assert_eq!(outline_length(&[]), 0.0);
    }
}
