//! Training ([`Mlp`] as a [`Classifier`]: Adam on mini-batches, restarts) and the fitted
//! network [`FittedMlp`].

use ndarray::{Array1, Array2, ArrayView2, ArrayViewMut2, Axis, Slice, Zip};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use tactile_core::{
    Classifier, FittedClassifier, Result, ScoreKind, Scores, check_fit_input, check_predict_input,
};

use super::hyperparams::{Activation, Loss, Mlp, MlpParams, Output};
use crate::linalg::gemm;

/// Weights of the network: `hidden = act(x·w1 + b1)`, `out = output(hidden·w2 + b2)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Net {
    w1: Array2<f64>,
    b1: Array1<f64>,
    w2: Array2<f64>,
    b2: Array1<f64>,
}

impl Net {
    fn zeros(d: usize, h: usize, k: usize) -> Self {
        Self {
            w1: Array2::zeros((d, h)),
            b1: Array1::zeros(h),
            w2: Array2::zeros((h, k)),
            b2: Array1::zeros(k),
        }
    }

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

    fn sq_weights(&self) -> f64 {
        self.w1.iter().map(|v| v * v).sum::<f64>() + self.w2.iter().map(|v| v * v).sum::<f64>()
    }
}

/// `z ← act(z + b)` row by row, in one pass over the buffer.
fn bias_activate(act: Activation, z: &mut ArrayViewMut2<'_, f64>, b: &Array1<f64>) {
    fn each(z: &mut ArrayViewMut2<'_, f64>, b: &Array1<f64>, f: impl Fn(f64) -> f64) {
        for mut row in z.rows_mut() {
            Zip::from(&mut row).and(b).for_each(|v, &b| *v = f(*v + b));
        }
    }
    match act {
        Activation::Relu => each(z, b, |v| v.max(0.0)),
        Activation::Tanh => each(z, b, f64::tanh),
        Activation::Logistic => each(z, b, |v| 1.0 / (1.0 + (-v).exp())),
    }
}

fn output_fn(out: Output, z: &mut ArrayViewMut2<'_, f64>) {
    match out {
        Output::Identity => {}
        Output::Sigmoid => z.mapv_inplace(|v| 1.0 / (1.0 + (-v).exp())),
        Output::Softmax => {
            for mut row in z.rows_mut() {
                let m = row.fold(f64::NEG_INFINITY, |a, &b| a.max(b));
                row.mapv_inplace(|v| (v - m).exp());
                let s = row.sum();
                row.mapv_inplace(|v| v / s);
            }
        }
    }
}

/// Forward pass on `x` into `hidden` (rows × h) and `out` (rows × k).
fn forward(
    net: &Net,
    act: Activation,
    output: Output,
    x: &ArrayView2<'_, f64>,
    hidden: &mut ArrayViewMut2<'_, f64>,
    out: &mut ArrayViewMut2<'_, f64>,
) {
    gemm(x.view(), net.w1.view(), hidden);
    bias_activate(act, hidden, &net.b1);
    gemm(hidden.view(), net.w2.view(), out);
    *out += &net.b2;
    output_fn(output, out);
}

/// Data loss (without the L2 term) of outputs `o` against one-hot targets `y`, summed
/// over the rows (divide by the row count for the mean).
fn data_loss_sum(loss: Loss, o: ArrayView2<'_, f64>, y: ArrayView2<'_, f64>) -> f64 {
    match loss {
        Loss::CrossEntropy => {
            let eps = f64::EPSILON;
            Zip::from(o).and(y).fold(0.0, |acc, &p, &t| {
                if t > 0.0 {
                    acc - t * p.clamp(eps, 1.0 - eps).ln()
                } else {
                    acc
                }
            })
        }
        Loss::LeastSquares => {
            0.5 * Zip::from(o)
                .and(y)
                .fold(0.0, |acc, &p, &t| acc + (p - t) * (p - t))
        }
    }
}

