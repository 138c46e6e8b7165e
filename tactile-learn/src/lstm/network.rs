//! The network: one LSTM layer over packed variable-length batches, the output of each
//! sequence's last valid step → `Dense(dense, relu)` → `Dense(outputs)`; forward pass and
//! hand-written backward pass (BPTT).
//!
//! **Packing.** A batch is sorted by length, longest first, so the sequences still running
//! at step `t` are rows `0..n_t` (`n_t` = how many have more than `t` steps). Frames are
//! stored time-major without padding: step `t` of sequence `j` is row `offset[t] + j`. A
//! sequence that has ended is simply not computed any more, so its state is the one of its
//! last valid step (what Keras's masking and PyTorch's packed sequences give), padding never
//! enters the state, and values are never inspected to find the end: an all-zero frame is
//! data.
//!
//! **Layout** (Keras's, so weights exported from Keras load unchanged): `kernel` is
//! `C × 4H`, `recurrent` `H × 4H`, `bias` `4H`, the four gate blocks in the order input,
//! forget, cell candidate, output:
//!
//! ```text
//! z_t = x_t·kernel + h_{t-1}·recurrent + bias = [z_i | z_f | z_g | z_o]
//! i = σ(z_i), f = σ(z_f), g = tanh(z_g), o = σ(z_o)
//! c_t = f ⊙ c_{t-1} + i ⊙ g,   h_t = o ⊙ tanh(c_t),   h_{-1} = c_{-1} = 0
//! ```
//!
//! **Cost** per batch of `N` valid steps in total: forward `2N·4H·(C + H)` flops in
//! products (the input projection of all steps is one product, the recurrent one is one
//! `n_t × H × 4H` product per step, accumulated into that step's rows of the projection),
//! backward about twice that (the weight gradients are one product each over all steps);
//! memory `N·(C + 12H)` values, in buffers that a training run (or a prediction) allocates
//! once and reuses for every batch. The gate functions are branch-free (`crate::vmath`),
//! one simple loop per gate block, compiled for AVX2 where the CPU has it, so they
//! vectorize; the products are about half of an epoch (crate README, LSTM section).

use ndarray::{Array1, Array2, ArrayView2, ArrayViewMut2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::linalg::{gemm, gemm_add};
use crate::vmath::{sigmoid, tanh};

/// Weights of the whole network, in Keras's layout (see the module docs).
///
/// `kernel`: `C × 4H`; `recurrent`: `H × 4H`; `bias`: `4H` (gates i, f, g, o);
/// `dense_kernel`: `H × D`, `dense_bias`: `D` (relu); `out_kernel`: `D × K`,
/// `out_bias`: `K` (logits, or the regression value for `K = 1`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LstmWeights {
    /// Input kernel, `C × 4H`.
    pub kernel: Array2<f64>,
    /// Recurrent kernel, `H × 4H`.
    pub recurrent: Array2<f64>,
    /// Gate biases, `4H`.
    pub bias: Array1<f64>,
    /// First linear layer, `H × D`.
    pub dense_kernel: Array2<f64>,
    /// Its bias, `D`.
    pub dense_bias: Array1<f64>,
    /// Second linear layer, `D × K`.
    pub out_kernel: Array2<f64>,
    /// Its bias, `K`.
    pub out_bias: Array1<f64>,
}

/// Sizes `(C, H, D, K)` and the offsets of the seven blocks in a flat parameter vector
/// `[kernel | recurrent | bias | dense_kernel | dense_bias | out_kernel | out_bias]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Dims {
    pub c: usize,
    pub h: usize,
    pub d: usize,
    pub k: usize,
}

impl Dims {
    fn sizes(self) -> [usize; 7] {
        let Dims { c, h, d, k } = self;
        [c * 4 * h, h * 4 * h, 4 * h, h * d, d, d * k, k]
    }

    pub fn len(self) -> usize {
        self.sizes().iter().sum()
    }

