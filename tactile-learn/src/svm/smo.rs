//! Sequential minimal optimization for the C-SVC dual, with the second-order working-set
//! selection of Fan, Chen & Lin (2005), "Working set selection using second order
//! information for training support vector machines", JMLR 6 — the algorithm of libsvm's
//! `Solver` (without shrinking).
//!
//! Dual: minimize `½ αᵀQα - eᵀα` subject to `yᵀα = 0`, `0 ≤ α_i ≤ C`, with
//! `Q_ij = y_i y_j k(x_i, x_j)`. Decision function `f(x) = Σ_i y_i α_i k(x_i, x) - ρ`.

use std::collections::{HashMap, VecDeque};

use ndarray::{Array2, ArrayView2};

use super::kernel::FittedKernel;

/// libsvm's `TAU`: the curvature used when a pair's curvature is not positive.
const TAU: f64 = 1e-12;

/// Rows of the `Q` matrix of one binary sub-problem.
pub(crate) trait QMatrix {
    /// `Q_ii` for every `i`.
    fn diag(&self) -> Vec<f64>;
    /// Write row `i` of `Q` into `out` (length = problem size).
    fn row(&mut self, i: usize, out: &mut [f64]);
}

/// `Q` read from a precomputed kernel matrix of all training samples.
pub(crate) struct GramQ<'a> {
    /// Full kernel matrix of the training set (n × n).
    pub gram: &'a Array2<f64>,
    /// Training-set index of every sub-problem sample.
    pub idx: &'a [usize],
    /// Labels ±1 of the sub-problem.
    pub y: &'a [f64],
}

impl QMatrix for GramQ<'_> {
    fn diag(&self) -> Vec<f64> {
        self.idx.iter().map(|&g| self.gram[[g, g]]).collect()
    }

    fn row(&mut self, i: usize, out: &mut [f64]) {
        let g = self.gram.row(self.idx[i]);
        let yi = self.y[i];
        for ((o, &gt), &yt) in out.iter_mut().zip(self.idx).zip(self.y) {
            *o = yi * yt * g[gt];
        }
    }
}

/// `Q` computed on demand from the samples, keeping the most recently used kernel rows
/// (libsvm's cache, used when the full kernel matrix would not fit the cache budget).
pub(crate) struct CachedQ<'a> {
    /// Sub-problem samples (l × d).
    pub x: ArrayView2<'a, f64>,
    /// The kernel.
    pub kernel: FittedKernel,
    /// Labels ±1.
    pub y: &'a [f64],
    /// Maximum number of kernel rows kept.
    pub capacity_rows: usize,
    /// Cached kernel rows (without the label signs).
    pub rows: HashMap<usize, Vec<f64>>,
    /// Use order, least recent first.
    pub order: VecDeque<usize>,
}

impl<'a> CachedQ<'a> {
    pub(crate) fn new(
        x: ArrayView2<'a, f64>,
        kernel: FittedKernel,
        y: &'a [f64],
        capacity_rows: usize,
    ) -> Self {
        Self {
            x,
            kernel,
            y,
            capacity_rows: capacity_rows.max(2),
            rows: HashMap::new(),
            order: VecDeque::new(),
        }
    }
}

impl QMatrix for CachedQ<'_> {
    fn diag(&self) -> Vec<f64> {
        self.x
            .rows()
            .into_iter()
            .map(|r| {
                let r = r.to_vec();
                self.kernel.eval(&r, &r)
            })
            .collect()
    }

    fn row(&mut self, i: usize, out: &mut [f64]) {
        if !self.rows.contains_key(&i) {
            if self.rows.len() >= self.capacity_rows
                && let Some(old) = self.order.pop_front()
            {
                self.rows.remove(&old);
            }
            let k = self.kernel.matrix(
                self.x
                    .slice_axis(ndarray::Axis(0), ndarray::Slice::from(i..i + 1)),
                self.x,
            );
            self.rows.insert(i, k.into_raw_vec_and_offset().0);
        } else if let Some(pos) = self.order.iter().position(|&r| r == i) {
            self.order.remove(pos);
        }
        self.order.push_back(i);
        let yi = self.y[i];
        if let Some(k) = self.rows.get(&i) {
            for ((o, &kt), &yt) in out.iter_mut().zip(k).zip(self.y) {
                *o = yi * yt * kt;
            }
        }
    }
}

/// Entries of `Q` up to which [`solve`] keeps every row it fetched (16 MB): each row is
/// then computed once per sub-problem instead of once per use.
const DENSE_Q_MAX: usize = 1 << 21;