/// `d ← d · act'(a)` for the hidden deltas `d` and activations `a`, and `db ← Σ_rows d`
/// (the bias gradient), in one pass.
fn backprop_activation(
    act: Activation,
    d: &mut ArrayViewMut2<'_, f64>,
    a: ArrayView2<'_, f64>,
    db: &mut Array1<f64>,
) {
    fn each(
        d: &mut ArrayViewMut2<'_, f64>,
        a: ArrayView2<'_, f64>,
        db: &mut Array1<f64>,
        f: impl Fn(f64, f64) -> f64,
    ) {
        db.fill(0.0);
        for (mut dr, ar) in d.rows_mut().into_iter().zip(a.rows()) {
            Zip::from(&mut dr)
                .and(&ar)
                .and(&mut *db)
                .for_each(|d, &a, g| {
                    *d = f(*d, a);
                    *g += *d;
                });
        }
    }
    match act {
        // branch-free: the sign of a hidden unit is a coin flip to the predictor
        Activation::Relu => each(d, a, db, |d, a| if a > 0.0 { d } else { 0.0 }),
        Activation::Tanh => each(d, a, db, |d, a| d * (1.0 - a * a)),
        Activation::Logistic => each(d, a, db, |d, a| d * (a * (1.0 - a))),
    }
}

/// Reusable buffers of one training run (no allocation per batch).
struct Work {
    xb: Array2<f64>,
    yb: Array2<f64>,
    hidden: Array2<f64>,
    out: Array2<f64>,
    d2: Array2<f64>,
    d1: Array2<f64>,
    grad: Net,
    m: Net,
    v: Net,
}

fn adam(
    p: &mut Array2<f64>,
    g: &Array2<f64>,
    m: &mut Array2<f64>,
    v: &mut Array2<f64>,
    c: &AdamStep,
) {
    Zip::from(p)
        .and(g)
        .and(m)
        .and(v)
        .for_each(|p, &g, m, v| c.apply(p, g, m, v));
}

fn adam1(
    p: &mut Array1<f64>,
    g: &Array1<f64>,
    m: &mut Array1<f64>,
    v: &mut Array1<f64>,
    c: &AdamStep,
) {
    Zip::from(p)
        .and(g)
        .and(m)
        .and(v)
        .for_each(|p, &g, m, v| c.apply(p, g, m, v));
}

struct AdamStep {
    beta1: f64,
    beta2: f64,
    lr_t: f64,
    eps: f64,
}