    /// The seven blocks of a flat vector.
    pub fn split(self, v: &[f64]) -> [&[f64]; 7] {
        let s = self.sizes();
        let mut out: [&[f64]; 7] = [&[]; 7];
        let mut rest = v;
        for (o, n) in out.iter_mut().zip(s) {
            let (a, b) = rest.split_at(n);
            *o = a;
            rest = b;
        }
        out
    }

    fn split_mut(self, v: &mut [f64]) -> [&mut [f64]; 7] {
        let s = self.sizes();
        let mut rest = v;
        let mut out: Vec<&mut [f64]> = Vec::with_capacity(7);
        for n in s {
            let (a, b) = std::mem::take(&mut rest).split_at_mut(n);
            out.push(a);
            rest = b;
        }
        out.try_into()
            .unwrap_or_else(|_| unreachable!("seven blocks"))
    }
}

impl LstmWeights {
    /// `(C, H, D, K)`.
    pub(crate) fn dims(&self) -> Dims {
        Dims {
            c: self.kernel.nrows(),
            h: self.recurrent.nrows(),
            d: self.dense_kernel.ncols(),
            k: self.out_kernel.ncols(),
        }
    }

    /// Keras's initialisation: Glorot-uniform kernels (`±sqrt(6 / (fan_in + fan_out))`),
    /// an orthogonal recurrent kernel (QR of a standard normal `4H × H` matrix, signs of
    /// `R`'s diagonal folded in, transposed), zero biases but a unit forget-gate bias.
    pub(crate) fn keras_init(dims: Dims, seed: u64) -> Self {
        let Dims { c, h, d, k } = dims;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut glorot = |rows: usize, cols: usize| {
            let lim = (6.0 / (rows + cols) as f64).sqrt();
            Array2::from_shape_simple_fn((rows, cols), || rng.random_range(-lim..lim))
        };
        let kernel = glorot(c, 4 * h);
        let dense_kernel = glorot(h, d);
        let out_kernel = glorot(d, k);
        let mut normal = ChaCha8Rng::seed_from_u64(seed ^ 0x6F72_7468_6F67_6F6E);
        let a =
            nalgebra::DMatrix::<f64>::from_fn(4 * h, h, |_, _| StandardNormal.sample(&mut normal));
        let qr = a.qr();
        let (q, r) = (qr.q(), qr.r());
        let recurrent = Array2::from_shape_fn((h, 4 * h), |(i, j)| {
            let s = if r[(i, i)] < 0.0 { -1.0 } else { 1.0 };
            q[(j, i)] * s
        });
        let mut bias = Array1::zeros(4 * h);
        bias.iter_mut().skip(h).take(h).for_each(|v| *v = 1.0);
        Self {
            kernel,
            recurrent,
            bias,
            dense_kernel,
            dense_bias: Array1::zeros(d),
            out_kernel,
            out_bias: Array1::zeros(k),
        }
    }

    /// The flat parameter vector.
    pub(crate) fn flatten(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.dims().len());
        for a in [
            &self.kernel,
            &self.recurrent,
            &self.dense_kernel,
            &self.out_kernel,
        ] {
            debug_assert!(a.is_standard_layout());
        }
        v.extend(self.kernel.iter());
        v.extend(self.recurrent.iter());
        v.extend(self.bias.iter());
        v.extend(self.dense_kernel.iter());
        v.extend(self.dense_bias.iter());
        v.extend(self.out_kernel.iter());
        v.extend(self.out_bias.iter());
        v
    }

    /// Weights from a flat vector.
    pub(crate) fn from_flat(dims: Dims, v: &[f64]) -> Self {
        let Dims { c, h, d, k } = dims;
        let b = dims.split(v);
        let m = |r: usize, cc: usize, s: &[f64]| {
            Array2::from_shape_vec((r, cc), s.to_vec()).unwrap_or_else(|_| unreachable!())
        };
        Self {
            kernel: m(c, 4 * h, b[0]),
            recurrent: m(h, 4 * h, b[1]),
            bias: Array1::from(b[2].to_vec()),
            dense_kernel: m(h, d, b[3]),
            dense_bias: Array1::from(b[4].to_vec()),
            out_kernel: m(d, k, b[5]),
            out_bias: Array1::from(b[6].to_vec()),
        }
    }

    /// Network outputs (logits, or the regression value) of every sequence, computed in
    /// packed batches of `batch` sequences; row `i` belongs to `sequences[i]`. Sequences
    /// must have been checked (≥ 1 step, `C` channels, finite).
    pub(crate) fn outputs(&self, sequences: &[Array2<f64>], batch: usize) -> Array2<f64> {
        let dims = self.dims();
        let flat = self.flatten();
        let mut out = Array2::zeros((sequences.len(), dims.k));
        let mut order: Vec<usize> = (0..sequences.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(sequences[i].nrows()));
        let (mut packed, mut fw) = (Packed::default(), Forward::default());
        for chunk in order.chunks(batch.max(1)) {
            packed.fill(sequences, chunk);
            forward_into(dims, &flat, &packed, &mut fw);
            for (j, &i) in chunk.iter().enumerate() {
                out.row_mut(i).assign(
                    &ArrayView2::from_shape((chunk.len(), dims.k), &fw.out[..])
                        .unwrap_or_else(|_| unreachable!())
                        .row(j),
                );
            }
        }
        out
    }
}

