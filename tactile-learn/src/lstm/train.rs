//! Training (heads, losses, optimisers, seeded shuffling) and the fitted models
//! [`FittedLstm`] and [`FittedLstmRegressor`].

use ndarray::Array2;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use tactile_core::{
    Error, FittedSequenceClassifier, FittedSequenceRegressor, Result, ScoreKind, Scores,
    SequenceClassifier, SequenceRegressor, check_sequence_fit_input, check_sequence_targets,
    check_sequences,
};

use super::hyperparams::{
    Architecture, ClassWeight, Lstm, LstmRegressor, Optimizer, RegressionLoss,
};
#[cfg(test)]
use super::network::forward;
use super::network::{BackwardScratch, Dims, Forward, LstmWeights, Packed, backward, forward_into};

/// Optimiser state over the flat parameter vector.
struct OptState {
    opt: Optimizer,
    m: Vec<f64>,
    v: Vec<f64>,
    v_max: Vec<f64>,
    step: i32,
}

impl OptState {
    fn new(opt: Optimizer, n: usize) -> Self {
        Self {
            opt,
            m: vec![0.0; n],
            v: vec![0.0; n],
            v_max: vec![0.0; n],
            step: 0,
        }
    }

    /// One update of `p` with gradient `g` (PyTorch's rules).
    fn apply(&mut self, p: &mut [f64], g: &[f64]) {
        self.step += 1;
        match self.opt {
            Optimizer::Adam {
                learning_rate,
                beta1,
                beta2,
                epsilon,
                amsgrad,
            } => {
                let bc1 = 1.0 - beta1.powi(self.step);
                let bc2 = 1.0 - beta2.powi(self.step);
                for i in 0..p.len() {
                    self.m[i] = beta1 * self.m[i] + (1.0 - beta1) * g[i];
                    self.v[i] = beta2 * self.v[i] + (1.0 - beta2) * g[i] * g[i];
                    let v = if amsgrad {
                        self.v_max[i] = self.v_max[i].max(self.v[i]);
                        self.v_max[i]
                    } else {
                        self.v[i]
                    };
                    p[i] -= learning_rate / bc1 * self.m[i] / ((v / bc2).sqrt() + epsilon);
                }
            }
            Optimizer::Sgd {
                learning_rate,
                momentum,
            } => {
                for i in 0..p.len() {
                    // PyTorch: the first step's buffer is the gradient itself
                    self.m[i] = if self.step == 1 {
                        g[i]
                    } else {
                        momentum * self.m[i] + g[i]
                    };
                    p[i] -= learning_rate * self.m[i];
                }
            }
        }
    }
}

/// A loss over a batch's outputs: fills `d_out` with `∂L/∂out` and returns the summed
/// (unnormalized) loss and the normalizer of the batch.
trait Head {
    fn k(&self) -> usize;
    /// `idx`: the batch's sample indices (in packed order).
    fn loss(&self, idx: &[usize], out: &[f64], d_out: &mut [f64]) -> f64;
}

/// Softmax cross-entropy with optional class weights; targets are column indices.
pub(crate) struct CrossEntropy {
    pub target: Vec<usize>,
    pub weight: Vec<f64>,
    pub k: usize,
}

impl Head for CrossEntropy {
    fn k(&self) -> usize {
        self.k
    }
    fn loss(&self, idx: &[usize], out: &[f64], d_out: &mut [f64]) -> f64 {
        let k = self.k;
        let norm: f64 = idx.iter().map(|&i| self.weight[self.target[i]]).sum();
        let mut total = 0.0;
        for (j, &i) in idx.iter().enumerate() {
            let o = &out[j * k..(j + 1) * k];
            let d = &mut d_out[j * k..(j + 1) * k];
            let mx = o.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let s: f64 = o.iter().map(|v| (v - mx).exp()).sum();
            let lse = mx + s.ln();
            let (y, w) = (self.target[i], self.weight[self.target[i]]);
            total += w * (lse - o[y]);
            for (q, dv) in d.iter_mut().enumerate() {
                let p = (o[q] - lse).exp();
                *dv = w * (p - if q == y { 1.0 } else { 0.0 }) / norm;
            }
        }
        total / norm
    }
}