impl AdamStep {
    #[inline]
    fn apply(&self, p: &mut f64, g: f64, m: &mut f64, v: &mut f64) {
        *m = self.beta1 * *m + (1.0 - self.beta1) * g;
        *v = self.beta2 * *v + (1.0 - self.beta2) * g * g;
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

fn train_once(p: &MlpParams, x: ArrayView2<'_, f64>, y1h: &Array2<f64>, seed: u64) -> Run {
    let (n, d) = x.dim();
    let k = y1h.ncols();
    let h = p.hidden;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut net = Net::glorot(d, h, k, p.activation, &mut rng);
    let bs = p.batch_size.unwrap_or(200).min(n);
    let mut w = Work {
        xb: Array2::zeros((bs, d)),
        yb: Array2::zeros((bs, k)),
        hidden: Array2::zeros((bs, h)),
        out: Array2::zeros((bs, k)),
        d2: Array2::zeros((bs, k)),
        d1: Array2::zeros((bs, h)),
        grad: Net::zeros(d, h, k),
        m: Net::zeros(d, h, k),
        v: Net::zeros(d, h, k),
    };
    let mut order: Vec<usize> = (0..n).collect();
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
            let mut xb = w.xb.slice_axis_mut(Axis(0), Slice::from(0..m));
            let mut yb = w.yb.slice_axis_mut(Axis(0), Slice::from(0..m));
            for (r, &i) in chunk.iter().enumerate() {
                xb.row_mut(r).assign(&x.row(i));
                yb.row_mut(r).assign(&y1h.row(i));
            }
            let xb = xb.view();
            let mut hidden = w.hidden.slice_axis_mut(Axis(0), Slice::from(0..m));
            let mut out = w.out.slice_axis_mut(Axis(0), Slice::from(0..m));
            forward(&net, p.activation, p.output, &xb, &mut hidden, &mut out);
            let batch_loss = data_loss_sum(p.loss, out.view(), yb.view()) / mf
                + 0.5 * p.alpha * net.sq_weights() / mf;
            acc += batch_loss * mf;

            // output deltas, already divided by the batch size
            let mut d2 = w.d2.slice_axis_mut(Axis(0), Slice::from(0..m));
            match (p.loss, p.output) {
                (Loss::CrossEntropy, _) | (Loss::LeastSquares, Output::Identity) => {
                    Zip::from(&mut d2)
                        .and(&out)
                        .and(&yb)
                        .for_each(|d, &o, &t| *d = (o - t) / mf);
                }
                (Loss::LeastSquares, Output::Sigmoid) => {
                    Zip::from(&mut d2)
                        .and(&out)
                        .and(&yb)
                        .for_each(|d, &o, &t| *d = (o - t) * o * (1.0 - o) / mf);
                }
                (Loss::LeastSquares, Output::Softmax) => {
                    for ((mut dr, orow), yrow) in
                        d2.rows_mut().into_iter().zip(out.rows()).zip(yb.rows())
                    {
                        let dot: f64 = Zip::from(&orow)
                            .and(&yrow)
                            .fold(0.0, |a, &o, &t| a + (o - t) * o);
                        Zip::from(&mut dr)
                            .and(&orow)
                            .and(&yrow)
                            .for_each(|d, &o, &t| *d = o * ((o - t) - dot) / mf);
                    }
                }
            }
            let reg = p.alpha / mf;
            gemm(hidden.t(), d2.view(), &mut w.grad.w2.view_mut());
            w.grad.w2.scaled_add(reg, &net.w2);
            w.grad.b2.fill(0.0);
            for r in d2.rows() {
                w.grad.b2 += &r;
            }
            let mut d1 = w.d1.slice_axis_mut(Axis(0), Slice::from(0..m));
            gemm(d2.view(), net.w2.t(), &mut d1);
            backprop_activation(p.activation, &mut d1, hidden.view(), &mut w.grad.b1);
            gemm(xb.t(), d1.view(), &mut w.grad.w1.view_mut());
            w.grad.w1.scaled_add(reg, &net.w1);

            t = t.saturating_add(1);
            let step = AdamStep {
                beta1: p.beta1,
                beta2: p.beta2,
                lr_t: p.learning_rate * (1.0 - p.beta2.powi(t)).sqrt() / (1.0 - p.beta1.powi(t)),
                eps: p.epsilon,
            };
            adam(&mut net.w1, &w.grad.w1, &mut w.m.w1, &mut w.v.w1, &step);
            adam1(&mut net.b1, &w.grad.b1, &mut w.m.b1, &mut w.v.b1, &step);
            adam(&mut net.w2, &w.grad.w2, &mut w.m.w2, &mut w.v.w2, &step);
            adam1(&mut net.b2, &w.grad.b2, &mut w.m.b2, &mut w.v.b2, &step);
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
    let final_loss = full_loss(p, &net, x, y1h);
    Run {
        net,
        loss_curve,
        converged,
        final_loss,
    }
}

/// Objective on the whole training set: mean data loss + `alpha/(2N) Σ W²`.
fn full_loss(p: &MlpParams, net: &Net, x: ArrayView2<'_, f64>, y1h: &Array2<f64>) -> f64 {
    let n = x.nrows();
    let mut hidden = Array2::zeros((n, p.hidden));
    let mut out = Array2::zeros((n, y1h.ncols()));
    forward(
        net,
        p.activation,
        p.output,
        &x,
        &mut hidden.view_mut(),
        &mut out.view_mut(),
    );
    let nf = n as f64;
    data_loss_sum(p.loss, out.view(), y1h.view()) / nf + 0.5 * p.alpha * net.sq_weights() / nf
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
        let mut y1h = Array2::zeros((x.nrows(), k));
        for (i, label) in y.iter().enumerate() {
            if let Ok(c) = classes.binary_search(label) {
                y1h[[i, c]] = 1.0;
            }
        }
        let mut seeds = ChaCha8Rng::seed_from_u64(p.seed);
        let mut best: Option<Run> = None;
        let mut restart_losses = Vec::with_capacity(p.n_restarts);
        for _ in 0..p.n_restarts {
            let run = train_once(p, x, &y1h, seeds.random::<u64>());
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
        let n = x.nrows();
        let mut hidden = Array2::zeros((n, self.hidden));
        let mut out = Array2::zeros((n, self.classes.len()));
        forward(
            &self.net,
            self.activation,
            self.output,
            &x,
            &mut hidden.view_mut(),
            &mut out.view_mut(),
        );
        Ok(out)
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
    use ndarray::array;
    use tactile_core::testkit::{ClassifierChecks, check_classifier};
    use tactile_core::{Error, ParamGuard};

    fn small(p: MlpParams) -> Mlp {
        p.check().unwrap()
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
