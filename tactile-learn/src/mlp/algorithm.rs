//! Training ([`Mlp`] as a [`Classifier`]: Adam on mini-batches, restarts) and the fitted
//! network [`FittedMlp`].
//!
//! A training run keeps all parameters in one flat vector `[w1 | b1 | w2 | b2]` (row-major
//! `d × h`, `h`, `h × k`, `k`) with gradients and Adam moments in the same layout, so the
//! Adam update is one pass, and it allocates nothing per step. The five products of a step
//! go through faer (`crate::linalg::gemm`: its AVX-512 or AVX2 kernels, chosen at run
//! time); everything around them (bias + activation, softmax with a vectorizable `exp`,
//! loss, output deltas, activation derivative + bias gradient, Adam) runs inside one
//! [`pulp`] SIMD context per training run, so it is compiled for AVX-512 or AVX2 + FMA
//! where the CPU has them (scalar code elsewhere) and never executes legacy-SSE code
//! between faer's vector kernels (see `linalg` for why that matters on AVX-512 machines).
//! The Adam pass over the weights is written with pulp's vectors (its square root and
//! division are most of the element-wise time) in the scalar loop's operation order, so
//! the lane count never changes a weight.

use ndarray::{Array1, Array2, ArrayView2, ArrayViewMut2};
use pulp::{Simd, WithSimd};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use tactile_core::{
    Classifier, FittedClassifier, Result, ScoreKind, Scores, check_fit_input, check_predict_input,
};

use super::hyperparams::{Activation, Loss, Mlp, MlpParams, Output};
use crate::linalg::gemm;
use crate::vmath::exp_nonpositive;

/// A contiguous row-major `rows × cols` matrix in a slice.
#[derive(Clone, Copy, Debug)]
struct Mat<'a> {
    data: &'a [f64],
    rows: usize,
    cols: usize,
}

impl<'a> Mat<'a> {
    fn new(data: &'a [f64], rows: usize, cols: usize) -> Self {
        Self {
            data: &data[..rows * cols],
            rows,
            cols,
        }
    }

    fn row(&self, i: usize) -> &'a [f64] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    fn view(self) -> ArrayView2<'a, f64> {
        ArrayView2::from_shape((self.rows, self.cols), self.data)
            .unwrap_or_else(|_| unreachable!("rows · cols values"))
    }
}

/// `c ← a·b` (`c` contiguous, `a.rows × b.cols`) through the shared faer product.
#[inline(always)]
fn gemm_nn(a: Mat<'_>, b: Mat<'_>, c: &mut [f64]) {
    product(a.view(), b.view(), c);
}

/// `c ← aᵀ·b` (`c` contiguous, `a.cols × b.cols`) through the shared faer product.
#[inline(always)]
fn gemm_tn(a: Mat<'_>, b: Mat<'_>, c: &mut [f64]) {
    product(a.view().reversed_axes(), b.view(), c);
}

#[inline(always)]
fn product(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>, c: &mut [f64]) {
    let (r, k) = (a.nrows(), b.ncols());
    let mut cv = ArrayViewMut2::from_shape((r, k), &mut c[..r * k])
        .unwrap_or_else(|_| unreachable!("rows · cols values"));
    gemm(a, b, &mut cv);
}

/// Weights of the network: `hidden = act(x·w1 + b1)`, `out = output(hidden·w2 + b2)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Net {
    w1: Array2<f64>,
    b1: Array1<f64>,
    w2: Array2<f64>,
    b2: Array1<f64>,
}

impl Net {
    /// Glorot-uniform like scikit-learn: bound `sqrt(f / (fan_in + fan_out))` with `f = 2`
    /// for the logistic activation and 6 otherwise, for weights and biases alike.
    fn glorot(d: usize, h: usize, k: usize, act: Activation, rng: &mut ChaCha8Rng) -> Self {
        let f = if act == Activation::Logistic {
            2.0
        } else {
            6.0
        };
        let b1 = (f / (d + h) as f64).sqrt();
        let b2 = (f / (h + k) as f64).sqrt();
        let mut u = |b: f64| rng.random_range(-b..b);
        let w1 = Array2::from_shape_simple_fn((d, h), || u(b1));
        let bias1 = Array1::from_shape_simple_fn(h, || u(b1));
        let w2 = Array2::from_shape_simple_fn((h, k), || u(b2));
        let bias2 = Array1::from_shape_simple_fn(k, || u(b2));
        Self {
            w1,
            b1: bias1,
            w2,
            b2: bias2,
        }
    }
}

/// Where the four parameter blocks sit in a flat vector `[w1 | b1 | w2 | b2]`.
#[derive(Debug, Clone, Copy)]
struct Shape {
    d: usize,
    h: usize,
    k: usize,
}

/// The four blocks of a flat parameter (or gradient, or moment) vector.
struct Blocks<T> {
    w1: T,
    b1: T,
    w2: T,
    b2: T,
}

impl Shape {
    fn len(self) -> usize {
        self.d * self.h + self.h + self.h * self.k + self.k
    }

    fn split(self, v: &[f64]) -> Blocks<&[f64]> {
        let (w1, rest) = v.split_at(self.d * self.h);
        let (b1, rest) = rest.split_at(self.h);
        let (w2, b2) = rest.split_at(self.h * self.k);
        Blocks { w1, b1, w2, b2 }
    }

    fn split_mut(self, v: &mut [f64]) -> Blocks<&mut [f64]> {
        let (w1, rest) = v.split_at_mut(self.d * self.h);
        let (b1, rest) = rest.split_at_mut(self.h);
        let (w2, b2) = rest.split_at_mut(self.h * self.k);
        Blocks { w1, b1, w2, b2 }
    }

    fn flatten(self, net: &Net) -> Vec<f64> {
        // `iter()` walks row-major order whatever the memory layout
        let mut v = Vec::with_capacity(self.len());
        v.extend(net.w1.iter());
        v.extend(net.b1.iter());
        v.extend(net.w2.iter());
        v.extend(net.b2.iter());
        v
    }

    fn to_net(self, v: &[f64]) -> Net {
        let b = self.split(v);
        Net {
            w1: Array2::from_shape_vec((self.d, self.h), b.w1.to_vec())
                .unwrap_or_else(|_| unreachable!("w1 block has d·h values")),
            b1: Array1::from(b.b1.to_vec()),
            w2: Array2::from_shape_vec((self.h, self.k), b.w2.to_vec())
                .unwrap_or_else(|_| unreachable!("w2 block has h·k values")),
            b2: Array1::from(b.b2.to_vec()),
        }
    }
}