/// Regression loss on a single output.
pub(crate) struct Regression {
    pub target: Vec<f64>,
    pub loss: RegressionLoss,
}

impl Head for Regression {
    fn k(&self) -> usize {
        1
    }
    fn loss(&self, idx: &[usize], out: &[f64], d_out: &mut [f64]) -> f64 {
        let n = idx.len() as f64;
        let mut total = 0.0;
        for (j, &i) in idx.iter().enumerate() {
            let e = out[j] - self.target[i];
            let (l, d) = match self.loss {
                RegressionLoss::Mse => (e * e, 2.0 * e),
                RegressionLoss::SmoothL1 { beta } => {
                    if e.abs() < beta {
                        (0.5 * e * e / beta, e / beta)
                    } else {
                        (e.abs() - 0.5 * beta, e.signum())
                    }
                }
            };
            total += l;
            d_out[j] = d / n;
        }
        total / n
    }
}

/// The result of a training run.
pub(crate) struct Trained {
    pub weights: LstmWeights,
    pub loss_curve: Vec<f64>,
}

/// Mini-batches of one epoch: a seeded shuffle of the samples, cut into batches, each
/// sorted by length (longest first) for packing.
pub(crate) fn epoch_batches(lens: &[usize], batch: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..lens.len()).collect();
    order.shuffle(rng);
    order
        .chunks(batch)
        .map(|c| {
            let mut c = c.to_vec();
            c.sort_by_key(|&i| std::cmp::Reverse(lens[i]));
            c
        })
        .collect()
}

/// Mini-batch training of a freshly initialised network; the loss of an epoch is the
/// mean of its batch losses.
/// Per-channel mean and standard deviation over every frame of `sequences` (sd 1 for a
/// constant channel).
fn channel_stats(sequences: &[Array2<f64>]) -> (Vec<f64>, Vec<f64>) {
    let c = sequences[0].ncols();
    let n: usize = sequences.iter().map(|s| s.nrows()).sum();
    let mut mean = vec![0.0; c];
    for s in sequences {
        for row in s.rows() {
            for (m, v) in mean.iter_mut().zip(row) {
                *m += v;
            }
        }
    }
    mean.iter_mut().for_each(|m| *m /= n as f64);
    let mut var = vec![0.0; c];
    for s in sequences {
        for row in s.rows() {
            for ((q, v), m) in var.iter_mut().zip(row).zip(&mean) {
                *q += (v - m) * (v - m);
            }
        }
    }
    let sd = var
        .into_iter()
        .map(|q| {
            let sd = (q / n as f64).sqrt();
            if sd > 1e-12 * (1.0 + mean.iter().fold(0.0f64, |a, m| a.max(m.abs()))) {
                sd
            } else {
                1.0
            }
        })
        .collect();
    (mean, sd)
}

/// Fold the input scaling `x' = (x − μ) / σ` into the input kernel and the gate biases
/// (`to_raw`), or take it back out (`!to_raw`, for a warm start given in raw units).
fn fold_scaling(w: &mut LstmWeights, mean: &[f64], sd: &[f64], to_raw: bool) {
    for (c, (m, s)) in mean.iter().zip(sd).enumerate() {
        let mut row = w.kernel.row_mut(c);
        if to_raw {
            row.mapv_inplace(|k| k / s);
            // b_raw = b − Σ_c μ_c · W_raw[c, :]
            w.bias.scaled_add(-m, &row);
        } else {
            // b_std = b_raw + Σ_c μ_c · W_raw[c, :], then W_std = σ W_raw
            w.bias.scaled_add(*m, &row);
            row.mapv_inplace(|k| k * s);
        }
    }
}