/// The rows of `Q` the solver works with: every row fetched, when the whole `l × l` matrix
/// fits [`DENSE_Q_MAX`], else two buffers (the rows of `i` and `j`, fetched each time).
struct QRows {
    l: usize,
    /// `l × l` (dense) or `2 × l`
    data: Vec<f64>,
    /// dense: whether row `i` is in `data`
    have: Vec<bool>,
    dense: bool,
}

impl QRows {
    fn new(l: usize) -> Self {
        let dense = l.checked_mul(l).is_some_and(|n| n <= DENSE_Q_MAX);
        Self {
            l,
            data: vec![0.0; if dense { l * l } else { 2 * l }],
            have: vec![false; if dense { l } else { 0 }],
            dense,
        }
    }

    /// Make row `i` available to [`Self::get`] in `slot` (0 or 1).
    fn fetch(&mut self, q: &mut dyn QMatrix, i: usize, slot: usize) {
        let l = self.l;
        if !self.dense {
            q.row(i, &mut self.data[slot * l..(slot + 1) * l]);
        } else if !self.have[i] {
            q.row(i, &mut self.data[i * l..(i + 1) * l]);
            self.have[i] = true;
        }
    }

    /// Row `i`, fetched last into `slot`.
    fn get(&self, i: usize, slot: usize) -> &[f64] {
        let s = if self.dense { i } else { slot };
        &self.data[s * self.l..(s + 1) * self.l]
    }
}

/// The solution of one binary sub-problem.
#[derive(Debug, Clone)]
pub(crate) struct SmoSolution {
    /// Dual variables, `0 ≤ α ≤ C`.
    pub alpha: Vec<f64>,
    /// Offset: `f(x) = Σ y_i α_i k(x_i, x) - rho`.
    pub rho: f64,
    /// Iterations run.
    pub n_iter: usize,
    /// False when `max_iter` stopped the solver before the stopping tolerance was met.
    pub converged: bool,
}

/// Solve the C-SVC dual for labels `y` (±1) with box `C`, stopping tolerance `eps`
/// (maximal violating pair gap, libsvm's `-e`) and at most `max_iter` iterations.
///
/// Complexity: O(l) per iteration plus two rows of `Q`.
pub(crate) fn solve(
    q: &mut dyn QMatrix,
    y: &[f64],
    c: f64,
    eps: f64,
    max_iter: usize,
) -> SmoSolution {
    pulp::Arch::new().dispatch(Solve {
        q,
        y,
        c,
        eps,
        max_iter,
    })
}

/// [`solve`] as one SIMD-dispatched operation (AVX2 + FMA where the CPU has them): the two
/// working-set scans run in vector lanes, the rest is the same scalar arithmetic.
struct Solve<'a, 'q> {
    q: &'a mut (dyn QMatrix + 'q),
    y: &'a [f64],
    c: f64,
    eps: f64,
    max_iter: usize,
}

impl pulp::WithSimd for Solve<'_, '_> {
    type Output = SmoSolution;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> SmoSolution {
        let Solve {
            q,
            y,
            c,
            eps,
            max_iter,
        } = self;
        solve_in(simd, q, y, c, eps, max_iter)
    }
}

/// `[0, 1, …, lanes - 1]` and `lanes` as vectors (lane indices as exact small floats).
#[inline(always)]
fn lane_indices<S: pulp::Simd>(simd: S) -> (S::f64s, S::f64s) {
    let lanes = core::mem::size_of::<S::f64s>() / core::mem::size_of::<f64>();
    let mut idx = [0.0f64; 16];
    for (i, v) in idx.iter_mut().enumerate() {
        *v = i as f64;
    }
    (
        simd.partial_load_f64s(&idx[..lanes]),
        simd.splat_f64s(lanes as f64),
    )
}