/// `Σ v²` in eight interleaved partial sums (a fixed order on every machine).
#[inline(always)]
fn sum_sq(v: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = v.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..8 {
            acc[l] += c[l] * c[l];
        }
    }
    for (l, x) in rest.iter().enumerate() {
        acc[l] += x * x;
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]))
}

/// `z ← act(z + b)` for every row of `z` (rows × `b.len()`).
#[inline(always)]
fn bias_activate(act: Activation, z: &mut [f64], b: &[f64]) {
    #[inline(always)]
    fn each(z: &mut [f64], b: &[f64], f: impl Fn(f64) -> f64) {
        for row in z.chunks_exact_mut(b.len()) {
            for (v, &b) in row.iter_mut().zip(b) {
                *v = f(*v + b);
            }
        }
    }
    match act {
        Activation::Relu => each(z, b, |v| v.max(0.0)),
        Activation::Tanh => each(z, b, f64::tanh),
        Activation::Logistic => each(z, b, |v| 1.0 / (1.0 + (-v).exp())),
    }
}

/// `z ← output(z + b)` for every row of `z` (rows × `b.len()`).
///
/// The softmax runs in three passes over the block (bias and row maximum; `exp` of every
/// value; row sums and division) rather than row by row: rows are as short as the number
/// of classes (10 in paper 1), too short for vectors, while the middle pass over the whole
/// contiguous block vectorizes fully. Each value sees the same operations in the same
/// order as in a row-by-row loop.
#[inline(always)]
fn bias_output(out: Output, z: &mut [f64], b: &[f64]) {
    let k = b.len();
    match out {
        Output::Identity | Output::Sigmoid => {
            for row in z.chunks_exact_mut(k) {
                for (v, &b) in row.iter_mut().zip(b) {
                    *v += b;
                }
                if let Output::Sigmoid = out {
                    row.iter_mut().for_each(|v| *v = 1.0 / (1.0 + (-*v).exp()));
                }
            }
        }
        Output::Softmax => {
            for row in z.chunks_exact_mut(k) {
                for (v, &b) in row.iter_mut().zip(b) {
                    *v += b;
                }
                let m = row.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
                row.iter_mut().for_each(|v| *v -= m);
            }
            z.iter_mut().for_each(|v| *v = exp_nonpositive(*v));
            for row in z.chunks_exact_mut(k) {
                let s = row.iter().fold(0.0, |s, &v| s + v);
                row.iter_mut().for_each(|v| *v /= s);
            }
        }
    }
}

/// Forward pass of `x` (rows × d) into `hidden` (rows × h) and `out` (rows × k).
#[inline(always)]
fn forward(
    shape: Shape,
    act: Activation,
    output: Output,
    theta: &[f64],
    x: Mat<'_>,
    hidden: &mut [f64],
    out: &mut [f64],
) {
    let Shape { d, h, k } = shape;
    let m = x.rows;
    let (hidden, out) = (&mut hidden[..m * h], &mut out[..m * k]);
    let p = shape.split(theta);
    gemm_nn(x, Mat::new(p.w1, d, h), hidden);
    bias_activate(act, hidden, p.b1);
    gemm_nn(Mat::new(hidden, m, h), Mat::new(p.w2, h, k), out);
    bias_output(output, out, p.b2);
}

/// Data loss (without the L2 term) of outputs `o` (rows × k) against the classes `y`
/// (one-hot targets), summed over the rows.
#[inline(always)]
fn data_loss_sum(loss: Loss, o: &[f64], k: usize, y: &[usize]) -> f64 {
    match loss {
        Loss::CrossEntropy => {
            let eps = f64::EPSILON;
            o.chunks_exact(k).zip(y).fold(0.0, |acc, (row, &c)| {
                acc - row[c].clamp(eps, 1.0 - eps).ln()
            })
        }
        Loss::LeastSquares => {
            let mut acc = 0.0;
            for (row, &c) in o.chunks_exact(k).zip(y) {
                for (j, &p) in row.iter().enumerate() {
                    let e = p - f64::from(u8::from(j == c));
                    acc += e * e;
                }
            }
            0.5 * acc
        }
    }
}

/// Output deltas of a batch of `mf` rows, already divided by `mf`, into `d2`.
#[inline(always)]
fn output_deltas(p: &MlpParams, out: &[f64], k: usize, y: &[usize], d2: &mut [f64], mf: f64) {
    let rows = out.chunks_exact(k).zip(d2.chunks_exact_mut(k)).zip(y);
    let t = |j: usize, c: usize| f64::from(u8::from(j == c));
    match (p.loss, p.output) {
        (Loss::CrossEntropy, _) | (Loss::LeastSquares, Output::Identity) => {
            for ((o, d), &c) in rows {
                for (j, (d, &o)) in d.iter_mut().zip(o).enumerate() {
                    *d = (o - t(j, c)) / mf;
                }
            }
        }
        (Loss::LeastSquares, Output::Sigmoid) => {
            for ((o, d), &c) in rows {
                for (j, (d, &o)) in d.iter_mut().zip(o).enumerate() {
                    *d = (o - t(j, c)) * o * (1.0 - o) / mf;
                }
            }
        }
        (Loss::LeastSquares, Output::Softmax) => {
            for ((o, d), &c) in rows {
                let dot: f64 = o
                    .iter()
                    .enumerate()
                    .fold(0.0, |a, (j, &o)| a + (o - t(j, c)) * o);
                for (j, (d, &o)) in d.iter_mut().zip(o).enumerate() {
                    *d = o * ((o - t(j, c)) - dot) / mf;
                }
            }
        }
    }
}

/// `d ← d · act'(a)` for the hidden deltas `d` and activations `a` (rows × `db.len()`),
/// and `db ← Σ_rows d` (the bias gradient), in one pass.
#[inline(always)]
fn backprop_activation(act: Activation, d: &mut [f64], a: &[f64], db: &mut [f64]) {
    #[inline(always)]
    fn each(d: &mut [f64], a: &[f64], db: &mut [f64], f: impl Fn(f64, f64) -> f64) {
        db.fill(0.0);
        let h = db.len();
        for (dr, ar) in d.chunks_exact_mut(h).zip(a.chunks_exact(h)) {
            for ((d, &a), g) in dr.iter_mut().zip(ar).zip(db.iter_mut()) {
                *d = f(*d, a);
                *g += *d;
            }
        }
    }
    match act {
        // branch-free: the sign of a hidden unit is a coin flip to the predictor
        // (as a bit mask, so the store is a plain one, not a masked store of the zeros)
        Activation::Relu => each(d, a, db, |d, a| {
            f64::from_bits(d.to_bits() & u64::from(a > 0.0).wrapping_neg())
        }),
        Activation::Tanh => each(d, a, db, |d, a| d * (1.0 - a * a)),
        Activation::Logistic => each(d, a, db, |d, a| d * (a * (1.0 - a))),
    }
}