fn train(
    arch: &Architecture,
    opt: Optimizer,
    sequences: &[Array2<f64>],
    head: &dyn Head,
    init: Option<LstmWeights>,
) -> Result<Trained> {
    if !arch.standardize {
        return train_raw(arch, opt, sequences, head, init);
    }
    let (mean, sd) = channel_stats(sequences);
    let scaled: Vec<Array2<f64>> = sequences
        .iter()
        .map(|s| {
            let mut z = s.clone();
            for mut row in z.rows_mut() {
                for ((v, m), d) in row.iter_mut().zip(&mean).zip(&sd) {
                    *v = (*v - m) / d;
                }
            }
            z
        })
        .collect();
    let init = init.map(|mut w| {
        fold_scaling(&mut w, &mean, &sd, false);
        w
    });
    let mut t = train_raw(arch, opt, &scaled, head, init)?;
    fold_scaling(&mut t.weights, &mean, &sd, true);
    Ok(t)
}

fn train_raw(
    arch: &Architecture,
    opt: Optimizer,
    sequences: &[Array2<f64>],
    head: &dyn Head,
    init: Option<LstmWeights>,
) -> Result<Trained> {
    let dims = Dims {
        c: sequences[0].ncols(),
        h: arch.hidden,
        d: arch.dense,
        k: head.k(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(arch.seed);
    let w0 = init.unwrap_or_else(|| LstmWeights::keras_init(dims, arch.seed));
    let mut p = w0.flatten();
    let mut state = OptState::new(opt, p.len());
    let mut grad = vec![0.0; p.len()];
    let lens: Vec<usize> = sequences.iter().map(|s| s.nrows()).collect();
    let mut loss_curve = Vec::with_capacity(arch.epochs);
    // buffers of the run, reused by every batch (no page faults per batch)
    let (mut packed, mut fw) = (Packed::default(), Forward::default());
    let mut scratch = BackwardScratch::default();
    for epoch in 0..arch.epochs {
        let batches = epoch_batches(&lens, arch.batch_size, &mut rng);
        let mut sum = 0.0;
        for idx in &batches {
            packed.fill(sequences, idx);
            forward_into(dims, &p, &packed, &mut fw);
            let mut d_out = vec![0.0; idx.len() * dims.k];
            sum += head.loss(idx, &fw.out, &mut d_out);
            backward(dims, &p, &packed, &fw, &d_out, &mut grad, &mut scratch);
            state.apply(&mut p, &grad);
        }
        let loss = sum / batches.len() as f64;
        if !loss.is_finite() || p.iter().any(|v| !v.is_finite()) {
            return Err(Error::unsupported(
                format!(
                    "training that diverged at epoch {epoch} (loss {loss}); lower the learning rate"
                ),
                "lstm",
            ));
        }
        loss_curve.push(loss);
    }
    Ok(Trained {
        weights: LstmWeights::from_flat(dims, &p),
        loss_curve,
    })
}

/// A fitted LSTM classifier: softmax probabilities over the training classes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedLstm {
    weights: LstmWeights,
    classes: Vec<usize>,
    batch_size: usize,
    loss_curve: Vec<f64>,
}

impl FittedLstm {
    /// A model from given weights (e.g. exported from Keras), for `classes` (one per output
    /// column).
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] when the blocks do not fit together or `classes` does not
    /// match the output width.
    pub fn from_weights(weights: LstmWeights, classes: Vec<usize>) -> Result<Self> {
        check_weights(&weights)?;
        if weights.out_kernel.ncols() != classes.len() {
            return Err(Error::shape(
                "classes vs output width",
                weights.out_kernel.ncols(),
                classes.len(),
            ));
        }
        Ok(Self {
            weights,
            classes,
            batch_size: 32,
            loss_curve: vec![],
        })
    }

    /// The weights.
    pub fn weights(&self) -> &LstmWeights {
        &self.weights
    }

    /// Training loss per epoch (mean over its mini-batches).
    pub fn loss_curve(&self) -> &[f64] {
        &self.loss_curve
    }

    /// Logits (before the softmax), sequences × classes.
    ///
    /// # Errors
    /// As [`FittedSequenceClassifier::scores`].
    pub fn logits(&self, sequences: &[Array2<f64>]) -> Result<Array2<f64>> {
        check_sequences(
            "sequences to predict",
            sequences,
            Some(self.weights.kernel.nrows()),
        )?;
        if sequences.is_empty() {
            return Ok(Array2::zeros((0, self.classes.len())));
        }
        Ok(self.weights.outputs(sequences, self.batch_size))
    }
}