/// A batch packed time-major without padding (see the module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct Packed {
    /// Length of each sequence, descending.
    pub lens: Vec<usize>,
    /// `offset[t]`: first row of step `t`; `offset[T]` = total rows `N`.
    pub offset: Vec<usize>,
    /// `N × C` frames, row-major (the buffer may be longer: it is reused across batches).
    pub x: Vec<f64>,
}

impl Packed {
    /// Pack `sequences[idx[j]]`; `idx` must be sorted by length, longest first.
    #[cfg(test)]
    pub fn new(sequences: &[Array2<f64>], idx: &[usize]) -> Self {
        let mut p = Self::default();
        p.fill(sequences, idx);
        p
    }

    /// [`Packed::new`] into this batch's buffers (grown when needed, never shrunk).
    pub fn fill(&mut self, sequences: &[Array2<f64>], idx: &[usize]) {
        self.lens.clear();
        self.lens.extend(idx.iter().map(|&i| sequences[i].nrows()));
        let lens = &self.lens;
        debug_assert!(lens.windows(2).all(|w| w[0] >= w[1]));
        let c = sequences[idx[0]].ncols();
        let t_max = lens[0];
        self.offset.clear();
        let mut n_total = 0;
        for t in 0..t_max {
            self.offset.push(n_total);
            n_total += lens.iter().take_while(|&&l| l > t).count();
        }
        self.offset.push(n_total);
        let x = grown(&mut self.x, n_total * c);
        for (j, &i) in idx.iter().enumerate() {
            let s = sequences[i].as_standard_layout();
            let frames = s
                .as_slice()
                .unwrap_or_else(|| unreachable!("a standard-layout array is one slice"));
            for (t, row) in frames.chunks_exact(c).enumerate() {
                let r = self.offset[t] + j;
                x[r * c..(r + 1) * c].copy_from_slice(row);
            }
        }
    }

    pub fn n_seq(&self) -> usize {
        self.lens.len()
    }

    fn steps(&self) -> usize {
        self.offset.len() - 1
    }

    fn n_at(&self, t: usize) -> usize {
        self.offset[t + 1] - self.offset[t]
    }

    pub fn n_rows(&self) -> usize {
        self.offset[self.steps()]
    }
}

/// The first `n` values of `v`, growing it (with zeros) when it is shorter; the values
/// already there are kept, so a caller must write before it reads.
fn grown(v: &mut Vec<f64>, n: usize) -> &mut [f64] {
    if v.len() < n {
        v.resize(n, 0.0);
    }
    &mut v[..n]
}