struct AdamStep {
    beta1: f64,
    beta2: f64,
    lr_t: f64,
    eps: f64,
}

impl AdamStep {
    /// One Adam update `θ ← θ - lr_t · m / (√v + ε)` of a block of biases.
    #[inline(always)]
    fn apply(&self, p: &mut [f64], g: &[f64], m: &mut [f64], v: &mut [f64]) {
        for (((p, &g), m), v) in p.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
            self.update(p, g, m, v);
        }
    }

    /// One Adam update of a block of weights with the L2 term folded in (gradient
    /// `g + reg · θ`), returning `Σ θ²` of the updated block in [`sum_sq`]'s order (the
    /// next batch's L2 loss), so the block is read once per step.
    ///
    /// Written with `S`'s vectors: the same IEEE operations in the same order as
    /// [`AdamStep::update`] element by element (no fused multiply-add), so the weights are
    /// those of the scalar loop on every machine; the eight partial sums of `Σ θ²` are
    /// `8 / lanes` vectors.
    #[inline(always)]
    fn apply_l2<S: Simd>(
        &self,
        simd: S,
        p: &mut [f64],
        g: &[f64],
        m: &mut [f64],
        v: &mut [f64],
        reg: f64,
    ) -> f64 {
        let lanes = crate::linalg::f64_lanes::<S>();
        let full = p.len() / 8 * 8;
        let mut acc = [0.0f64; 8];
        if lanes > 1 && 8 % lanes == 0 {
            let (ph, pt) = p.split_at_mut(full);
            let (gh, gt) = g.split_at(full);
            let (mh, mt) = m.split_at_mut(full);
            let (vh, vt) = v.split_at_mut(full);
            let (pv, _) = S::as_mut_simd_f64s(ph);
            let (gv, _) = S::as_simd_f64s(gh);
            let (mv, _) = S::as_mut_simd_f64s(mh);
            let (vv, _) = S::as_mut_simd_f64s(vh);
            let splat = |x: f64| simd.splat_f64s(x);
            let (b1, c1) = (splat(self.beta1), splat(1.0 - self.beta1));
            let (b2, c2) = (splat(self.beta2), splat(1.0 - self.beta2));
            let (lr, eps, regv) = (splat(self.lr_t), splat(self.eps), splat(reg));
            // vector j of every 8 values holds partial sums j·lanes .. (j+1)·lanes
            let per8 = 8 / lanes;
            let mut sums = [splat(0.0); 8];
            let quads = pv.iter_mut().zip(gv).zip(mv.iter_mut()).zip(vv.iter_mut());
            for (i, (((p, &g), m), v)) in quads.enumerate() {
                let gl = simd.add_f64s(g, simd.mul_f64s(regv, *p));
                *m = simd.add_f64s(simd.mul_f64s(b1, *m), simd.mul_f64s(c1, gl));
                *v = simd.add_f64s(
                    simd.mul_f64s(b2, *v),
                    simd.mul_f64s(simd.mul_f64s(c2, gl), gl),
                );
                let step = simd.div_f64s(
                    simd.mul_f64s(lr, *m),
                    simd.add_f64s(simd.sqrt_f64s(*v), eps),
                );
                *p = simd.sub_f64s(*p, step);
                let j = i % per8;
                sums[j] = simd.add_f64s(sums[j], simd.mul_f64s(*p, *p));
            }
            for (j, s) in sums.iter().take(per8).enumerate() {
                let mut lane = [0.0f64; 8];
                simd.partial_store_f64s(&mut lane[..lanes], *s);
                acc[j * lanes..(j + 1) * lanes].copy_from_slice(&lane[..lanes]);
            }
            let rest = pt.iter_mut().zip(gt).zip(mt.iter_mut()).zip(vt.iter_mut());
            for (l, (((p, &g), m), v)) in rest.enumerate() {
                let g = g + reg * *p;
                self.update(p, g, m, v);
                acc[l] += *p * *p;
            }
        } else {
            for (i, (((p, &g), m), v)) in p
                .iter_mut()
                .zip(g)
                .zip(m.iter_mut())
                .zip(v.iter_mut())
                .enumerate()
            {
                let g = g + reg * *p;
                self.update(p, g, m, v);
                acc[i % 8] += *p * *p;
            }
        }
        ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]))
    }

    #[inline(always)]
    fn update(&self, p: &mut f64, g: f64, m: &mut f64, v: &mut f64) {
        let (b1, b2) = (self.beta1, self.beta2);
        *m = b1 * *m + (1.0 - b1) * g;
        *v = b2 * *v + (1.0 - b2) * g * g;
        *p -= self.lr_t * *m / (v.sqrt() + self.eps);
    }
}

/// One training run from one initialisation.
struct Run {
    net: Net,
    loss_curve: Vec<f64>,
    converged: bool,
    final_loss: f64,
}

/// A training run as one SIMD-dispatched operation: `x` (n × d, contiguous rows), the
/// class index of every row, `k` classes.
struct Train<'a> {
    p: &'a MlpParams,
    x: Mat<'a>,
    y: &'a [usize],
    k: usize,
    seed: u64,
}