fn check_weights(w: &LstmWeights) -> Result<()> {
    let h = w.recurrent.nrows();
    let checks = [
        ("recurrent kernel columns", 4 * h, w.recurrent.ncols()),
        ("input kernel columns", 4 * h, w.kernel.ncols()),
        ("gate biases", 4 * h, w.bias.len()),
        ("first linear layer rows", h, w.dense_kernel.nrows()),
        (
            "first linear bias",
            w.dense_kernel.ncols(),
            w.dense_bias.len(),
        ),
        (
            "second linear layer rows",
            w.dense_kernel.ncols(),
            w.out_kernel.nrows(),
        ),
        ("second linear bias", w.out_kernel.ncols(), w.out_bias.len()),
    ];
    for (what, want, got) in checks {
        if want != got {
            return Err(Error::shape(what, want, got));
        }
    }
    Ok(())
}

impl SequenceClassifier for Lstm {
    fn name(&self) -> &str {
        "lstm"
    }

    fn fit(
        &self,
        sequences: &[Array2<f64>],
        y: &[usize],
    ) -> Result<Box<dyn FittedSequenceClassifier>> {
        Ok(Box::new(self.fit_lstm(sequences, y)?))
    }
}

impl Lstm {
    /// [`SequenceClassifier::fit`] with the concrete model type.
    ///
    /// # Errors
    /// As [`SequenceClassifier::fit`]; [`Error::Unsupported`] when training diverges.
    pub fn fit_lstm(&self, sequences: &[Array2<f64>], y: &[usize]) -> Result<FittedLstm> {
        let classes = check_sequence_fit_input(sequences, y)?;
        let k = classes.len();
        let target: Vec<usize> = y
            .iter()
            .map(|c| classes.binary_search(c).unwrap_or_else(|_| unreachable!()))
            .collect();
        let mut counts = vec![0usize; k];
        for &t in &target {
            counts[t] += 1;
        }
        let weight = match self.params.class_weight {
            ClassWeight::Uniform => vec![1.0; k],
            ClassWeight::Balanced => counts
                .iter()
                .map(|&n| y.len() as f64 / (k as f64 * n as f64))
                .collect(),
        };
        let head = CrossEntropy { target, weight, k };
        let t = train(
            &self.params.arch,
            self.params.optimizer,
            sequences,
            &head,
            None,
        )?;
        Ok(FittedLstm {
            weights: t.weights,
            classes,
            batch_size: self.params.arch.batch_size,
            loss_curve: t.loss_curve,
        })
    }
}

#[typetag::serde(name = "lstm")]
impl FittedSequenceClassifier for FittedLstm {
    fn name(&self) -> &str {
        "lstm"
    }

    fn classes(&self) -> &[usize] {
        &self.classes
    }

    fn n_channels(&self) -> usize {
        self.weights.kernel.nrows()
    }

    fn scores(&self, sequences: &[Array2<f64>]) -> Result<Scores> {
        let mut values = self.logits(sequences)?;
        for mut row in values.rows_mut() {
            let mx = row.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            row.mapv_inplace(|v| (v - mx).exp());
            let s = row.sum();
            row.mapv_inplace(|v| v / s);
        }
        Ok(Scores {
            kind: ScoreKind::Probability,
            values,
        })
    }
}

/// A fitted LSTM regressor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedLstmRegressor {
    weights: LstmWeights,
    batch_size: usize,
    loss_curve: Vec<f64>,
}

impl FittedLstmRegressor {
    /// The weights.
    pub fn weights(&self) -> &LstmWeights {
        &self.weights
    }

    /// Training loss per epoch.
    pub fn loss_curve(&self) -> &[f64] {
        &self.loss_curve
    }