/// What the backward pass needs from the forward pass. The big buffers are reused from
/// batch to batch ([`forward_into`]), so they may be longer than the batch.
#[derive(Debug, Default)]
pub(crate) struct Forward {
    /// `N × 4H` gate activations `[i | f | g | o]`.
    gates: Vec<f64>,
    /// `N × H` cell states.
    cell: Vec<f64>,
    /// `N × H` `tanh(c)`.
    tanh_cell: Vec<f64>,
    /// `N × H` hidden states.
    hidden: Vec<f64>,
    /// `B × H` hidden state of each sequence's last valid step.
    last: Vec<f64>,
    /// `B × D` relu outputs of the first linear layer.
    dense: Vec<f64>,
    /// `B × K` outputs (exactly this long).
    pub out: Vec<f64>,
}

/// The backward pass's own buffers, reused from batch to batch.
#[derive(Debug, Default)]
pub(crate) struct BackwardScratch {
    /// `N × 4H` gate pre-activation gradients.
    dz: Vec<f64>,
    /// `N × H` `h_{t-1}` of every row (zero at `t = 0`).
    h_prev: Vec<f64>,
}

fn view(s: &[f64], r: usize, c: usize) -> ArrayView2<'_, f64> {
    ArrayView2::from_shape((r, c), &s[..r * c]).unwrap_or_else(|_| unreachable!("r · c values"))
}

fn view_mut(s: &mut [f64], r: usize, c: usize) -> ArrayViewMut2<'_, f64> {
    ArrayViewMut2::from_shape((r, c), &mut s[..r * c])
        .unwrap_or_else(|_| unreachable!("r · c values"))
}

/// `c ← a·b` on slices.
fn mm(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>, c: &mut [f64]) {
    let (r, k) = (a.nrows(), b.ncols());
    gemm(a, b, &mut view_mut(c, r, k));
}

/// `c ← c + a·b` on slices.
fn mm_add(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>, c: &mut [f64]) {
    let (r, k) = (a.nrows(), b.ncols());
    gemm_add(a, b, &mut view_mut(c, r, k));
}

/// Run `f` compiled for AVX2 + FMA where the CPU has them (4 lanes instead of SSE2's 2 in
/// the gate loops; no FMA contraction, so the numbers are the same either way).
#[inline(always)]
fn vectorized<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(f);
    }
    f()
}

/// One row of one step: gate activations in place of `z` (`4H`, pre-activations in), the
/// new cell state `c`, `tanh(c)` and the hidden state from the previous cell state `cp`.
/// Each elementary function runs in its own simple loop over a contiguous block, which is
/// what the loop vectorizer turns into SIMD code (one fused loop over the units stayed
/// scalar).
#[inline(always)]
fn gate_row(z: &mut [f64], cp: &[f64], c: &mut [f64], tc: &mut [f64], hid: &mut [f64]) {
    let h = cp.len();
    let (zif, rest) = z.split_at_mut(2 * h);
    let (zg, zo) = rest.split_at_mut(h);
    for v in zif.iter_mut() {
        *v = sigmoid(*v);
    }
    for v in zg.iter_mut() {
        *v = tanh(*v);
    }
    for v in zo.iter_mut() {
        *v = sigmoid(*v);
    }
    let (zi, zf) = zif.split_at(h);
    for ((((cv, &cpv), &i), &f), &g) in c.iter_mut().zip(cp).zip(zi).zip(zf).zip(&*zg) {
        *cv = f * cpv + i * g;
    }
    for (t, &cv) in tc.iter_mut().zip(&*c) {
        *t = tanh(cv);
    }
    for ((hv, &og), &t) in hid.iter_mut().zip(&*zo).zip(&*tc) {
        *hv = og * t;
    }
}

/// Forward pass of a packed batch with flat parameters `p`.
#[cfg(test)]
pub(crate) fn forward(dims: Dims, p: &[f64], b: &Packed) -> Forward {
    let mut fw = Forward::default();
    forward_into(dims, p, b, &mut fw);
    fw
}

/// [`forward`] into reused buffers.
pub(crate) fn forward_into(dims: Dims, p: &[f64], b: &Packed, fw: &mut Forward) {
    vectorized(
        #[inline(always)]
        || forward_lanes(dims, p, b, fw),
    );
}