impl WithSimd for Train<'_> {
    type Output = Run;

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Run {
        let Train { p, x, y, k, seed } = self;
        let (n, d) = (x.rows, x.cols);
        let h = p.hidden;
        let shape = Shape { d, h, k };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut theta = shape.flatten(&Net::glorot(d, h, k, p.activation, &mut rng));
        let bs = p.batch_size.unwrap_or(200).min(n);
        // reusable buffers of the run: no allocation per step
        let mut xb = vec![0.0; bs * d];
        let mut yb = vec![0usize; bs];
        let mut hidden = vec![0.0; bs * h];
        let mut out = vec![0.0; bs * k];
        let mut d2 = vec![0.0; bs * k];
        let mut d1 = vec![0.0; bs * h];
        let mut grad = vec![0.0; shape.len()];
        let mut m1 = vec![0.0; shape.len()];
        let mut m2 = vec![0.0; shape.len()];

        let mut order: Vec<usize> = (0..n).collect();
        // Σ W² of the current weights (the L2 loss), then from every Adam step
        let par = shape.split(&theta);
        let mut sq = sum_sq(par.w1) + sum_sq(par.w2);
        let mut t = 0i32;
        let mut best = f64::INFINITY;
        let mut no_improve = 0usize;
        let mut loss_curve = Vec::new();
        let mut converged = false;
        for _epoch in 0..p.max_iter {
            if p.shuffle {
                order.shuffle(&mut rng);
            }
            let mut acc = 0.0;
            for chunk in order.chunks(bs) {
                let m = chunk.len();
                let mf = m as f64;
                for ((dst, yi), &i) in xb.chunks_exact_mut(d).zip(&mut yb).zip(chunk) {
                    dst.copy_from_slice(x.row(i));
                    *yi = y[i];
                }
                let (xbm, ybm) = (Mat::new(&xb[..m * d], m, d), &yb[..m]);
                let (hid, o) = (&mut hidden[..m * h], &mut out[..m * k]);
                forward(shape, p.activation, p.output, &theta, xbm, hid, o);
                let par = shape.split(&theta);
                let batch_loss = data_loss_sum(p.loss, o, k, ybm) / mf + 0.5 * p.alpha * sq / mf;
                acc += batch_loss * mf;

                let d2 = &mut d2[..m * k];
                output_deltas(p, o, k, ybm, d2, mf);
                let reg = p.alpha / mf;
                let g = shape.split_mut(&mut grad);
                // hidden → output weights: hᵀ·d2 (+ reg·w2 in the Adam step), bias: column
                // sums of d2
                gemm_tn(Mat::new(hid, m, h), Mat::new(d2, m, k), g.w2);
                g.b2.fill(0.0);
                for row in d2.chunks_exact(k) {
                    for (g, &v) in g.b2.iter_mut().zip(row) {
                        *g += v;
                    }
                }
                // hidden deltas d2·w2ᵀ, then act'
                let d1 = &mut d1[..m * h];
                let w2t = Mat::new(par.w2, h, k).view().reversed_axes();
                product(Mat::new(d2, m, k).view(), w2t, d1);
                backprop_activation(p.activation, d1, hid, g.b1);
                // input → hidden weights: xᵀ·d1 (+ reg·w1 in the Adam step)
                gemm_tn(xbm, Mat::new(d1, m, h), g.w1);

                t = t.saturating_add(1);
                let step = AdamStep {
                    beta1: p.beta1,
                    beta2: p.beta2,
                    lr_t: p.learning_rate * (1.0 - p.beta2.powi(t)).sqrt()
                        / (1.0 - p.beta1.powi(t)),
                    eps: p.epsilon,
                };
                let (th, gr) = (shape.split_mut(&mut theta), shape.split(&grad));
                let (mo, ve) = (shape.split_mut(&mut m1), shape.split_mut(&mut m2));
                sq = step.apply_l2(simd, th.w1, gr.w1, mo.w1, ve.w1, reg)
                    + step.apply_l2(simd, th.w2, gr.w2, mo.w2, ve.w2, reg);
                step.apply(th.b1, gr.b1, mo.b1, ve.b1);
                step.apply(th.b2, gr.b2, mo.b2, ve.b2);
            }
            let epoch_loss = acc / n as f64;
            loss_curve.push(epoch_loss);
            // scikit-learn's rule (_update_no_improvement_count, early_stopping=False)
            if epoch_loss > best - p.tol {
                no_improve += 1;
            } else {
                no_improve = 0;
            }
            if epoch_loss < best {
                best = epoch_loss;
            }
            if no_improve > p.n_iter_no_change {
                converged = true;
                break;
            }
        }
        // objective on the whole training set: mean data loss + alpha/(2N) Σ W²
        let mut hidden = vec![0.0; n * h];
        let mut out = vec![0.0; n * k];
        forward(
            shape,
            p.activation,
            p.output,
            &theta,
            x,
            &mut hidden,
            &mut out,
        );
        let par = shape.split(&theta);
        let nf = n as f64;
        let sq = sum_sq(par.w1) + sum_sq(par.w2);
        let final_loss = data_loss_sum(p.loss, &out, k, y) / nf + 0.5 * p.alpha * sq / nf;
        Run {
            net: shape.to_net(&theta),
            loss_curve,
            converged,
            final_loss,
        }
    }
}

/// The network's outputs on `x` (rows × d, contiguous rows) as one SIMD-dispatched pass.
struct Forward<'a> {
    shape: Shape,
    act: Activation,
    output: Output,
    theta: &'a [f64],
    x: Mat<'a>,
}

impl WithSimd for Forward<'_> {
    type Output = Array2<f64>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Array2<f64> {
        let n = self.x.rows;
        let Shape { h, k, .. } = self.shape;
        let mut hidden = vec![0.0; n * h];
        let mut out = vec![0.0; n * k];
        forward(
            self.shape,
            self.act,
            self.output,
            self.theta,
            self.x,
            &mut hidden,
            &mut out,
        );
        Array2::from_shape_vec((n, k), out).unwrap_or_else(|_| unreachable!("n·k outputs"))
    }
}

impl Classifier for Mlp {
    fn name(&self) -> &str {
        "mlp"
    }

