//! Reports: the documented `results.json` format ([`results`]), a Markdown report with
//! optional paper columns ([`markdown`]) and SVG plots drawn with plotters ([`plot`]).
//!
//! Every writer refuses to overwrite an existing file unless `force` is true
//! ([`crate::EvalError::WouldOverwrite`]) and creates missing parent directories.

pub mod markdown;
pub mod plot;
pub mod results;
pub mod squeeze;

use std::io::Write;
use std::path::Path;

pub use markdown::{
    PlotLinks, ReferenceClassifier, ReferenceColumns, ReferencePerClass, markdown_report,
    write_markdown,
};
pub use plot::{
    BandSeries, NamedPoints, Polyline, band_plot_svg, confusion_heatmap_svg, line_plot_svg,
    outline_plot_svg, roc_curves_svg, som_hits_svg,
};
pub use results::{
    ClassifierResult, DatasetInfo, ExperimentResults, PerClass, ProtocolInfo, RegressorResult,
    RepeatResult, Repeated, SCHEMA_VERSION, Timings, read_json, write_json,
};
pub use squeeze::squeeze_plots;

use crate::{EvalError, Result};

/// Draw one classifier's cross-validation figures into `dir`: the confusion heat map
/// (`{prefix}confusion_{name}.svg`) and, when some class has a defined curve, the
/// one-vs-rest ROC curves (`{prefix}roc_{name}.svg`) from the pooled `scores`. The files
/// are recorded in `plots` under the classifier's name; the paths written are returned.
///
/// # Errors
/// [`EvalError::WouldOverwrite`] without `force`; plotting and metric errors.
// Every argument is a distinct input of the two figures; a parameter struct would only
// rename them.
#[allow(clippy::too_many_arguments)]
pub fn classifier_plots(
    dir: &Path,
    prefix: &str,
    title: &str,
    result: &ClassifierResult,
    labels: &tactile_core::Labels,
    scores: ndarray::ArrayView2<'_, f64>,
    plots: &mut PlotLinks,
    force: bool,
) -> Result<Vec<std::path::PathBuf>> {
    let name = &result.name;
    let mut written = Vec::new();
    let cm = format!("{prefix}confusion_{name}.svg");
    confusion_heatmap_svg(
        dir.join(&cm),
        &format!("{title}{name}: confusion (row %)"),
        &labels.class_names,
        &result.confusion_row_percent,
        force,
    )?;
    written.push(dir.join(&cm));
    plots.confusion.insert(name.clone(), cm);
    let curves: Vec<(String, crate::metrics::RocCurve)> =
        crate::metrics::one_vs_rest_roc(&labels.y, scores)?
            .into_iter()
            .zip(&labels.class_names)
            .filter_map(|(c, n)| c.map(|c| (n.clone(), c)))
            .collect();
    if !curves.is_empty() {
        let roc = format!("{prefix}roc_{name}.svg");
        roc_curves_svg(
            dir.join(&roc),
            &format!("{title}{name}: one-vs-rest ROC"),
            &curves,
            force,
        )?;
        written.push(dir.join(&roc));
        plots.roc.insert(name.clone(), roc);
    }
    Ok(written)
}

/// `value` as pretty JSON into `path` ([`write_new`]): the reproductions' `results.json`.
///
/// # Errors
/// [`EvalError::Format`] when it cannot be serialized; as [`write_new`].
pub(crate) fn write_pretty_json<T: serde::Serialize>(
    path: &Path,
    value: &T,
    force: bool,
) -> Result<()> {
    let body = serde_json::to_string_pretty(value).map_err(|e| EvalError::Format {
        path: path.to_path_buf(),
        line: 0,
        reason: format!("cannot serialize the results: {e}"),
    })?;
    write_new(path, body.as_bytes(), force)
}

/// Write `bytes` to `path`: parent directories are created; an existing file is an error
/// unless `force` (the check and the creation are one atomic `create_new` open).
pub(crate) fn write_new(path: &Path, bytes: &[u8], force: bool) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| EvalError::io(dir, e))?;
    }
    let mut f = crate::io::create_file(path, force)?;
    f.write_all(bytes).map_err(|e| EvalError::io(path, e))
}