#[inline(always)]
fn forward_lanes(dims: Dims, p: &[f64], b: &Packed, fw: &mut Forward) {
    let Dims { c, h, d, k } = dims;
    let [w, u, bias, w1, b1, w2, b2] = dims.split(p);
    let (n, bs, g4) = (b.n_rows(), b.n_seq(), 4 * h);
    let gates = grown(&mut fw.gates, n * g4);
    // the input projection of every step at once, plus the bias
    mm(view(&b.x, n, c), view(w, c, g4), gates);
    for row in gates.chunks_exact_mut(g4) {
        for (zv, bv) in row.iter_mut().zip(bias) {
            *zv += bv;
        }
    }
    let cell = grown(&mut fw.cell, n * h);
    let tanh_cell = grown(&mut fw.tanh_cell, n * h);
    let hidden = grown(&mut fw.hidden, n * h);
    let zero = vec![0.0; h];
    for t in 0..b.steps() {
        let (o, nt) = (b.offset[t], b.n_at(t));
        let z = &mut gates[o * g4..(o + nt) * g4];
        // rows of step t - 1 end at o: the previous states are before the current ones
        let (cell_done, cell_now) = cell.split_at_mut(o * h);
        let (hidden_done, hidden_now) = hidden.split_at_mut(o * h);
        let op = if t > 0 { b.offset[t - 1] } else { 0 };
        if t > 0 {
            mm_add(view(&hidden_done[op * h..], nt, h), view(u, h, g4), z);
        }
        let tc_now = &mut tanh_cell[o * h..(o + nt) * h];
        for j in 0..nt {
            let cp = if t > 0 {
                &cell_done[(op + j) * h..(op + j + 1) * h]
            } else {
                &zero[..]
            };
            gate_row(
                &mut z[j * g4..(j + 1) * g4],
                cp,
                &mut cell_now[j * h..(j + 1) * h],
                &mut tc_now[j * h..(j + 1) * h],
                &mut hidden_now[j * h..(j + 1) * h],
            );
        }
    }
    let mut last = vec![0.0; bs * h];
    for (j, &l) in b.lens.iter().enumerate() {
        let r = b.offset[l - 1] + j;
        last[j * h..(j + 1) * h].copy_from_slice(&hidden[r * h..(r + 1) * h]);
    }
    let mut dense = vec![0.0; bs * d];
    mm(view(&last, bs, h), view(w1, h, d), &mut dense);
    for row in dense.chunks_exact_mut(d) {
        for (v, bv) in row.iter_mut().zip(b1) {
            *v = (*v + bv).max(0.0);
        }
    }
    let mut out = vec![0.0; bs * k];
    mm(view(&dense, bs, d), view(w2, d, k), &mut out);
    for row in out.chunks_exact_mut(k) {
        for (v, bv) in row.iter_mut().zip(b2) {
            *v += bv;
        }
    }
    fw.last = last;
    fw.dense = dense;
    fw.out = out;
}

/// One row of one step of BPTT: the gate pre-activation gradients `dz` (`4H`) from the
/// gates `gt` (`4H`), `tanh(c)`, the previous cell state `cp`, the hidden-state gradient
/// `dh`, and the cell-state gradient `dc` (in: from step t + 1; out: to step t - 1).
#[inline(always)]
fn delta_row(gt: &[f64], tc: &[f64], cp: &[f64], dh: &[f64], dc: &mut [f64], dz: &mut [f64]) {
    let h = cp.len();
    let (gi, rest) = gt.split_at(h);
    let (gf, rest) = rest.split_at(h);
    let (gg, go) = rest.split_at(h);
    let (dzi, rest) = dz.split_at_mut(h);
    let (dzf, rest) = rest.split_at_mut(h);
    let (dzg, dzo) = rest.split_at_mut(h);
    let (go, tc, dh, dc, dzo) = (&go[..h], &tc[..h], &dh[..h], &mut dc[..h], &mut dzo[..h]);
    for q in 0..h {
        let (i, f, g, og) = (gi[q], gf[q], gg[q], go[q]);
        let t = tc[q];
        let dhv = dh[q];
        let dcv = dc[q] + dhv * og * (1.0 - t * t);
        dzi[q] = dcv * g * i * (1.0 - i);
        dzf[q] = dcv * cp[q] * f * (1.0 - f);
        dzg[q] = dcv * i * (1.0 - g * g);
        dzo[q] = dhv * t * og * (1.0 - og);
        dc[q] = dcv * f;
    }
}