    /// Train `n_restarts` networks (Adam on shuffled mini-batches) and keep the one with
    /// the lowest final training loss.
    ///
    /// Complexity: O(epochs · n · h · (d + k)) per restart.
    fn fit(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>> {
        Ok(Box::new(self.fit_mlp(x, y)?))
    }
}

impl Mlp {
    /// [`Classifier::fit`] with the concrete model type (weights, loss curve).
    ///
    /// ```
    /// use tactile_core::{FittedClassifier, ParamGuard};
    /// use tactile_learn::mlp::MlpParams;
    /// let x = ndarray::array![[0.0, 0.0], [0.1, 0.0], [1.0, 1.0], [0.9, 1.0]];
    /// let m = MlpParams { hidden: 4, ..MlpParams::default() }.check().unwrap()
    ///     .fit_mlp(x.view(), &[0, 0, 1, 1]).unwrap();
    /// assert!(m.loss_curve().len() >= 1);
    /// let p = m.predict_proba(x.view()).unwrap();
    /// assert!((p.row(0).sum() - 1.0).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// As [`Classifier::fit`]; a training loss that diverged to NaN or infinity in every
    /// restart (far too large a learning rate) is an error rather than a model that
    /// predicts NaN.
    pub fn fit_mlp(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<FittedMlp> {
        let classes = check_fit_input(x, y)?;
        let p = &self.params;
        let k = classes.len();
        // class index of every row (check_fit_input returned the sorted labels of y)
        let yi: Vec<usize> = y
            .iter()
            .map(|label| classes.binary_search(label).unwrap_or_default())
            .collect();
        let xs = x.as_standard_layout();
        let xm = Mat::new(
            xs.as_slice()
                .unwrap_or_else(|| unreachable!("a standard-layout array is one slice")),
            x.nrows(),
            x.ncols(),
        );
        let arch = pulp::Arch::new();
        let mut seeds = ChaCha8Rng::seed_from_u64(p.seed);
        let mut best: Option<Run> = None;
        let mut restart_losses = Vec::with_capacity(p.n_restarts);
        for _ in 0..p.n_restarts {
            let run = arch.dispatch(Train {
                p,
                x: xm,
                y: &yi,
                k,
                seed: seeds.random::<u64>(),
            });
            restart_losses.push(run.final_loss);
            // NaN never wins
            let better = best
                .as_ref()
                .is_none_or(|b| run.final_loss < b.final_loss || b.final_loss.is_nan());
            if better {
                best = Some(run);
            }
        }
        let Some(run) = best else {
            // n_restarts ≥ 1 is guaranteed by check()
            return Err(tactile_core::Error::param(
                "n_restarts",
                0,
                "must be at least 1",
            ));
        };
        if !run.final_loss.is_finite() {
            return Err(crate::LearnError::NotConverged {
                algorithm: format!(
                    "mlp (the training loss diverged to {}; lower learning_rate)",
                    run.final_loss
                ),
                iterations: run.loss_curve.len(),
            }
            .into());
        }
        Ok(FittedMlp {
            classes,
            n_features: x.ncols(),
            hidden: p.hidden,
            activation: p.activation,
            output: p.output,
            loss: p.loss,
            net: run.net,
            loss_curve: run.loss_curve,
            converged: run.converged,
            final_loss: run.final_loss,
            restart_losses,
        })
    }
}

/// A fitted one-hidden-layer perceptron.
///
/// Scores are class probabilities ([`ScoreKind::Probability`]) with the softmax output and
/// the raw output units ([`ScoreKind::Decision`]) with the sigmoid or identity outputs.
/// Multi-class and binary problems both use one output per class (scikit-learn uses a
/// single logistic unit for two classes; the model is otherwise the same).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedMlp {
    classes: Vec<usize>,
    n_features: usize,
    hidden: usize,
    activation: Activation,
    output: Output,
    loss: Loss,
    net: Net,
    loss_curve: Vec<f64>,
    converged: bool,
    final_loss: f64,
    restart_losses: Vec<f64>,
}

impl FittedMlp {
    /// Training loss (mean over the samples, plus the L2 term) after every epoch of the
    /// restart that was kept (scikit-learn's `loss_curve_`).
    pub fn loss_curve(&self) -> &[f64] {
        &self.loss_curve
    }

    /// Epochs run by the kept restart.
    pub fn n_iter(&self) -> usize {
        self.loss_curve.len()
    }

    /// True when the stopping rule ended training before `max_iter`.
    pub fn converged(&self) -> bool {
        self.converged
    }

    /// Loss of the kept network on the whole training set after training.
    pub fn final_loss(&self) -> f64 {
        self.final_loss
    }

    /// Final training loss of every restart, in order.
    pub fn restart_losses(&self) -> &[f64] {
        &self.restart_losses
    }

    /// Input → hidden weights (d × hidden).
    pub fn hidden_weights(&self) -> &Array2<f64> {
        &self.net.w1
    }

    /// Hidden → output weights (hidden × classes).
    pub fn output_weights(&self) -> &Array2<f64> {
        &self.net.w2
    }

    /// The network outputs (rows × classes).
    fn outputs(&self, x: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        check_predict_input(x, self.n_features)?;
        // a deserialized model is outside input: shapes must fit before the products
        let (d, h, k) = (self.n_features, self.hidden, self.classes.len());
        let net = &self.net;
        if net.w1.dim() != (d, h)
            || net.b1.len() != h
            || net.w2.dim() != (h, k)
            || net.b2.len() != k
        {
            return Err(tactile_core::Error::shape(
                "weights of a fitted MLP (corrupt model file?)",
                format!("{d}×{h}, {h}, {h}×{k}, {k}"),
                format!(
                    "{:?}, {}, {:?}, {}",
                    net.w1.dim(),
                    net.b1.len(),
                    net.w2.dim(),
                    net.b2.len()
                ),
            ));
        }
        let shape = Shape { d, h, k };
        let theta = shape.flatten(net);
        let xs = x.as_standard_layout();
        let xm = Mat::new(
            xs.as_slice()
                .unwrap_or_else(|| unreachable!("a standard-layout array is one slice")),
            x.nrows(),
            d,
        );
        Ok(pulp::Arch::new().dispatch(Forward {
            shape,
            act: self.activation,
            output: self.output,
            theta: &theta,
            x: xm,
        }))
    }
}

#[typetag::serde(name = "mlp")]
impl FittedClassifier for FittedMlp {
    fn name(&self) -> &str {
        "mlp"
    }

    fn classes(&self) -> &[usize] {
        &self.classes
    }

    fn n_features(&self) -> usize {
        self.n_features
    }

