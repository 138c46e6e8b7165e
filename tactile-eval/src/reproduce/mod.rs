//! Paper reproductions on the built-in simulated devices: each writes `report.md` and
//! `results.json` (plus SVG plots) into `<out_dir>/paperN/`, with the paper's numbers from
//! `../shared/reference/` in adjacent columns.

use std::path::{Path, PathBuf};

use crate::{EvalError, Result};

/// Options shared by every reproduction.
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// Output directory; each paper writes into `out_dir/paperN/`.
    pub out_dir: PathBuf,
    /// Seed of every random thing.
    pub seed: u64,
    /// Smaller runs for a quick look (documented per paper).
    pub quick: bool,
    /// Overwrite existing output files.
    pub force: bool,
}

/// What a reproduction produced.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Paper number.
    pub paper: u8,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Lines to print on the terminal (the side-by-side tables).
    pub text: String,
}

/// The shared folder (papers, reference numbers, data): `$TACTILE_SHARED` if set, else
/// `../shared` beside the repository this crate was built from, else `../shared` from the
/// working directory.
pub fn shared_dir() -> PathBuf {
    if let Some(p) = std::env::var_os("TACTILE_SHARED") {
        return PathBuf::from(p);
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared");
    if built.is_dir() {
        return built;
    }
    PathBuf::from("../shared")
}

/// Read a reference JSON of `../shared/reference/`, or `None` (with the reason) when absent.
pub fn load_reference(file: &str) -> std::result::Result<serde_json::Value, String> {
    let path = shared_dir().join("reference").join(file);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Create `dir` (and parents).
///
/// # Errors
/// [`EvalError::Io`].
pub fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| EvalError::io(dir, e))
}

/// The output folder `out_dir/<paper>/` (created) and its `results.json` and `report.md`
/// paths, after checking neither exists unless `force`: a reproduction fails before doing
/// any work rather than after.
///
/// # Errors
/// [`EvalError::WouldOverwrite`], [`EvalError::Io`].
pub fn prepare_output(opts: &ReproduceOptions, paper: &str) -> Result<(PathBuf, PathBuf, PathBuf)> {
    let dir = opts.out_dir.join(paper);
    let json = dir.join("results.json");
    let md = dir.join("report.md");
    if let Some(p) = [&json, &md].into_iter().find(|p| p.exists() && !opts.force) {
        return Err(EvalError::WouldOverwrite { path: p.clone() });
    }
    ensure_dir(&dir)?;
    Ok((dir, json, md))
}

/// Papers that have a reproduction in this version, and for the others why not.
pub fn status(paper: u8) -> std::result::Result<(), &'static str> {
    match paper {
        1..=5 => Ok(()),
        _ => Err("there are five papers"),
    }
}

pub mod paper1;
pub mod paper2;
pub mod paper3;
pub mod paper4;
pub mod paper5;

/// Run paper `paper`'s reproduction.
///
/// # Errors
/// [`EvalError::Core`] (`Unsupported`) for papers without a reproduction,
/// or the reproduction's error.
pub fn run(paper: u8, opts: &ReproduceOptions) -> Result<Summary> {
    match paper {
        1 => paper1::run(opts),
        2 => paper2::run(opts),
        3 => paper3::run(opts),
        4 => paper4::run(opts),
        5 => paper5::run(opts),
        p => Err(EvalError::Core(tactile_core::Error::unsupported(
            format!("reproducing paper {p}"),
            status(p).err().unwrap_or("this version"),
        ))),
    }
}
