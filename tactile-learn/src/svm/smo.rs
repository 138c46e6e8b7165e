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
    let l = y.len();
    let qd = q.diag();
    let mut alpha = vec![0.0; l];
    let mut grad = vec![-1.0; l]; // G = Qα + p with p = -e and α = 0
    let mut qi = vec![0.0; l];
    let mut qj = vec![0.0; l];
    let upper = |a: f64| a >= c;
    let lower = |a: f64| a <= 0.0;
    let mut iter = 0;
    let mut converged = false;
    while iter < max_iter {
        // --- select i: maximal violation among I_up
        let mut gmax = f64::NEG_INFINITY;
        let mut gmax_idx: Option<usize> = None;
        for t in 0..l {
            if y[t] > 0.0 {
                if !upper(alpha[t]) && -grad[t] >= gmax {
                    gmax = -grad[t];
                    gmax_idx = Some(t);
                }
            } else if !lower(alpha[t]) && grad[t] >= gmax {
                gmax = grad[t];
                gmax_idx = Some(t);
            }
        }
        let Some(i) = gmax_idx else {
            converged = true;
            break;
        };
        q.row(i, &mut qi);
        // --- select j: second-order gain among I_low
        let mut gmax2 = f64::NEG_INFINITY;
        let mut gmin_idx: Option<usize> = None;
        let mut obj_diff_min = f64::INFINITY;
        for j in 0..l {
            if y[j] > 0.0 {
                if !lower(alpha[j]) {
                    let grad_diff = gmax + grad[j];
                    if grad[j] >= gmax2 {
                        gmax2 = grad[j];
                    }
                    if grad_diff > 0.0 {
                        let quad = qd[i] + qd[j] - 2.0 * y[i] * qi[j];
                        let obj = -(grad_diff * grad_diff) / if quad > 0.0 { quad } else { TAU };
                        if obj <= obj_diff_min {
                            gmin_idx = Some(j);
                            obj_diff_min = obj;
                        }
                    }
                }
            } else if !upper(alpha[j]) {
                let grad_diff = gmax - grad[j];
                if -grad[j] >= gmax2 {
                    gmax2 = -grad[j];
                }
                if grad_diff > 0.0 {
                    let quad = qd[i] + qd[j] + 2.0 * y[i] * qi[j];
                    let obj = -(grad_diff * grad_diff) / if quad > 0.0 { quad } else { TAU };
                    if obj <= obj_diff_min {
                        gmin_idx = Some(j);
                        obj_diff_min = obj;
                    }
                }
            }
        }
        let j = match gmin_idx {
            Some(j) if gmax + gmax2 >= eps => j,
            _ => {
                converged = true;
                break;
            }
        };
        iter += 1;
        q.row(j, &mut qj);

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
        for ((g, &a), &b) in grad.iter_mut().zip(&qi).zip(&qj) {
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
