//! proptest strategies for frames, images, sequences and datasets (feature
//! `proptest-support`), so every crate's property tests draw from the same generators.

use ndarray::{Array2, Array3};
use proptest::prelude::*;

use crate::{Frame, Labels, PadReading, TabularDataset, Unit};

/// A frame with one pad of `n_taxels` values in `0..max_value`, a time in `0..10 s`.
pub fn frame(n_taxels: usize, max_value: f64) -> impl Strategy<Value = Frame> {
    (
        0.0..10.0f64,
        proptest::collection::vec(0.0..max_value, n_taxels),
    )
        .prop_map(|(t, values)| Frame {
            time_s: t,
            pads: vec![PadReading {
                pad: "pad".into(),
                unit: Unit::Raw,
                values,
            }],
            ..Frame::default()
        })
}

/// A `rows × cols` image with values in `0..max_value`.
pub fn image(rows: usize, cols: usize, max_value: f64) -> impl Strategy<Value = Array2<f64>> {
    proptest::collection::vec(0.0..max_value, rows * cols)
        .prop_map(move |v| Array2::from_shape_vec((rows, cols), v).expect("sizes agree"))
}

/// A stack of `n` images (`n × rows × cols`).
pub fn images(
    n: usize,
    rows: usize,
    cols: usize,
    max_value: f64,
) -> impl Strategy<Value = Array3<f64>> {
    proptest::collection::vec(0.0..max_value, n * rows * cols)
        .prop_map(move |v| Array3::from_shape_vec((n, rows, cols), v).expect("sizes agree"))
}

/// A time × channels sequence whose length is drawn from `len`.
pub fn sequence(
    len: std::ops::Range<usize>,
    channels: usize,
) -> impl Strategy<Value = Array2<f64>> {
    len.prop_flat_map(move |t| {
        proptest::collection::vec(-1.0..1.0f64, t * channels)
            .prop_map(move |v| Array2::from_shape_vec((t, channels), v).expect("sizes agree"))
    })
}

/// A tabular dataset of `n` samples (drawn from `n_range`), `d` features, `n_classes`
/// classes (every class present when `n >= n_classes`) and `n_groups` groups; labels and
/// groups are drawn independently, so a group may hold several classes.
pub fn tabular_dataset(
    n_range: std::ops::Range<usize>,
    d: usize,
    n_classes: usize,
    n_groups: usize,
) -> impl Strategy<Value = TabularDataset> {
    n_range.prop_flat_map(move |n| {
        (
            proptest::collection::vec(-10.0..10.0f64, n * d),
            proptest::collection::vec(0..n_classes, n),
            proptest::collection::vec(0..n_groups.max(1), n),
        )
            .prop_map(move |(v, mut y, g)| {
                for (i, yi) in y.iter_mut().enumerate().take(n_classes.min(n)) {
                    *yi = i;
                }
                let labels = Labels::with_groups(
                    (0..n_classes).map(|c| format!("class{c}")).collect(),
                    y,
                    g.iter().map(|k| format!("g{k}")).collect(),
                )
                .expect("valid by construction");
                TabularDataset::new(
                    Array2::from_shape_vec((n, d), v).expect("sizes agree"),
                    (0..d).map(|j| format!("f{j}")).collect(),
                    labels,
                )
                .expect("valid by construction")
            })
    })
}