/// libsvm's first choice: `i = argmax { -y_t G_t : t ∈ I_up }` with
/// `I_up = {y_t = +1, α_t < C} ∪ {y_t = -1, α_t > 0}`, the last index among equal values
/// (a sequential scan with `≥`); `None` when `I_up` is empty. Runs in vector lanes, each
/// keeping its own best value and index, then takes the best of the lanes with the same
/// tie rule, so it picks the index the sequential scan picks.
#[inline(always)]
fn select_i<S: pulp::Simd>(
    simd: S,
    y: &[f64],
    alpha: &[f64],
    grad: &[f64],
    c: f64,
) -> Option<usize> {
    let (yh, yt) = S::as_simd_f64s(y);
    let (ah, at) = S::as_simd_f64s(alpha);
    let (gh, gt) = S::as_simd_f64s(grad);
    let (zero, cv) = (simd.splat_f64s(0.0), simd.splat_f64s(c));
    let ninf = simd.splat_f64s(f64::NEG_INFINITY);
    let (mut idx, step) = lane_indices(simd);
    let (mut best, mut best_idx) = (ninf, simd.splat_f64s(-1.0));
    for ((&yv, &av), &gv) in yh.iter().zip(ah).zip(gh) {
        let pos = simd.greater_than_f64s(yv, zero);
        let up = simd.or_m64s(
            simd.and_m64s(pos, simd.less_than_f64s(av, cv)),
            simd.and_m64s(simd.not_m64s(pos), simd.greater_than_f64s(av, zero)),
        );
        // -y·G (y = ±1: an exact sign change)
        let v = simd.select_f64s(up, simd.neg_f64s(simd.mul_f64s(yv, gv)), ninf);
        let take = simd.greater_than_or_equal_f64s(v, best);
        best = simd.select_f64s(take, v, best);
        best_idx = simd.select_f64s(take, idx, best_idx);
        idx = simd.add_f64s(idx, step);
    }
    let mut gmax = simd.reduce_max_f64s(best);
    let at_max = simd.equal_f64s(best, simd.splat_f64s(gmax));
    let lane_best = simd.reduce_max_f64s(simd.select_f64s(at_max, best_idx, simd.splat_f64s(-1.0)));
    let mut found = (gmax > f64::NEG_INFINITY).then_some(lane_best as usize);
    // the tail (indices after every vector's) continues the sequential scan
    let base = y.len() - yt.len();
    for (t, ((&yv, &av), &gv)) in yt.iter().zip(at).zip(gt).enumerate() {
        let up = if yv > 0.0 { av < c } else { av > 0.0 };
        let v = -(yv * gv);
        if up && v >= gmax {
            gmax = v;
            found = Some(base + t);
        }
    }
    found
}

/// libsvm's second choice (Fan, Chen & Lin's second-order rule) for the first choice `i`
/// with `gmax = -y_i G_i`: `j = argmin { -(gmax + y_t G_t)² / a_it : t ∈ I_low,
/// gmax + y_t G_t > 0 }` with `a_it = Q_ii + Q_tt - 2 y_i y_t Q_it` (`TAU` when not
/// positive) and `I_low = {y_t = +1, α_t > 0} ∪ {y_t = -1, α_t < C}`, the last index among
/// equal values (a sequential scan with `≤`); also `max { y_t G_t : t ∈ I_low }` for the
/// stopping rule. The same arithmetic as the scalar scan, in vector lanes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn select_j<S: pulp::Simd>(
    simd: S,
    y: &[f64],
    alpha: &[f64],
    grad: &[f64],
    qd: &[f64],
    qi: &[f64],
    c: f64,
    (i, gmax): (usize, f64),
) -> (f64, Option<usize>) {
    let l = y.len();
    let (y, alpha, grad, qd, qi) = (&y[..l], &alpha[..l], &grad[..l], &qd[..l], &qi[..l]);
    // 2·y_i·Q_it is computed as (2 y_i)·Q_it, then signed by -y_t (exact), as the scalar
    // `qd_i + qd_t ∓ 2 y_i Q_it`
    let (two_yi, qdi) = (2.0 * y[i], qd[i]);
    let (yh, yt) = S::as_simd_f64s(y);
    let (ah, at) = S::as_simd_f64s(alpha);
    let (gh, gt) = S::as_simd_f64s(grad);
    let (dh, dt) = S::as_simd_f64s(qd);
    let (qh, qt) = S::as_simd_f64s(qi);
    let (zero, cv) = (simd.splat_f64s(0.0), simd.splat_f64s(c));
    let (tau, inf) = (simd.splat_f64s(TAU), simd.splat_f64s(f64::INFINITY));
    let (gmax_v, two_yi_v, qdi_v) = (
        simd.splat_f64s(gmax),
        simd.splat_f64s(two_yi),
        simd.splat_f64s(qdi),
    );
    let (mut idx, step) = lane_indices(simd);
    let mut gmax2 = simd.splat_f64s(f64::NEG_INFINITY);
    let (mut best, mut best_idx) = (inf, simd.splat_f64s(-1.0));
    let lanes = yh.iter().zip(ah).zip(gh).zip(dh).zip(qh);
    for ((((&yv, &av), &gv), &dv), &qv) in lanes {
        let pos = simd.greater_than_f64s(yv, zero);
        let low = simd.or_m64s(
            simd.and_m64s(pos, simd.greater_than_f64s(av, zero)),
            simd.and_m64s(simd.not_m64s(pos), simd.less_than_f64s(av, cv)),
        );
        let w = simd.mul_f64s(yv, gv); // y·G, exact
        gmax2 = simd.select_f64s(low, simd.max_f64s(gmax2, w), gmax2);
        let gd = simd.add_f64s(gmax_v, w);
        let cand = simd.and_m64s(low, simd.greater_than_f64s(gd, zero));
        let t = simd.mul_f64s(two_yi_v, qv);
        let quad = simd.add_f64s(
            simd.add_f64s(qdi_v, dv),
            simd.mul_f64s(t, simd.neg_f64s(yv)),
        );
        let quad = simd.select_f64s(simd.greater_than_f64s(quad, zero), quad, tau);
        let obj = simd.div_f64s(simd.neg_f64s(simd.mul_f64s(gd, gd)), quad);
        let obj = simd.select_f64s(cand, obj, inf);
        let take = simd.less_than_or_equal_f64s(obj, best);
        best = simd.select_f64s(take, obj, best);
        best_idx = simd.select_f64s(take, idx, best_idx);
        idx = simd.add_f64s(idx, step);
    }
    let mut g2 = simd.reduce_max_f64s(gmax2);
    let mut obj_min = simd.reduce_min_f64s(best);
    let at_min = simd.equal_f64s(best, simd.splat_f64s(obj_min));
    let lane_best = simd.reduce_max_f64s(simd.select_f64s(at_min, best_idx, simd.splat_f64s(-1.0)));
    let mut found = (obj_min < f64::INFINITY).then_some(lane_best as usize);
    let base = l - yt.len();
    let tail = yt.iter().zip(at).zip(gt).zip(dt).zip(qt).enumerate();
    for (t, ((((&yv, &av), &gv), &dv), &qv)) in tail {
        let low = if yv > 0.0 { av > 0.0 } else { av < c };
        if !low {
            continue;
        }
        let w = yv * gv;
        if w >= g2 {
            g2 = w;
        }
        let gd = gmax + w;
        if gd > 0.0 {
            let quad = (qdi + dv) + (two_yi * qv) * -yv;
            let obj = -(gd * gd) / if quad > 0.0 { quad } else { TAU };
            if obj <= obj_min {
                obj_min = obj;
                found = Some(base + t);
            }
        }
    }
    (g2, found)
}