    /// Mean absolute error of the predictions for `sequences` against `y` (thesis 4.4's
    /// metric).
    ///
    /// # Errors
    /// As [`FittedSequenceRegressor::predict`], [`Error::ShapeMismatch`] on a length
    /// mismatch, [`Error::Empty`] for no sequences.
    pub fn mae(&self, sequences: &[Array2<f64>], y: &[f64]) -> Result<f64> {
        check_sequence_targets(sequences, y)?;
        let p = self.predict(sequences)?;
        Ok(p.iter().zip(y).map(|(a, b)| (a - b).abs()).sum::<f64>() / y.len() as f64)
    }
}

impl SequenceRegressor for LstmRegressor {
    fn name(&self) -> &str {
        "lstm_regressor"
    }

    fn fit(
        &self,
        sequences: &[Array2<f64>],
        y: &[f64],
    ) -> Result<Box<dyn FittedSequenceRegressor>> {
        Ok(Box::new(self.fit_lstm(sequences, y)?))
    }
}

impl LstmRegressor {
    /// [`SequenceRegressor::fit`] with the concrete model type.
    ///
    /// # Errors
    /// As [`SequenceRegressor::fit`]; [`Error::Unsupported`] when training diverges.
    pub fn fit_lstm(&self, sequences: &[Array2<f64>], y: &[f64]) -> Result<FittedLstmRegressor> {
        check_sequence_targets(sequences, y)?;
        let head = Regression {
            target: y.to_vec(),
            loss: self.params.loss,
        };
        let t = train(
            &self.params.arch,
            self.params.optimizer,
            sequences,
            &head,
            None,
        )?;
        Ok(FittedLstmRegressor {
            weights: t.weights,
            batch_size: self.params.arch.batch_size,
            loss_curve: t.loss_curve,
        })
    }
}

#[typetag::serde(name = "lstm_regressor")]
impl FittedSequenceRegressor for FittedLstmRegressor {
    fn name(&self) -> &str {
        "lstm_regressor"
    }

    fn n_channels(&self) -> usize {
        self.weights.kernel.nrows()
    }

    fn predict(&self, sequences: &[Array2<f64>]) -> Result<Vec<f64>> {
        check_sequences(
            "sequences to predict",
            sequences,
            Some(self.weights.kernel.nrows()),
        )?;
        if sequences.is_empty() {
            return Ok(vec![]);
        }
        Ok(self
            .weights
            .outputs(sequences, self.batch_size)
            .column(0)
            .to_vec())
    }
}