    fn scores(&self, x: ArrayView2<'_, f64>) -> Result<Scores> {
        let values = self.outputs(x)?;
        let kind = if self.output == Output::Softmax {
            ScoreKind::Probability
        } else {
            ScoreKind::Decision
        };
        Ok(Scores { kind, values })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preprocessing::Standardized;
    use ndarray::{Axis, array};
    use tactile_core::testkit::{ClassifierChecks, check_classifier};
    use tactile_core::{Error, ParamGuard};

    fn small(p: MlpParams) -> Mlp {
        p.check().unwrap()
    }

    /// The textbook algorithm in ndarray (`dot`, libm's `exp`), step for step as
    /// `fit_mlp` draws its seed, initialisation, shuffles and batches.
    fn reference_fit(p: &MlpParams, x: &Array2<f64>, y: &[usize], k: usize) -> (Net, Vec<f64>) {
        let (n, d) = x.dim();
        let mut seeds = ChaCha8Rng::seed_from_u64(p.seed);
        let mut rng = ChaCha8Rng::seed_from_u64(seeds.random::<u64>());
        let mut net = Net::glorot(d, p.hidden, k, p.activation, &mut rng);
        let bs = p.batch_size.unwrap_or(200).min(n);
        let zeros = |net: &Net| Net {
            w1: Array2::zeros(net.w1.dim()),
            b1: Array1::zeros(net.b1.len()),
            w2: Array2::zeros(net.w2.dim()),
            b2: Array1::zeros(net.b2.len()),
        };
        let (mut m, mut v) = (zeros(&net), zeros(&net));
        let mut order: Vec<usize> = (0..n).collect();
        let mut curve = Vec::new();
        let mut t = 0;
        for _ in 0..p.max_iter {
            order.shuffle(&mut rng);
            let mut acc = 0.0;
            for chunk in order.chunks(bs) {
                let mf = chunk.len() as f64;
                let xb = x.select(Axis(0), chunk);
                let mut hid = xb.dot(&net.w1) + &net.b1;
                let act = p.activation;
                hid.mapv_inplace(|z| match act {
                    Activation::Relu => z.max(0.0),
                    Activation::Tanh => z.tanh(),
                    Activation::Logistic => 1.0 / (1.0 + (-z).exp()),
                });
                let mut out = hid.dot(&net.w2) + &net.b2;
                for mut row in out.rows_mut() {
                    let mx = row.fold(f64::NEG_INFINITY, |a, &b| a.max(b));
                    row.mapv_inplace(|z| (z - mx).exp());
                    let s = row.sum();
                    row.mapv_inplace(|z| z / s);
                }
                let sq = net.w1.iter().chain(&net.w2).map(|w| w * w).sum::<f64>();
                let ce: f64 = chunk
                    .iter()
                    .enumerate()
                    .map(|(r, &i)| -out[[r, y[i]]].clamp(f64::EPSILON, 1.0 - f64::EPSILON).ln())
                    .sum();
                acc += (ce / mf + 0.5 * p.alpha * sq / mf) * mf;
                let mut d2 = out;
                for (r, &i) in chunk.iter().enumerate() {
                    d2[[r, y[i]]] -= 1.0;
                }
                d2.mapv_inplace(|z| z / mf);
                let reg = p.alpha / mf;
                let mut d1 = d2.dot(&net.w2.t());
                ndarray::Zip::from(&mut d1).and(&hid).for_each(|g, &a| {
                    *g *= match act {
                        Activation::Relu => f64::from(u8::from(a > 0.0)),
                        Activation::Tanh => 1.0 - a * a,
                        Activation::Logistic => a * (1.0 - a),
                    }
                });
                let g = Net {
                    w1: xb.t().dot(&d1) + &(&net.w1 * reg),
                    b1: d1.sum_axis(Axis(0)),
                    w2: hid.t().dot(&d2) + &(&net.w2 * reg),
                    b2: d2.sum_axis(Axis(0)),
                };
                t += 1;
                let lr = p.learning_rate * (1.0 - p.beta2.powi(t)).sqrt() / (1.0 - p.beta1.powi(t));
                let step = |w: &mut f64, g: f64, m: &mut f64, v: &mut f64| {
                    *m = p.beta1 * *m + (1.0 - p.beta1) * g;
                    *v = p.beta2 * *v + (1.0 - p.beta2) * g * g;
                    *w -= lr * *m / (v.sqrt() + p.epsilon);
                };
                ndarray::Zip::from(&mut net.w1)
                    .and(&g.w1)
                    .and(&mut m.w1)
                    .and(&mut v.w1)
                    .for_each(|w, &g, m, v| step(w, g, m, v));
                ndarray::Zip::from(&mut net.b1)
                    .and(&g.b1)
                    .and(&mut m.b1)
                    .and(&mut v.b1)
                    .for_each(|w, &g, m, v| step(w, g, m, v));
                ndarray::Zip::from(&mut net.w2)
                    .and(&g.w2)
                    .and(&mut m.w2)
                    .and(&mut v.w2)
                    .for_each(|w, &g, m, v| step(w, g, m, v));
                ndarray::Zip::from(&mut net.b2)
                    .and(&g.b2)
                    .and(&mut m.b2)
                    .and(&mut v.b2)
                    .for_each(|w, &g, m, v| step(w, g, m, v));
            }
            curve.push(acc / n as f64);
        }
        (net, curve)
    }

    #[test]
    fn training_matches_the_textbook_algorithm_in_ndarray() {
        // odd sizes everywhere: 37 rows in batches of 16, 16, 5; 5 inputs, 7 hidden, 3 classes
        let x = Array2::from_shape_fn((37, 5), |(i, j)| ((i * 7 + j * 3) % 11) as f64 * 0.3 - 1.5);
        let y: Vec<usize> = (0..37).map(|i| (i * 5 % 7) % 3).collect();
        for activation in [Activation::Relu, Activation::Tanh, Activation::Logistic] {
            let p = MlpParams {
                hidden: 7,
                activation,
                batch_size: Some(16),
                max_iter: 40,
                tol: 0.0,
                n_iter_no_change: 1000,
                learning_rate: 0.01,
                seed: 3,
                ..MlpParams::default()
            };
            let (net, curve) = reference_fit(&p, &x, &y, 3);
            let m = small(p).fit_mlp(x.view(), &y).unwrap();
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
            assert_eq!(m.loss_curve().len(), curve.len());
            for (a, b) in m.loss_curve().iter().zip(&curve) {
                assert!(close(*a, *b), "{activation:?}: loss {a} vs {b}");
            }
            for (a, b) in m
                .net
                .w1
                .iter()
                .zip(&net.w1)
                .chain(m.net.w2.iter().zip(&net.w2))
            {
                assert!(close(*a, *b), "{activation:?}: weight {a} vs {b}");
            }
            for (a, b) in m
                .net
                .b1
                .iter()
                .zip(&net.b1)
                .chain(m.net.b2.iter().zip(&net.b2))
            {
                assert!(close(*a, *b), "{activation:?}: bias {a} vs {b}");
            }
            // the scoring path is the same network: predict_proba of the reference weights
            let p_ref = {
                let h = (x.dot(&net.w1) + &net.b1).mapv(|z| match activation {
                    Activation::Relu => z.max(0.0),
                    Activation::Tanh => z.tanh(),
                    Activation::Logistic => 1.0 / (1.0 + (-z).exp()),
                });
                let mut o = h.dot(&net.w2) + &net.b2;
                for mut row in o.rows_mut() {
                    let mx = row.fold(f64::NEG_INFINITY, |a, &b| a.max(b));
                    row.mapv_inplace(|z| (z - mx).exp());
                    let s = row.sum();
                    row.mapv_inplace(|z| z / s);
                }
                o
            };
            let got = m.predict_proba(x.view()).unwrap();
            for (a, b) in got.iter().zip(&p_ref) {
                assert!(
                    (a - b).abs() <= 1e-9,
                    "{activation:?}: probability {a} vs {b}"
                );
            }
            // a strided input (every other row) scores as its contiguous copy
            let strided = x.slice_axis(Axis(0), ndarray::Slice::new(0, None, 2));
            let want = strided.to_owned();
            assert_eq!(
                m.predict_proba(strided).unwrap(),
                m.predict_proba(want.view()).unwrap()
            );
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let m = small(MlpParams {
            hidden: 3,
            ..MlpParams::default()
        });
        assert!(matches!(
            m.fit_mlp(Array2::zeros((0, 2)).view(), &[]),
            Err(Error::Empty { .. })
        ));
        assert!(matches!(
            m.fit_mlp(array![[1.0], [2.0]].view(), &[0]),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            m.fit_mlp(array![[1.0], [f64::INFINITY]].view(), &[0, 1]),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            m.fit_mlp(array![[1.0], [2.0]].view(), &[1, 1]),
            Err(Error::OneClass { .. })
        ));
    }

    #[test]
    fn one_sample_per_class_and_constant_feature() {
        let x = array![[0.0, 5.0], [1.0, 5.0]];
        let m = small(MlpParams {
            hidden: 4,
            activation: Activation::Tanh,
            learning_rate: 0.05,
            ..MlpParams::default()
        })
        .fit_mlp(x.view(), &[3, 8])
        .unwrap();
        assert_eq!(m.predict(x.view()).unwrap(), vec![3, 8]);
        assert!(m.predict(Array2::zeros((0, 2)).view()).unwrap().is_empty());
    }

    #[test]
    fn conforms_to_the_classifier_contract() {
        let plain = small(MlpParams {
            hidden: 20,
            ..MlpParams::default()
        });
        check_classifier(&plain, &ClassifierChecks::default());
        check_classifier(&Standardized::new(plain), &ClassifierChecks::default());
        let ls = small(MlpParams {
            hidden: 20,
            loss: Loss::LeastSquares,
            output: Output::Sigmoid,
            n_restarts: 2,
            ..MlpParams::default()
        });
        check_classifier(&Standardized::new(ls), &ClassifierChecks::default());
    }

    #[test]
    fn synthetic_ten_classes_like_scikit_learn() {
        // The synthetic 400 × 40, 10-class data (`synthetic::make_synthetic`, dumped by
        // `SVM_MLP_DUMP_CSV=synth.csv cargo bench --bench svm_mlp`), train rows 0..300,
        // test rows 300..400. scikit-learn 1.9.1, five seeds:
        //
        // m = make_pipeline(StandardScaler(), MLPClassifier(hidden_layer_sizes=(100,),
        //                   max_iter=2000, random_state=s)).fit(X[:300], y[:300])
        // accuracy 0.94 0.94 0.96 0.94 0.93 (mean 0.942); n_iter_ 231 228 225 237 228;
        // loss_ 0.01027 0.01017 0.01026 0.01030 0.01024
        //
        // Initialisations differ from scikit-learn's, so compare within a few points.
        use crate::preprocessing::StandardScaler;
        let (x, y) = crate::synthetic::make_synthetic(400, 40, 10, 0);
        let (xtr, xte) = x.view().split_at(Axis(0), 300);
        let scaler = StandardScaler::fit(xtr).unwrap();
        let (ztr, zte) = (
            scaler.transform(xtr).unwrap(),
            scaler.transform(xte).unwrap(),
        );
        let m = small(MlpParams::default())
            .fit_mlp(ztr.view(), &y[..300])
            .unwrap();
        let pred = m.predict(zte.view()).unwrap();
        let acc = pred.iter().zip(&y[300..]).filter(|(a, b)| a == b).count() as f64 / 100.0;
        assert!(acc >= 0.90, "accuracy {acc}");
        assert!(m.converged());
        assert!((150..400).contains(&m.n_iter()), "n_iter {}", m.n_iter());
        let last = *m.loss_curve().last().unwrap();
        assert!((0.006..0.016).contains(&last), "final epoch loss {last}");
    }

    #[test]
    fn divergence_is_an_error_not_a_nan_model() {
        let x = array![[0.0, 1e3], [1.0, -1e3], [2.0, 1e3], [3.0, -1e3]];
        let r = small(MlpParams {
            hidden: 4,
            loss: Loss::LeastSquares,
            output: Output::Identity,
            learning_rate: 1e300,
            alpha: 0.0,
            max_iter: 200,
            ..MlpParams::default()
        })
        .fit_mlp(x.view(), &[0, 1, 0, 1]);
        let e = r.expect_err("a step of 1e300 on inputs of 1e3 must overflow");
        assert!(e.to_string().contains("diverged"), "{e}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(16))]
        #[test]
        fn probabilities_sum_to_one(
            vals in proptest::collection::vec(-5.0f64..5.0, 12),
            seed in 0u64..1000,
        ) {
            let x = Array2::from_shape_vec((6, 2), vals).unwrap();
            let m = small(MlpParams { hidden: 3, max_iter: 20, seed, ..MlpParams::default() })
                .fit_mlp(x.view(), &[0, 1, 2, 0, 1, 2])
                .unwrap();
            let p = m.predict_proba(x.view()).unwrap();
            for row in p.rows() {
                proptest::prop_assert!((row.sum() - 1.0).abs() < 1e-12);
                proptest::prop_assert!(row.iter().all(|&v| (0.0..=1.0).contains(&v)));
            }
        }
    }

    #[test]
    fn corrupt_deserialized_model_is_an_error() {
        let x = array![[0.0], [1.0]];
        let m = small(MlpParams {
            hidden: 2,
            max_iter: 5,
            ..MlpParams::default()
        })
        .fit_mlp(x.view(), &[0, 1])
        .unwrap();
        let mut json = serde_json::to_value(&m).unwrap();
        json["hidden"] = serde_json::json!(3);
        let bad: FittedMlp = serde_json::from_value(json).unwrap();
        assert!(matches!(
            bad.scores(x.view()),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn xor_is_learnt_with_a_fixed_seed() {
        let x = array![[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]];
        let y = [0, 1, 1, 0];
        for act in [Activation::Relu, Activation::Tanh] {
            let m = small(MlpParams {
                hidden: 8,
                activation: act,
                learning_rate: 0.01,
                alpha: 0.0,
                seed: 7,
                ..MlpParams::default()
            })
            .fit_mlp(x.view(), &y)
            .unwrap();
            assert_eq!(m.predict(x.view()).unwrap(), y, "{act:?}");
        }
    }

    #[test]
    fn least_squares_full_batch_decreases_monotonically() {
        // paper 1 eq. (3); full batch, no shuffling, small step: every epoch lowers J
        let x = array![
            [0.0, 0.1],
            [0.2, 0.0],
            [1.0, 0.9],
            [0.9, 1.1],
            [0.1, 1.0],
            [0.0, 0.8]
        ];
        let y = [0, 0, 1, 1, 2, 2];
        for output in [Output::Softmax, Output::Sigmoid, Output::Identity] {
            let m = small(MlpParams {
                hidden: 5,
                loss: Loss::LeastSquares,
                output,
                learning_rate: 1e-4,
                batch_size: Some(100),
                shuffle: false,
                max_iter: 300,
                tol: 0.0,
                n_iter_no_change: 1000,
                ..MlpParams::default()
            })
            .fit_mlp(x.view(), &y)
            .unwrap();
            let c = m.loss_curve();
            assert_eq!(c.len(), 300);
            assert!(!m.converged());
            assert!(c.windows(2).all(|w| w[1] < w[0]), "{output:?}: {c:?}");
        }
    }

    #[test]
    fn restarts_keep_the_lowest_loss_and_extend_the_first_run() {
        let (x, y) = (array![[0.0], [0.3], [0.6], [1.0]], [0, 1, 0, 1]);
        let p = MlpParams {
            hidden: 3,
            loss: Loss::LeastSquares,
            max_iter: 50,
            ..MlpParams::default()
        };
        let one = small(p.clone()).fit_mlp(x.view(), &y).unwrap();
        let four = small(MlpParams { n_restarts: 4, ..p })
            .fit_mlp(x.view(), &y)
            .unwrap();
        let l = four.restart_losses();
        assert_eq!(l.len(), 4);
        assert_eq!(l[0], one.final_loss(), "restart 0 is the single run");
        let min = l.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(four.final_loss(), min);
        assert!(l.iter().any(|&v| v != l[0]), "restarts must differ: {l:?}");
    }

    /// The vectorised Adam step gives the scalar loop's weights, moments and `Σ θ²` to the
    /// bit, for every lane count this machine has (AVX-512, AVX2, scalar) and every tail.
    #[test]
    fn adam_step_is_the_scalar_loop_for_every_lane_count() {
        /// weights, first and second moments, Σ θ²
        type Moments = (Vec<f64>, Vec<f64>, Vec<f64>, f64);
        struct Apply<'a> {
            step: &'a AdamStep,
            p: Vec<f64>,
            g: &'a [f64],
            m: Vec<f64>,
            v: Vec<f64>,
        }
        impl WithSimd for Apply<'_> {
            type Output = Moments;
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
                let Apply {
                    step,
                    mut p,
                    g,
                    mut m,
                    mut v,
                } = self;
                let sq = step.apply_l2(simd, &mut p, g, &mut m, &mut v, 1e-3);
                (p, m, v, sq)
            }
        }
        let step = AdamStep {
            beta1: 0.9,
            beta2: 0.999,
            lr_t: 1e-3 * (1.0f64 - 0.999f64.powi(3)).sqrt() / (1.0 - 0.9f64.powi(3)),
            eps: 1e-8,
        };
        for len in [0usize, 1, 7, 8, 9, 15, 16, 17, 100, 1003] {
            let f = |i: usize, a: f64| ((i * 37 + 11) % 101) as f64 * a - 0.3;
            let p0: Vec<f64> = (0..len).map(|i| f(i, 0.013)).collect();
            let g: Vec<f64> = (0..len).map(|i| f(i + 5, 0.002)).collect();
            let m0: Vec<f64> = (0..len).map(|i| f(i + 9, 0.001)).collect();
            let v0: Vec<f64> = (0..len).map(|i| f(i + 3, 1e-5).abs()).collect();
            // the scalar loop: update element by element, Σ θ² in eight interleaved sums
            let (mut p, mut m, mut v) = (p0.clone(), m0.clone(), v0.clone());
            for i in 0..len {
                let gi = g[i] + 1e-3 * p[i];
                step.update(&mut p[i], gi, &mut m[i], &mut v[i]);
            }
            let want = (p.clone(), m, v, sum_sq(&p));
            let run = |simd_kind: &str| -> Option<Moments> {
                let op = Apply {
                    step: &step,
                    p: p0.clone(),
                    g: &g,
                    m: m0.clone(),
                    v: v0.clone(),
                };
                match simd_kind {
                    "best" => Some(pulp::Arch::new().dispatch(op)),
                    "scalar" => Some(Simd::vectorize(pulp::Scalar::new(), op)),
                    #[cfg(target_arch = "x86_64")]
                    "v3" => pulp::x86::V3::try_new().map(|s| Simd::vectorize(s, op)),
                    _ => None,
                }
            };
            for kind in ["best", "scalar", "v3"] {
                if let Some(got) = run(kind) {
                    assert_eq!(got.0, want.0, "{kind}, {len} weights");
                    assert_eq!(got.1, want.1, "{kind}, {len} first moments");
                    assert_eq!(got.2, want.2, "{kind}, {len} second moments");
                    assert_eq!(
                        got.3.to_bits(),
                        want.3.to_bits(),
                        "{kind}, {len} sum of squares"
                    );
                }
            }
        }
    }

    #[test]
    fn stopping_rule_ends_training_early() {
        // no epoch can improve the loss by tol = 10: the first epoch sets the best loss,
        // the next 11 count as no improvement, and the rule (count > n_iter_no_change = 10)
        // stops after epoch 12. scikit-learn 1.9.1 agrees:
        // MLPClassifier(hidden_layer_sizes=(4,), tol=10.0, random_state=0)
        //     .fit([[0.], [1.], [2.], [3.]], [0, 0, 1, 1]).n_iter_  ->  12
        let x = array![[0.0], [1.0], [2.0], [3.0]];
        let m = small(MlpParams {
            hidden: 4,
            tol: 10.0,
            ..MlpParams::default()
        })
        .fit_mlp(x.view(), &[0, 0, 1, 1])
        .unwrap();
        assert!(m.converged());
        assert_eq!(m.n_iter(), 12);
    }
}