/// Backward pass: `grad ← ∂L/∂p` (overwritten) given `d_out = ∂L/∂out` (`B × K`).
pub(crate) fn backward(
    dims: Dims,
    p: &[f64],
    b: &Packed,
    fw: &Forward,
    d_out: &[f64],
    grad: &mut [f64],
    scratch: &mut BackwardScratch,
) {
    vectorized(
        #[inline(always)]
        || backward_lanes(dims, p, b, fw, d_out, grad, scratch),
    );
}

#[inline(always)]
fn backward_lanes(
    dims: Dims,
    p: &[f64],
    b: &Packed,
    fw: &Forward,
    d_out: &[f64],
    grad: &mut [f64],
    scratch: &mut BackwardScratch,
) {
    let Dims { c, h, d, k } = dims;
    let [_, u, _, w1, _, w2, _] = dims.split(p);
    let [gw, gu, gb, gw1, gb1, gw2, gb2] = dims.split_mut(grad);
    let (n, bs, g4) = (b.n_rows(), b.n_seq(), 4 * h);

    // the two linear layers
    mm(view(&fw.dense, bs, d).t(), view(d_out, bs, k), gw2);
    gb2.fill(0.0);
    for row in d_out.chunks_exact(k) {
        for (g, v) in gb2.iter_mut().zip(row) {
            *g += v;
        }
    }
    let mut d_dense = vec![0.0; bs * d];
    mm(view(d_out, bs, k), view(w2, d, k).t(), &mut d_dense);
    for (g, a) in d_dense.iter_mut().zip(&fw.dense) {
        if *a <= 0.0 {
            *g = 0.0;
        }
    }
    mm(view(&fw.last, bs, h).t(), view(&d_dense, bs, d), gw1);
    gb1.fill(0.0);
    for row in d_dense.chunks_exact(d) {
        for (g, v) in gb1.iter_mut().zip(row) {
            *g += v;
        }
    }
    let mut d_last = vec![0.0; bs * h];
    mm(view(&d_dense, bs, d), view(w1, h, d).t(), &mut d_last);

    // back through time
    let dz = grown(&mut scratch.dz, n * g4);
    let mut dh = vec![0.0; bs * h];
    let mut dc = vec![0.0; bs * h];
    let zero = vec![0.0; h];
    for t in (0..b.steps()).rev() {
        let (o, nt) = (b.offset[t], b.n_at(t));
        let n_next = if t + 1 < b.steps() { b.n_at(t + 1) } else { 0 };
        // sequences whose last step is t take the head's gradient and a zero cell gradient
        dh[n_next * h..nt * h].copy_from_slice(&d_last[n_next * h..nt * h]);
        dc[n_next * h..nt * h].fill(0.0);
        let op = if t > 0 { b.offset[t - 1] } else { 0 };
        for j in 0..nt {
            let r = o + j;
            let cp = if t > 0 {
                &fw.cell[(op + j) * h..(op + j + 1) * h]
            } else {
                &zero[..]
            };
            delta_row(
                &fw.gates[r * g4..(r + 1) * g4],
                &fw.tanh_cell[r * h..(r + 1) * h],
                cp,
                &dh[j * h..(j + 1) * h],
                &mut dc[j * h..(j + 1) * h],
                &mut dz[r * g4..(r + 1) * g4],
            );
        }
        if t > 0 {
            // ∂L/∂h_{t-1} of the sequences still running at t
            mm(view(&dz[o * g4..], nt, g4), view(u, h, g4).t(), &mut dh);
        }
    }
    // the products over all steps at once
    mm(view(&b.x, n, c).t(), view(dz, n, g4), gw);
    gb.fill(0.0);
    for row in dz.chunks_exact(g4) {
        for (g, v) in gb.iter_mut().zip(row) {
            *g += v;
        }
    }
    // h_{t-1} for every row of step t ≥ 1 (zero at t = 0)
    let h_prev = grown(&mut scratch.h_prev, n * h);
    h_prev[..b.n_at(0) * h].fill(0.0);
    for t in 1..b.steps() {
        let (o, op, nt) = (b.offset[t], b.offset[t - 1], b.n_at(t));
        h_prev[o * h..(o + nt) * h].copy_from_slice(&fw.hidden[op * h..(op + nt) * h]);
    }
    mm(view(h_prev, n, h).t(), view(dz, n, g4), gu);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seqs() -> Vec<Array2<f64>> {
        vec![
            Array2::from_shape_fn((4, 3), |(t, c)| ((t * 3 + c) as f64 * 0.37).sin()),
            Array2::from_shape_fn((1, 3), |(_, c)| c as f64 - 1.0),
            Array2::zeros((3, 3)),
            Array2::from_shape_fn((4, 3), |(t, c)| ((t + c) as f64 * 0.71).cos()),
        ]
    }

    fn batch(s: &[Array2<f64>]) -> Packed {
        let mut idx: Vec<usize> = (0..s.len()).collect();
        idx.sort_by_key(|&i| std::cmp::Reverse(s[i].nrows()));
        Packed::new(s, &idx)
    }

    #[test]
    fn packing_keeps_lengths_and_frames() {
        let s = seqs();
        let b = batch(&s);
        assert_eq!(b.lens, vec![4, 4, 3, 1]);
        assert_eq!(b.offset, vec![0, 4, 7, 10, 12]);
        // step 2 of the third-longest (the all-zero sequence) is row 7 + 2
        assert!(b.x[9 * 3..10 * 3].iter().all(|&v| v == 0.0));
        assert_eq!(&b.x[3 * 3..4 * 3], &[-1.0, 0.0, 1.0]);
    }

    #[test]
    fn packed_forward_equals_one_sequence_at_a_time() {
        let s = seqs();
        let dims = Dims {
            c: 3,
            h: 5,
            d: 4,
            k: 3,
        };
        let w = LstmWeights::keras_init(dims, 3);
        let all = w.outputs(&s, 32);
        for (i, si) in s.iter().enumerate() {
            let one = w.outputs(std::slice::from_ref(si), 1);
            for (a, b) in all.row(i).iter().zip(one.row(0)) {
                assert!((a - b).abs() < 1e-14, "{a} vs {b}");
            }
        }
        // trailing all-zero frames are data: they change the output
        let mut longer = s[0].clone().into_shape_with_order(12).unwrap().to_vec();
        longer.extend([0.0; 6]);
        let longer = Array2::from_shape_vec((6, 3), longer).unwrap();
        let o2 = w.outputs(&[longer], 1);
        assert!((o2[[0, 0]] - all[[0, 0]]).abs() > 1e-6);
    }

    #[test]
    fn reused_buffers_give_the_same_bits_as_fresh_ones() {
        // a long batch first leaves longer buffers with non-zero values behind; a shorter
        // batch through them must not read any of it (h_prev's zero rows, c_{-1} = 0 ...)
        let s = seqs();
        let long: Vec<Array2<f64>> = (0..3)
            .map(|i| Array2::from_shape_fn((9, 3), |(t, c)| ((t * 3 + c + i) as f64).sin()))
            .collect();
        let dims = Dims {
            c: 3,
            h: 5,
            d: 4,
            k: 3,
        };
        let p = LstmWeights::keras_init(dims, 5).flatten();
        let r: Vec<f64> = (0..4 * 3).map(|i| (i as f64 * 0.3).cos()).collect();
        let (mut packed, mut fw) = (Packed::default(), Forward::default());
        let mut scratch = BackwardScratch::default();
        let mut g = vec![0.0; dims.len()];
        packed.fill(&long, &[0, 1, 2]);
        forward_into(dims, &p, &packed, &mut fw);
        backward(dims, &p, &packed, &fw, &r[..9], &mut g, &mut scratch);
        let b = batch(&s);
        let mut idx: Vec<usize> = (0..s.len()).collect();
        idx.sort_by_key(|&i| std::cmp::Reverse(s[i].nrows()));
        packed.fill(&s, &idx);
        assert_eq!(packed.lens, b.lens);
        forward_into(dims, &p, &packed, &mut fw);
        backward(dims, &p, &packed, &fw, &r, &mut g, &mut scratch);
        let fresh = forward(dims, &p, &b);
        let mut g_fresh = vec![0.0; dims.len()];
        backward(
            dims,
            &p,
            &b,
            &fresh,
            &r,
            &mut g_fresh,
            &mut BackwardScratch::default(),
        );
        assert_eq!(fw.out, fresh.out);
        assert_eq!(g, g_fresh);
        // batches of two in `outputs` (buffers reused between them) agree with one batch
        let w = LstmWeights::from_flat(dims, &p);
        let (a, two) = (w.outputs(&s, 32), w.outputs(&s, 2));
        for (x, y) in a.iter().zip(&two) {
            assert!((x - y).abs() < 1e-14, "{x} vs {y}");
        }
    }

    #[test]
    fn keras_init_is_orthogonal_with_unit_forget_bias() {
        let dims = Dims {
            c: 7,
            h: 4,
            d: 3,
            k: 2,
        };
        let w = LstmWeights::keras_init(dims, 1);
        let g = w.recurrent.dot(&w.recurrent.t());
        for i in 0..4 {
            for j in 0..4 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((g[[i, j]] - e).abs() < 1e-12);
            }
        }
        assert_eq!(
            w.bias.to_vec(),
            [
                0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
            ]
        );
        let lim = (6.0f64 / (7.0 + 16.0)).sqrt();
        assert!(w.kernel.iter().all(|v| v.abs() <= lim));
        assert_eq!(LstmWeights::from_flat(dims, &w.flatten()), w);
        assert_eq!(LstmWeights::keras_init(dims, 1), w);
        assert_ne!(LstmWeights::keras_init(dims, 2), w);
    }

    /// Loss `Σ out ⊙ r` for a fixed random `r`: its gradient w.r.t. `out` is `r`.
    fn loss(dims: Dims, p: &[f64], b: &Packed, r: &[f64]) -> f64 {
        forward(dims, p, b)
            .out
            .iter()
            .zip(r)
            .map(|(a, b)| a * b)
            .sum()
    }

    #[test]
    fn backward_matches_central_finite_differences() {
        let s = seqs();
        let b = batch(&s);
        let dims = Dims {
            c: 3,
            h: 5,
            d: 4,
            k: 3,
        };
        let w = LstmWeights::keras_init(dims, 7);
        // biases away from zero so that every term of the gradient is exercised
        let mut p = w.flatten();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for v in p.iter_mut() {
            *v += rng.random_range(-0.3..0.3);
        }
        let r: Vec<f64> = (0..4 * 3).map(|_| rng.random_range(-1.0..1.0)).collect();
        let fw = forward(dims, &p, &b);
        let mut g = vec![0.0; dims.len()];
        backward(
            dims,
            &p,
            &b,
            &fw,
            &r,
            &mut g,
            &mut BackwardScratch::default(),
        );
        let eps = 1e-5;
        let mut worst: f64 = 0.0;
        for i in 0..p.len() {
            let mut pp = p.clone();
            pp[i] += eps;
            let lp = loss(dims, &pp, &b, &r);
            pp[i] -= 2.0 * eps;
            let lm = loss(dims, &pp, &b, &r);
            let num = (lp - lm) / (2.0 * eps);
            let rel = (num - g[i]).abs() / num.abs().max(g[i].abs()).max(1e-3);
            worst = worst.max(rel);
        }
        assert!(worst <= 1e-6, "worst relative gradient error {worst}");
    }
}
