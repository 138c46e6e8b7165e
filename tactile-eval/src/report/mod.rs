//! Reports: the documented `results.json` format ([`results`]), a Markdown report with
//! optional paper columns ([`markdown`]) and SVG plots drawn with plotters ([`plot`]).
//!
//! Every writer refuses to overwrite an existing file unless `force` is true
//! ([`crate::EvalError::WouldOverwrite`]) and creates missing parent directories.

pub mod markdown;
pub mod plot;
pub mod results;

use std::io::Write;
use std::path::Path;

pub use markdown::{
    PlotLinks, ReferenceClassifier, ReferenceColumns, ReferencePerClass, markdown_report,
    write_markdown,
};
pub use plot::{
    NamedPoints, Polyline, confusion_heatmap_svg, line_plot_svg, outline_plot_svg, roc_curves_svg,
};
pub use results::{
    ClassifierResult, DatasetInfo, ExperimentResults, PerClass, ProtocolInfo, RegressorResult,
    SCHEMA_VERSION, Timings, read_json, write_json,
};

use crate::{EvalError, Result};

/// Write `bytes` to `path`: parent directories are created; an existing file is an error
/// unless `force` (the check and the creation are one atomic `create_new` open).
pub(crate) fn write_new(path: &Path, bytes: &[u8], force: bool) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| EvalError::io(dir, e))?;
    }
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true);
    if force {
        opts.create(true).truncate(true);
    } else {
        opts.create_new(true);
    }
    let mut f = opts.open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            EvalError::WouldOverwrite {
                path: path.to_path_buf(),
            }
        } else {
            EvalError::io(path, e)
        }
    })?;
    f.write_all(bytes).map_err(|e| EvalError::io(path, e))
}