#[inline(always)]
fn solve_in<S: pulp::Simd>(
    simd: S,
    q: &mut dyn QMatrix,
    y: &[f64],
    c: f64,
    eps: f64,
    max_iter: usize,
) -> SmoSolution {
    let l = y.len();
    let qd = q.diag();
    let mut alpha = vec![0.0; l];
    let mut grad = vec![-1.0; l]; // G = Qα + p with p = -e and α = 0
    let mut rows = QRows::new(l);
    let upper = |a: f64| a >= c;
    let lower = |a: f64| a <= 0.0;
    let mut iter = 0;
    let mut converged = false;
    while iter < max_iter {
        // --- select i: maximal violation among I_up
        let Some(i) = select_i(simd, y, &alpha, &grad, c) else {
            converged = true;
            break;
        };
        let gmax = -(y[i] * grad[i]);
        rows.fetch(q, i, 0);
        // --- select j: second-order gain among I_low
        let (gmax2, gmin_idx) = select_j(simd, y, &alpha, &grad, &qd, rows.get(i, 0), c, (i, gmax));
        let j = match gmin_idx {
            Some(j) if gmax + gmax2 >= eps => j,
            _ => {
                converged = true;
                break;
            }
        };
        iter += 1;
        rows.fetch(q, j, 1);
        let (qi, qj) = (rows.get(i, 0), rows.get(j, 1));

        // --- update the pair analytically, clipped to the box
        let (old_ai, old_aj) = (alpha[i], alpha[j]);
        if y[i] != y[j] {
            let mut quad = qd[i] + qd[j] + 2.0 * qi[j];
            if quad <= 0.0 {
                quad = TAU;
            }
            let delta = (-grad[i] - grad[j]) / quad;
            let diff = alpha[i] - alpha[j];
            alpha[i] += delta;
            alpha[j] += delta;
            if diff > 0.0 {
                if alpha[j] < 0.0 {
                    alpha[j] = 0.0;
                    alpha[i] = diff;
                }
            } else if alpha[i] < 0.0 {
                alpha[i] = 0.0;
                alpha[j] = -diff;
            }
            if diff > 0.0 {
                // C_i - C_j = 0 here
                if alpha[i] > c {
                    alpha[i] = c;
                    alpha[j] = c - diff;
                }
            } else if alpha[j] > c {
                alpha[j] = c;
                alpha[i] = c + diff;
            }
        } else {
            let mut quad = qd[i] + qd[j] - 2.0 * qi[j];
            if quad <= 0.0 {
                quad = TAU;
            }
            let delta = (grad[i] - grad[j]) / quad;
            let sum = alpha[i] + alpha[j];
            alpha[i] -= delta;
            alpha[j] += delta;
            if sum > c {
                if alpha[i] > c {
                    alpha[i] = c;
                    alpha[j] = sum - c;
                }
            } else if alpha[j] < 0.0 {
                alpha[j] = 0.0;
                alpha[i] = sum;
            }
            if sum > c {
                if alpha[j] > c {
                    alpha[j] = c;
                    alpha[i] = sum - c;
                }
            } else if alpha[i] < 0.0 {
                alpha[i] = 0.0;
                alpha[j] = sum;
            }
        }
        let dai = alpha[i] - old_ai;
        let daj = alpha[j] - old_aj;
        for ((g, &a), &b) in grad.iter_mut().zip(qi).zip(qj) {
            *g += a * dai + b * daj;
        }
    }

    // --- rho: average of y_i G_i over free variables, else the middle of the feasible range
    let mut ub = f64::INFINITY;
    let mut lb = f64::NEG_INFINITY;
    let mut sum_free = 0.0;
    let mut n_free = 0usize;
    for t in 0..l {
        let yg = y[t] * grad[t];
        if upper(alpha[t]) {
            if y[t] < 0.0 {
                ub = ub.min(yg);
            } else {
                lb = lb.max(yg);
            }
        } else if lower(alpha[t]) {
            if y[t] > 0.0 {
                ub = ub.min(yg);
            } else {
                lb = lb.max(yg);
            }
        } else {
            n_free += 1;
            sum_free += yg;
        }
    }
    let rho = if n_free > 0 {
        sum_free / n_free as f64
    } else {
        (ub + lb) / 2.0
    };
    SmoSolution {
        alpha,
        rho,
        n_iter: iter,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ndarray::array;

    #[test]
    fn two_points_give_the_textbook_solution() {
        // x = ±1 on a line, linear kernel: w = 1, b = 0, alpha = 0.5 each (C large)
        let x = array![[1.0], [-1.0]];
        let gram = FittedKernel::Linear.matrix(x.view(), x.view());
        let y = [1.0, -1.0];
        let idx = [0, 1];
        let mut q = GramQ {
            gram: &gram,
            idx: &idx,
            y: &y,
        };
        let s = solve(&mut q, &y, 10.0, 1e-3, 1000);
        assert!(s.converged);
        assert_abs_diff_eq!(s.alpha[0], 0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(s.alpha[1], 0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(s.rho, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn cached_and_full_gram_agree() {
        let x = array![
            [0.0, 1.0],
            [1.0, 0.5],
            [2.0, 2.0],
            [3.0, 1.0],
            [0.5, 3.0],
            [2.5, 0.0]
        ];
        let y = [1.0, 1.0, -1.0, -1.0, 1.0, -1.0];
        let k = FittedKernel::Rbf { gamma: 0.5 };
        let gram = k.matrix(x.view(), x.view());
        let idx: Vec<usize> = (0..6).collect();
        let mut full = GramQ {
            gram: &gram,
            idx: &idx,
            y: &y,
        };
        let a = solve(&mut full, &y, 1.0, 1e-3, 10_000);
        let mut cached = CachedQ::new(x.view(), k, &y, 2);
        let b = solve(&mut cached, &y, 1.0, 1e-3, 10_000);
        assert_eq!(a.n_iter, b.n_iter);
        for (p, q) in a.alpha.iter().zip(&b.alpha) {
            assert_abs_diff_eq!(p, q, epsilon = 1e-12);
        }
        // the equality constraint holds
        let s: f64 = a.alpha.iter().zip(&y).map(|(a, y)| a * y).sum();
        assert_abs_diff_eq!(s, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn max_iter_is_reported() {
        let x = array![[0.0], [1.0], [2.0], [3.0]];
        let y = [1.0, -1.0, 1.0, -1.0];
        let gram = FittedKernel::Rbf { gamma: 1.0 }.matrix(x.view(), x.view());
        let idx = [0, 1, 2, 3];
        let mut q = GramQ {
            gram: &gram,
            idx: &idx,
            y: &y,
        };
        let s = solve(&mut q, &y, 100.0, 1e-9, 1);
        assert_eq!(s.n_iter, 1);
        assert!(!s.converged);
    }
}