/// One training step with plain SGD (`lr`) of `weights` on `sequences` with the
/// cross-entropy of `y` (column indices), as Keras's `train_on_batch` does; returns the
/// batch loss before the step. Used by the golden test against Keras.
#[cfg(test)]
pub(crate) fn sgd_step_ce(
    weights: &LstmWeights,
    sequences: &[Array2<f64>],
    y: &[usize],
    lr: f64,
) -> (f64, LstmWeights) {
    let dims = weights.dims();
    let mut idx: Vec<usize> = (0..sequences.len()).collect();
    idx.sort_by_key(|&i| std::cmp::Reverse(sequences[i].nrows()));
    let head = CrossEntropy {
        target: y.to_vec(),
        weight: vec![1.0; dims.k],
        k: dims.k,
    };
    let mut p = weights.flatten();
    let packed = Packed::new(sequences, &idx);
    let fw = forward(dims, &p, &packed);
    let mut d_out = vec![0.0; idx.len() * dims.k];
    let loss = head.loss(&idx, &fw.out, &mut d_out);
    let mut g = vec![0.0; p.len()];
    backward(
        dims,
        &p,
        &packed,
        &fw,
        &d_out,
        &mut g,
        &mut BackwardScratch::default(),
    );
    for (v, gv) in p.iter_mut().zip(&g) {
        *v -= lr * gv;
    }
    (loss, LstmWeights::from_flat(dims, &p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_cross_entropy_gradient_matches_finite_differences() {
        let head = CrossEntropy {
            target: vec![0, 2, 1, 2],
            weight: vec![2.0, 0.5, 1.0],
            k: 3,
        };
        let idx = [3, 0, 2];
        let out = vec![0.3, -1.0, 2.0, 0.1, 0.2, -0.4, 1.5, 0.0, -2.0];
        let mut d = vec![0.0; 9];
        head.loss(&idx, &out, &mut d);
        for i in 0..9 {
            let mut o = out.clone();
            let mut s = vec![0.0; 9];
            o[i] += 1e-6;
            let lp = head.loss(&idx, &o, &mut s);
            o[i] -= 2e-6;
            let lm = head.loss(&idx, &o, &mut s);
            assert!(((lp - lm) / 2e-6 - d[i]).abs() < 1e-8);
        }
    }

    #[test]
    fn smooth_l1_is_quadratic_inside_beta_and_linear_outside() {
        let head = Regression {
            target: vec![0.0, 0.0],
            loss: RegressionLoss::SmoothL1 { beta: 1.0 },
        };
        let mut d = vec![0.0; 2];
        let l = head.loss(&[0, 1], &[0.5, -3.0], &mut d);
        assert!((l - (0.125 + 2.5) / 2.0).abs() < 1e-15);
        assert_eq!(d, vec![0.25, -0.5]);
    }

    #[test]
    fn amsgrad_keeps_the_largest_second_moment() {
        let mut s = OptState::new(Optimizer::amsgrad(), 1);
        let mut p = [0.0];
        s.apply(&mut p, &[1.0]);
        // first step of Adam moves by lr regardless of the gradient's scale
        assert!((p[0] + 1e-3).abs() < 1e-9);
        s.apply(&mut p, &[0.0]);
        assert!((s.v_max[0] - 0.001).abs() < 1e-15);
        assert!(s.v[0] < s.v_max[0]);
        let mut sgd = OptState::new(Optimizer::sgd_momentum(), 1);
        let mut q = [0.0];
        sgd.apply(&mut q, &[1.0]);
        sgd.apply(&mut q, &[1.0]);
        assert!((q[0] + 0.01 * (1.0 + 1.9)).abs() < 1e-15);
    }

    /// One SGD step (lr 0.1) of Keras on the golden problem of `tests/lstm.rs` (snippet
    /// there): loss before the step and every weight after it.
    #[test]
    fn one_sgd_step_matches_keras() {
        let g: serde_json::Value =
            serde_json::from_str(include_str!("../../tests/lstm_keras_golden.json")).unwrap();
        let w = |key: &str| -> Vec<Vec<f64>> {
            g[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| {
                    let v: Vec<f64> = match b.as_array().unwrap()[0].as_array() {
                        Some(_) => b
                            .as_array()
                            .unwrap()
                            .iter()
                            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                            .collect(),
                        None => b
                            .as_array()
                            .unwrap()
                            .iter()
                            .map(|x| x.as_f64().unwrap())
                            .collect(),
                    };
                    v
                })
                .collect()
        };
        let dims = Dims {
            c: 3,
            h: 4,
            d: 3,
            k: 2,
        };
        let before = LstmWeights::from_flat(dims, &w("weights").concat());
        let after = w("weights_after_sgd").concat();
        let seqs = super::super::golden_sequences();
        let (loss, stepped) = sgd_step_ce(&before, &seqs, &[0, 1, 1], 0.1);
        assert!(
            (loss - g["loss"].as_f64().unwrap()).abs() < 1e-10,
            "loss {loss}"
        );
        for (a, b) in stepped.flatten().iter().zip(&after) {
            assert!((a - b).abs() < 1e-10, "{a} vs {b}");
        }
    }

    #[test]
    fn batches_are_seeded_and_sorted_by_length() {
        let lens = [3, 9, 1, 4, 4, 7, 2];
        let a = epoch_batches(&lens, 3, &mut ChaCha8Rng::seed_from_u64(1));
        let b = epoch_batches(&lens, 3, &mut ChaCha8Rng::seed_from_u64(1));
        assert_eq!(a, b);
        let mut all: Vec<usize> = a.concat();
        all.sort_unstable();
        assert_eq!(all, (0..7).collect::<Vec<_>>());
        assert!(
            a.iter()
                .all(|c| c.windows(2).all(|w| lens[w[0]] >= lens[w[1]]))
        );
    }
}
