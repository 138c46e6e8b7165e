//! The ST Robotics R-12 arm as a Cartesian raster scanner with the TakkTile fingertip
//! (paper 4, sections 2.1–2.3), implementing [`Gripper`].
//!
//! # The scan grids
//!
//! Paper 4 explores a 100 × 100 mm area with steps x = 3 mm and y = 5 mm and obtains "an
//! array of 20x34x6". Its Table 1 fixes the numbering: pixel 558 is at (39, 80) mm and 559
//! at (42, 80) mm, i.e. pixels are numbered from 1, row-major, 34 per row, with
//! `x = 3 c`, `y = 5 r` from the origin (0, 0). Read as *tap points*, 34 columns 3 mm
//! apart span 0–99 mm and 20 rows 5 mm apart span 0–95 mm, both inside the 100 mm area;
//! read as *pixel cells*, 34 × 3 mm = 102 mm would overrun it. The simulator taps at grid
//! points: [`ScanConfig::coarse`] = origin (0, 0), 3 × 5 mm, 34 columns × 20 rows.
//!
//! The fine scan ("70x80 mm … 2x2 mm … the same data array … of 20x34x6") cannot be all
//! three at once. [`ScanConfig::fine`] keeps the array and the pixel: 34 × 20 taps 2 mm
//! apart (66 × 38 mm of tap points, 68 × 40 mm of cells), centred on the area's centre
//! (50, 50) — the 70 × 80 mm area is then *not* covered. [`ScanConfig::fine_full_area`]
//! keeps the area and the pixel: 35 × 40 taps (70 × 80 mm of cells), centred likewise.
//!
//! # A tap
//!
//! The finger starts at `z_start_mm` above the table and descends in `dz_mm` steps, one
//! fingertip frame per step, until any taxel's reading exceeds the stop threshold or the
//! finger reaches `z_min_mm` ([`TapConfig`]). The paper stops at "λ ≤ 160 kPa which is
//! below the max sensing value" (177 kPa); the threshold is kept *relative to the sensor's
//! range*, `range_min + 160/177 × span`, because the paper's absolute numbers exceed the
//! MPL115A2's calibrated 115 kPa (see [`crate::takktile::spec`]). The last frame is the
//! pixel's reading. Over air the finger stops at `z_min_mm`, above the table, and reads the
//! baselines plus noise. After the tap the finger retracts to `z_start_mm` and travels to
//! the next point.
//!
//! # Recordings
//!
//! Joints are the Cartesian axes `x_mm`, `y_mm`, `z_mm`, in millimetres
//! ([`tactile_core::JointUnit::Millimetres`]: paper 4's grid is in mm, so this device
//! reports mm; `JointSpec::to_si` converts).
//! - `"tap"`, configuration `[x_mm, y_mm]`: one frame per descent step.
//! - `"raster_scan"`, configuration `[origin_x_mm, origin_y_mm, step_x_mm, step_y_mm, cols,
//!   rows]`: one frame per pixel (row-major), the final frame of its tap;
//!   [`scan_from_recording`] turns it into a [`RasterScan`].
//!
//! `Action::speed` is not used (the descent speed is `dz_mm × rate_hz`).

use serde::{Deserialize, Serialize};
use tactile_core::ndarray::{Array2, Array3};
use tactile_core::{
    Action, Error, Frame, Gripper, JointSpec, ObjectId, PadSpec, RasterScan, Recording, Result,
};

use super::objects::{DEFAULT_THICKNESS_MM, ObjectKind, SimObject};
use super::procedure::{ScannerPhysics, ScannerShell};
use super::sim::ContactModel;
use super::spec::{
    DEFAULT_MAX_INDENTATION_MM, N_TAXELS, PAPER_MAX_KPA, PAPER_THRESHOLD_KPA, TakkTileSpec,
};

/// Name of the scanner device.
pub const DEVICE_NAME: &str = "r12-takktile-scanner";

/// The grid of tap points of one raster scan.
///
/// Tap `(r, c)` is at `(origin_mm[0] + c step_x_mm, origin_mm[1] + r step_y_mm)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanConfig {
    /// Position of tap (0, 0), mm.
    pub origin_mm: [f64; 2],
    /// Distance between columns, mm.
    pub step_x_mm: f64,
    /// Distance between rows, mm.
    pub step_y_mm: f64,
    /// Number of columns (taps along x).
    pub cols: usize,
    /// Number of rows (taps along y).
    pub rows: usize,
}

impl ScanConfig {
    /// Paper 4's scan: origin (0, 0), 3 × 5 mm steps, 34 columns × 20 rows = 680 taps.
    ///
    /// ```
    /// use tactile_hw::takktile::ScanConfig;
    /// let c = ScanConfig::coarse();
    /// assert_eq!((c.cols, c.rows), (34, 20));
    /// // Table 1: pixel 558 (1-based, row-major) is at (39, 80) mm.
    /// assert_eq!(c.pixel_xy_mm(557), (39.0, 80.0));
    /// ```
    pub fn coarse() -> Self {
        Self {
            origin_mm: [0.0, 0.0],
            step_x_mm: 3.0,
            step_y_mm: 5.0,
            cols: 34,
            rows: 20,
        }
    }

    /// The fine scan keeping the 34 × 20 array and the 2 × 2 mm pixel: taps span
    /// 66 × 38 mm from (17, 31) to (83, 69), centred on (50, 50). Does not cover the
    /// paper's 70 × 80 mm.
    pub fn fine() -> Self {
        Self {
            origin_mm: [17.0, 31.0],
            step_x_mm: 2.0,
            step_y_mm: 2.0,
            cols: 34,
            rows: 20,
        }
    }

    /// The fine scan keeping the 70 × 80 mm area and the 2 × 2 mm pixel: 35 × 40 taps
    /// from (16, 11) to (84, 89), centred on (50, 50).
    pub fn fine_full_area() -> Self {
        Self {
            origin_mm: [16.0, 11.0],
            step_x_mm: 2.0,
            step_y_mm: 2.0,
            cols: 35,
            rows: 40,
        }
    }

    /// Validate.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for zero rows or columns, non-positive steps or a
    /// non-finite origin.
    pub fn check(&self) -> Result<()> {
        if self.cols == 0 || self.rows == 0 {
            return Err(Error::param(
                "cols x rows",
                format!("{}x{}", self.cols, self.rows),
                "both must be at least 1",
            ));
        }
        if !(self.step_x_mm > 0.0
            && self.step_y_mm > 0.0
            && self.step_x_mm.is_finite()
            && self.step_y_mm.is_finite())
        {
            return Err(Error::param(
                "step_x_mm / step_y_mm",
                format!("{} / {}", self.step_x_mm, self.step_y_mm),
                "steps must be positive and finite",
            ));
        }
        if !self.origin_mm.iter().all(|v| v.is_finite()) {
            return Err(Error::param(
                "origin_mm",
                format!("{:?}", self.origin_mm),
                "must be finite",
            ));
        }
        Ok(())
    }

    /// Column coordinates, mm.
    pub fn x_mm(&self) -> Vec<f64> {
        (0..self.cols)
            .map(|c| self.origin_mm[0] + c as f64 * self.step_x_mm)
            .collect()
    }

    /// Row coordinates, mm.
    pub fn y_mm(&self) -> Vec<f64> {
        (0..self.rows)
            .map(|r| self.origin_mm[1] + r as f64 * self.step_y_mm)
            .collect()
    }

    /// Number of taps.
    pub fn n_pixels(&self) -> usize {
        self.rows * self.cols
    }

    /// Position of row-major pixel `i` (0-based), mm.
    pub fn pixel_xy_mm(&self, i: usize) -> (f64, f64) {
        (
            self.origin_mm[0] + (i % self.cols) as f64 * self.step_x_mm,
            self.origin_mm[1] + (i / self.cols) as f64 * self.step_y_mm,
        )
    }

    /// The rectangle of tap points `[x_min, y_min]`, `[x_max, y_max]`, mm.
    pub fn tap_area_mm(&self) -> ([f64; 2], [f64; 2]) {
        (
            self.origin_mm,
            [
                self.origin_mm[0] + (self.cols.saturating_sub(1)) as f64 * self.step_x_mm,
                self.origin_mm[1] + (self.rows.saturating_sub(1)) as f64 * self.step_y_mm,
            ],
        )
    }

    /// The `"raster_scan"` action configuration `[origin_x, origin_y, step_x, step_y, cols,
    /// rows]`.
    pub fn to_configuration(&self) -> Vec<f64> {
        vec![
            self.origin_mm[0],
            self.origin_mm[1],
            self.step_x_mm,
            self.step_y_mm,
            self.cols as f64,
            self.rows as f64,
        ]
    }

    /// Parse a `"raster_scan"` action configuration.
    ///
    /// ```
    /// use tactile_hw::takktile::ScanConfig;
    /// let c = ScanConfig::fine();
    /// assert_eq!(ScanConfig::from_configuration(&c.to_configuration()).unwrap(), c);
    /// assert!(ScanConfig::from_configuration(&[0.0, 0.0, 3.0, 5.0, 34.5, 20.0]).is_err());
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a length other than 6, non-integer or negative counts,
    /// or a config failing [`ScanConfig::check`].
    pub fn from_configuration(c: &[f64]) -> Result<Self> {
        if c.len() != 6 {
            return Err(Error::param(
                "raster_scan configuration",
                format!("{c:?}"),
                "expected [origin_x_mm, origin_y_mm, step_x_mm, step_y_mm, cols, rows]",
            ));
        }
        let count = |name: &str, v: f64| -> Result<usize> {
            if v.is_finite() && v >= 1.0 && v.fract() == 0.0 && v <= 1e6 {
                Ok(v as usize)
            } else {
                Err(Error::param(
                    name,
                    v,
                    "must be a whole number between 1 and 1e6",
                ))
            }
        };
        let s = Self {
            origin_mm: [c[0], c[1]],
            step_x_mm: c[2],
            step_y_mm: c[3],
            cols: count("cols", c[4])?,
            rows: count("rows", c[5])?,
        };
        s.check()?;
        Ok(s)
    }
}

/// How the arm taps, and where it may go.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TapConfig {
    /// Height of the finger surface above the table where a tap starts, mm.
    pub z_start_mm: f64,
    /// Lowest finger height of a tap, mm (must stay above the table, `> 0`).
    pub z_min_mm: f64,
    /// Descent per frame, mm.
    pub dz_mm: f64,
    /// Stop when a reading exceeds `range_min + stop_fraction × (range_max - range_min)`.
    pub stop_fraction: f64,
    /// Travel speed between tap points, mm/s.
    pub travel_speed_mm_per_s: f64,
    /// Reachable x, y rectangle `[x_min, y_min, x_max, y_max]`, mm.
    pub workspace_mm: [f64; 4],
}

impl Default for TapConfig {
    /// Start 1 mm above a [`DEFAULT_THICKNESS_MM`] object, descend in 0.05 mm steps (the
    /// order of the R-12's ±0.1 mm repeatability) to [`DEFAULT_MAX_INDENTATION_MM`] into
    /// it, stop at 160/177 of the range, travel at 50 mm/s, within the paper's
    /// 100 × 100 mm area.
    fn default() -> Self {
        Self {
            z_start_mm: DEFAULT_THICKNESS_MM + 1.0,
            z_min_mm: DEFAULT_THICKNESS_MM - DEFAULT_MAX_INDENTATION_MM,
            dz_mm: 0.05,
            stop_fraction: PAPER_THRESHOLD_KPA / PAPER_MAX_KPA,
            travel_speed_mm_per_s: 50.0,
            workspace_mm: [0.0, 0.0, 100.0, 100.0],
        }
    }
}

impl TapConfig {
    /// Validate.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] naming the bad field.
    pub fn check(&self) -> Result<()> {
        if !(self.z_min_mm > 0.0 && self.z_min_mm < self.z_start_mm && self.z_start_mm.is_finite())
        {
            return Err(Error::param(
                "z_min_mm / z_start_mm",
                format!("{} / {}", self.z_min_mm, self.z_start_mm),
                "need 0 < z_min_mm < z_start_mm (finite): the finger must stay above the table",
            ));
        }
        if !(self.dz_mm > 0.0 && self.dz_mm <= self.z_start_mm - self.z_min_mm) {
            return Err(Error::param(
                "dz_mm",
                self.dz_mm,
                "must be positive and at most z_start_mm - z_min_mm",
            ));
        }
        if !(self.stop_fraction > 0.0 && self.stop_fraction <= 1.0) {
            return Err(Error::param(
                "stop_fraction",
                self.stop_fraction,
                "must be in (0, 1]",
            ));
        }
        if !(self.travel_speed_mm_per_s > 0.0 && self.travel_speed_mm_per_s.is_finite()) {
            return Err(Error::param(
                "travel_speed_mm_per_s",
                self.travel_speed_mm_per_s,
                "must be positive and finite",
            ));
        }
        let w = self.workspace_mm;
        if !(w.iter().all(|v| v.is_finite()) && w[0] <= w[2] && w[1] <= w[3]) {
            return Err(Error::param(
                "workspace_mm",
                format!("{w:?}"),
                "must be finite [x_min, y_min, x_max, y_max] with min <= max",
            ));
        }
        Ok(())
    }

    /// Number of descent frames of a tap that runs to `z_min_mm`.
    pub fn n_steps(&self) -> usize {
        ((self.z_start_mm - self.z_min_mm) / self.dz_mm + 1e-9).floor() as usize + 1
    }
}

/// A simulated scan with its ground truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScanResult {
    /// The tactile image (rows × cols × 6).
    pub scan: RasterScan,
    /// The object that was scanned (its polygon in mm), `None` for an empty table.
    pub object: Option<SimObject>,
    /// The grid.
    pub config: ScanConfig,
    /// Finger height at which each tap ended, rows × cols, mm.
    pub stop_z_mm: Array2<f64>,
}

impl ScanResult {
    /// Ground truth per pixel: true where the tap point lies inside the object.
    pub fn truth_mask(&self) -> Array2<bool> {
        let x = &self.scan.x_mm;
        let y = &self.scan.y_mm;
        Array2::from_shape_fn((y.len(), x.len()), |(r, c)| {
            self.object.as_ref().is_some_and(|o| o.contains(x[c], y[r]))
        })
    }
}

/// The R-12 arm with the TakkTile fingertip over a table that holds at most one object.
///
/// ```
/// use tactile_core::{Action, Gripper};
/// use tactile_hw::takktile::{ObjectKind, R12Scanner, ScanConfig, SimObject, TakkTileSpec};
/// let mut s = R12Scanner::new(TakkTileSpec::paper_units(), Default::default(), 42).unwrap();
/// s.place(Some(SimObject::placed(ObjectKind::Square, [50.0, 50.0], 0.0).unwrap()));
/// let tap = s.execute(&Action { primitive: "tap".into(), configuration: vec![50.0, 50.0],
///     speed: 0.0 }).unwrap();
/// let last = tap.frames.last().unwrap();
/// assert_eq!(last.joint_positions.len(), 3);
/// // Over the square's middle every taxel reads above its Table 1 air value.
/// let air = [97.0, 39.0, 63.0, 104.0, 65.0, 73.0];
/// assert!(last.pads[0].values.iter().zip(air).all(|(v, a)| *v > a));
/// let r = s.scan(&ScanConfig::coarse()).unwrap();
/// assert_eq!(r.scan.pixels().dim(), (680, 6));
/// ```
#[derive(Debug, Clone)]
pub struct R12Scanner {
    physics: ScannerPhysics,
    shell: ScannerShell,
}

impl R12Scanner {
    /// A scanner with an empty table; all noise is drawn from `seed`.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad spec or tap config.
    pub fn new(spec: TakkTileSpec, tap: TapConfig, seed: u64) -> Result<Self> {
        let shell = ScannerShell::new(DEVICE_NAME, &spec, tap)?;
        let physics = ScannerPhysics::new(spec, tap.travel_speed_mm_per_s, seed)?;
        Ok(Self { physics, shell })
    }

    /// Put an object on the table (or clear it with `None`).
    pub fn place(&mut self, object: Option<SimObject>) {
        self.physics.place(object);
    }

    /// The object on the table.
    pub fn object(&self) -> Option<&SimObject> {
        self.physics.object()
    }

    /// The tap settings.
    pub fn tap_config(&self) -> &TapConfig {
        &self.shell.tap
    }

    /// The fingertip spec.
    pub fn spec(&self) -> &TakkTileSpec {
        self.physics.spec()
    }

    /// The reading a taxel must exceed to stop a tap, in the spec's unit.
    pub fn stop_threshold(&self) -> f64 {
        self.shell.threshold
    }

    /// The contact model.
    pub fn contact_model(&self) -> &ContactModel {
        self.physics.contact_model()
    }

    /// The simulated arm (pose, clock, object).
    pub fn physics(&self) -> &ScannerPhysics {
        &self.physics
    }

    fn check_object(&self) -> Result<()> {
        if let Some(o) = self.physics.object()
            && o.thickness_mm >= self.shell.tap.z_start_mm
        {
            return Err(Error::param(
                "object thickness_mm",
                o.thickness_mm,
                format!(
                    "the finger starts its taps at z = {} mm; raise z_start_mm above the object",
                    self.shell.tap.z_start_mm
                ),
            ));
        }
        Ok(())
    }

    fn object_id(&self) -> Option<ObjectId> {
        self.physics.object().map(|o| ObjectId {
            class: o.class.clone(),
            instance: o.class.clone(),
        })
    }

    /// Scan the table on the grid `cfg`.
    ///
    /// Complexity: O(pixels × (descent steps + footprint cells × object vertices)).
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad grid, a grid outside the workspace, or an object
    /// thicker than the tap's start height.
    pub fn scan(&mut self, cfg: &ScanConfig) -> Result<ScanResult> {
        self.check_object()?;
        let frames = self.shell.raster(&mut self.physics, cfg)?;
        let (scan, stops) = assemble(&frames, cfg, self.spec().unit)?;
        Ok(ScanResult {
            scan,
            object: self.physics.object().cloned(),
            config: *cfg,
            stop_z_mm: stops,
        })
    }
}

/// Pixel frames (row-major, as [`ScannerShell::raster`] returns them) to a scan and the
/// stop heights.
pub(crate) fn assemble(
    frames: &[Frame],
    cfg: &ScanConfig,
    unit: tactile_core::Unit,
) -> Result<(RasterScan, Array2<f64>)> {
    if frames.len() != cfg.n_pixels() {
        return Err(Error::shape(
            "pixel frames of the scan",
            cfg.n_pixels(),
            frames.len(),
        ));
    }
    let mut taxels = Array3::zeros((cfg.rows, cfg.cols, N_TAXELS));
    let mut stops = Array2::zeros((cfg.rows, cfg.cols));
    for (i, f) in frames.iter().enumerate() {
        let (r, c) = (i / cfg.cols, i % cfg.cols);
        let values = &f
            .pads
            .first()
            .ok_or_else(|| Error::shape("pads of a pixel frame", 1, 0))?
            .values;
        if values.len() != N_TAXELS {
            return Err(Error::shape(
                "taxels of a pixel frame",
                N_TAXELS,
                values.len(),
            ));
        }
        for (t, &v) in values.iter().enumerate() {
            taxels[[r, c, t]] = v;
        }
        stops[[r, c]] = f.joint_positions.get(2).copied().unwrap_or(f64::NAN);
    }
    Ok((
        RasterScan::new(cfg.x_mm(), cfg.y_mm(), taxels, unit)?,
        stops,
    ))
}

impl Gripper for R12Scanner {
    fn name(&self) -> &str {
        DEVICE_NAME
    }

    fn joints(&self) -> &[JointSpec] {
        &self.shell.joints
    }

    fn pads(&self) -> &[PadSpec] {
        &self.shell.pads
    }

    fn primitives(&self) -> Vec<String> {
        ScannerShell::primitives()
    }

    fn execute(&mut self, action: &Action) -> Result<Recording> {
        if ScannerShell::primitives().contains(&action.primitive) {
            self.check_object()?;
        }
        let object = self.object_id();
        self.shell.execute_core(&mut self.physics, action, object)
    }
}

/// Rebuild the [`RasterScan`] of a `"raster_scan"` recording: one frame per pixel, the
/// grid given by the distinct x and y joint positions (taken to 1 µm).
///
/// ```
/// use tactile_core::{Action, Gripper};
/// use tactile_hw::takktile::{R12Scanner, ScanConfig, TakkTileSpec, scan_from_recording};
/// let mut s = R12Scanner::new(TakkTileSpec::paper_units(), Default::default(), 1).unwrap();
/// let cfg = ScanConfig { cols: 4, rows: 3, ..ScanConfig::coarse() };
/// let rec = s.execute(&Action { primitive: "raster_scan".into(),
///     configuration: cfg.to_configuration(), speed: 0.0 }).unwrap();
/// let scan = scan_from_recording(&rec).unwrap();
/// assert_eq!((scan.rows(), scan.cols(), scan.n_taxels()), (3, 4, 6));
/// assert_eq!(scan.x_mm, vec![0.0, 3.0, 6.0, 9.0]);
/// ```
///
/// # Errors
/// [`Error::Empty`] without frames; [`Error::ShapeMismatch`] when a frame lacks the
/// x/y joints or a pad, when pads differ in size, or when the frames do not fill the grid
/// exactly once; [`Error::NonFinite`] from [`RasterScan::new`].
pub fn scan_from_recording(rec: &Recording) -> Result<RasterScan> {
    rec.validate()?;
    let key = |v: f64| (v * 1e3).round() as i64;
    let mut xs: Vec<i64> = Vec::new();
    let mut ys: Vec<i64> = Vec::new();
    for (i, f) in rec.frames.iter().enumerate() {
        if f.joint_positions.len() < 2 || f.pads.is_empty() {
            return Err(Error::shape(
                format!("frame {i} of the raster recording"),
                "joint positions [x_mm, y_mm, ..] and one pad",
                format!("{} joints, {} pads", f.joint_positions.len(), f.pads.len()),
            ));
        }
        xs.push(key(f.joint_positions[0]));
        ys.push(key(f.joint_positions[1]));
    }
    let mut ux = xs.clone();
    ux.sort_unstable();
    ux.dedup();
    let mut uy = ys.clone();
    uy.sort_unstable();
    uy.dedup();
    let (rows, cols) = (uy.len(), ux.len());
    if rows * cols != rec.frames.len() {
        return Err(Error::shape(
            "frames of the raster recording vs its grid",
            format!("{rows} rows x {cols} cols = {}", rows * cols),
            rec.frames.len(),
        ));
    }
    let n_t = rec.frames[0].pads[0].values.len();
    let mut taxels = Array3::zeros((rows, cols, n_t));
    let mut seen = vec![false; rows * cols];
    for (i, f) in rec.frames.iter().enumerate() {
        let r = uy.binary_search(&ys[i]).expect("collected above");
        let c = ux.binary_search(&xs[i]).expect("collected above");
        if std::mem::replace(&mut seen[r * cols + c], true) {
            return Err(Error::shape(
                format!("frame {i}: pixel ({r}, {c}) of the raster recording"),
                "each grid point once",
                "a repeated grid point",
            ));
        }
        for (t, &v) in f.pads[0].values.iter().enumerate() {
            taxels[[r, c, t]] = v;
        }
    }
    let to_mm = |v: &Vec<i64>| v.iter().map(|&k| k as f64 / 1e3).collect::<Vec<_>>();
    RasterScan::new(to_mm(&ux), to_mm(&uy), taxels, rec.frames[0].pads[0].unit)
}

/// Simulate `scans_per_object` scans of each of `kinds`, each with a fresh random
/// placement (centre inside the grid's tap area, random orientation) and fresh noise,
/// all derived from `seed`. Scans come grouped by kind in the order given.
///
/// ```
/// use tactile_hw::takktile::{ObjectKind, ScanConfig, TakkTileSpec, simulate_scans};
/// let cfg = ScanConfig { cols: 10, rows: 6, ..ScanConfig::coarse() };
/// let a = simulate_scans(&[ObjectKind::Square], 2, &cfg, &TakkTileSpec::paper_units(), 5).unwrap();
/// let b = simulate_scans(&[ObjectKind::Square], 2, &cfg, &TakkTileSpec::paper_units(), 5).unwrap();
/// assert_eq!(a, b);
/// assert_ne!(a[0].object, a[1].object);
/// ```
///
/// # Errors
/// As [`R12Scanner::new`] and [`R12Scanner::scan`].
pub fn simulate_scans(
    kinds: &[ObjectKind],
    scans_per_object: usize,
    config: &ScanConfig,
    spec: &TakkTileSpec,
    seed: u64,
) -> Result<Vec<ScanResult>> {
    config.check()?;
    let (lo, hi) = config.tap_area_mm();
    let mut out = Vec::with_capacity(kinds.len() * scans_per_object);
    for &kind in kinds {
        let kind_index = ObjectKind::ALL.iter().position(|&k| k == kind).unwrap_or(0) as u64;
        for j in 0..scans_per_object as u64 {
            // Two independent streams per scan (placement, sensor noise), keyed by the
            // seed, the kind and the scan number, so a kind's scans do not depend on
            // which other kinds are simulated in the same call.
            let s = splitmix64(splitmix64(splitmix64(seed) ^ kind_index) ^ j);
            let obj = SimObject::random_placement(kind, lo, hi, s)?;
            let mut sc = R12Scanner::new(spec.clone(), TapConfig::default(), splitmix64(s))?;
            sc.place(Some(obj));
            out.push(sc.scan(config)?);
        }
    }
    Ok(out)
}

/// SplitMix64's finaliser: decorrelates derived seeds.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::takktile::spec::TABLE1_AIR;

    fn scanner(seed: u64) -> R12Scanner {
        R12Scanner::new(TakkTileSpec::paper_units(), TapConfig::default(), seed).unwrap()
    }

    fn act(p: &str, c: Vec<f64>) -> Action {
        Action {
            primitive: p.into(),
            configuration: c,
            speed: 0.0,
        }
    }

    #[test]
    fn configs_reject_bad_values() {
        assert!(
            ScanConfig {
                cols: 0,
                ..ScanConfig::coarse()
            }
            .check()
            .is_err()
        );
        assert!(
            ScanConfig {
                step_x_mm: -3.0,
                ..ScanConfig::coarse()
            }
            .check()
            .is_err()
        );
        assert!(
            ScanConfig {
                origin_mm: [f64::NAN, 0.0],
                ..ScanConfig::coarse()
            }
            .check()
            .is_err()
        );
        assert!(ScanConfig::from_configuration(&[0.0; 5]).is_err());
        assert!(ScanConfig::from_configuration(&[0.0, 0.0, 3.0, 5.0, 0.0, 20.0]).is_err());
        let t = TapConfig::default();
        assert!(TapConfig { z_min_mm: 0.0, ..t }.check().is_err());
        assert!(TapConfig { z_min_mm: 7.0, ..t }.check().is_err());
        assert!(TapConfig { dz_mm: 0.0, ..t }.check().is_err());
        assert!(
            TapConfig {
                stop_fraction: 1.5,
                ..t
            }
            .check()
            .is_err()
        );
        assert!(
            TapConfig {
                travel_speed_mm_per_s: 0.0,
                ..t
            }
            .check()
            .is_err()
        );
        assert!(
            TapConfig {
                workspace_mm: [1.0, 0.0, 0.0, 1.0],
                ..t
            }
            .check()
            .is_err()
        );
        assert_eq!(t.n_steps(), 25);
    }

    #[test]
    fn presets_match_the_paper_grid() {
        let c = ScanConfig::coarse();
        assert_eq!(c.n_pixels(), 680);
        assert_eq!(c.tap_area_mm(), ([0.0, 0.0], [99.0, 95.0]));
        // Table 1: pixels 558..564 at x = 39..57, y = 80.
        for (k, p) in (558..=564).enumerate() {
            assert_eq!(c.pixel_xy_mm(p - 1), (39.0 + 3.0 * k as f64, 80.0));
        }
        assert_eq!(
            ScanConfig::fine().tap_area_mm(),
            ([17.0, 31.0], [83.0, 69.0])
        );
        let f = ScanConfig::fine_full_area();
        assert_eq!(f.tap_area_mm(), ([16.0, 11.0], [84.0, 89.0]));
        // Cells of 2 mm around the taps cover 70 x 80 mm.
        assert_eq!(f.cols as f64 * f.step_x_mm, 70.0);
        assert_eq!(f.rows as f64 * f.step_y_mm, 80.0);
    }

    #[test]
    fn execute_rejects_unknown_and_bad_actions() {
        let mut s = scanner(0);
        assert!(matches!(
            s.execute(&act("squeeze", vec![])),
            Err(Error::Unsupported { .. })
        ));
        assert!(matches!(
            s.execute(&act("tap", vec![1.0])),
            Err(Error::InvalidParam { .. })
        ));
        assert!(matches!(
            s.execute(&act("tap", vec![150.0, 0.0])),
            Err(Error::InvalidParam { .. })
        ));
        assert!(s.execute(&act("tap", vec![f64::NAN, 0.0])).is_err());
        let out = ScanConfig {
            origin_mm: [50.0, 50.0],
            ..ScanConfig::coarse()
        };
        assert!(
            s.execute(&act("raster_scan", out.to_configuration()))
                .is_err()
        );
        // A 10 mm thick block collides with the approach height.
        let block = SimObject::polygon(
            "block",
            &ObjectKind::Square.outline_mm(),
            10.0,
            [50.0, 50.0],
            0.0,
        )
        .unwrap();
        s.place(Some(block));
        assert!(s.execute(&act("tap", vec![50.0, 50.0])).is_err());
    }

    #[test]
    fn tap_over_air_runs_to_z_min_and_reads_baseline() {
        let mut s = scanner(4);
        let rec = s.execute(&act("tap", vec![10.0, 10.0])).unwrap();
        assert_eq!(rec.frames.len(), 25);
        assert!(rec.object.is_none());
        let last = rec.frames.last().unwrap();
        assert!((last.joint_positions[2] - 4.8).abs() < 1e-9);
        for (v, a) in last.pads[0].values.iter().zip(TABLE1_AIR) {
            assert!((v - a).abs() <= 2.0);
        }
        rec.validate().unwrap();
    }

    #[test]
    fn kilopascal_tap_stops_at_the_threshold() {
        let mut s = R12Scanner::new(TakkTileSpec::kilopascal(), TapConfig::default(), 2).unwrap();
        s.place(Some(
            SimObject::placed(ObjectKind::Circle, [50.0, 50.0], 0.0).unwrap(),
        ));
        let rec = s.execute(&act("tap", vec![50.0, 50.0])).unwrap();
        assert!(rec.frames.len() < 25, "stops before z_min");
        let last = &rec.frames.last().unwrap().pads[0].values;
        assert!(last.iter().any(|&v| v > s.stop_threshold()));
        let before = &rec.frames[rec.frames.len() - 2].pads[0].values;
        assert!(before.iter().all(|&v| v <= s.stop_threshold()));
        assert_eq!(rec.object.unwrap().class, "circle");
    }

    #[test]
    fn coarse_scan_of_a_centred_circle_looks_like_table1() {
        let mut s = scanner(11);
        s.place(Some(
            SimObject::placed(ObjectKind::Circle, [50.0, 50.0], 0.0).unwrap(),
        ));
        let r = s.scan(&ScanConfig::coarse()).unwrap();
        let t = &r.scan.taxels;
        // Far corner: air.
        for k in 0..6 {
            assert!((t[[0, 0, k]] - TABLE1_AIR[k]).abs() <= 2.0);
        }
        // Centre (x = 51, y = 50): every taxel a few units above air, as Table 1's 2-6.
        for k in 0..6 {
            let rise = t[[10, 17, k]] - TABLE1_AIR[k];
            assert!((1.0..=6.0).contains(&rise), "taxel {k} rose {rise}");
        }
        let mask = r.truth_mask();
        assert!(mask[[10, 17]] && !mask[[0, 0]]);
        assert!(r.stop_z_mm.iter().all(|&z| (z - 4.8).abs() < 1e-9));
    }

    #[test]
    fn recording_round_trips_to_the_same_scan() {
        let cfg = ScanConfig {
            cols: 8,
            rows: 5,
            origin_mm: [30.0, 30.0],
            ..ScanConfig::coarse()
        };
        let obj = SimObject::placed(ObjectKind::Pentagon, [40.0, 40.0], 0.2).unwrap();
        let mut a = scanner(3);
        a.place(Some(obj.clone()));
        let direct = a.scan(&cfg).unwrap();
        let mut b = scanner(3);
        b.place(Some(obj));
        let rec = b
            .execute(&act("raster_scan", cfg.to_configuration()))
            .unwrap();
        assert_eq!(rec.frames.len(), 40);
        rec.validate().unwrap();
        assert_eq!(scan_from_recording(&rec).unwrap(), direct.scan);
    }

    #[test]
    fn scan_from_recording_rejects_bad_recordings() {
        let mut s = scanner(0);
        let cfg = ScanConfig {
            cols: 3,
            rows: 2,
            ..ScanConfig::coarse()
        };
        let rec = s
            .execute(&act("raster_scan", cfg.to_configuration()))
            .unwrap();
        let mut empty = rec.clone();
        empty.frames.clear();
        assert!(matches!(
            scan_from_recording(&empty),
            Err(Error::Empty { .. })
        ));
        let mut short = rec.clone();
        short.frames.pop();
        assert!(matches!(
            scan_from_recording(&short),
            Err(Error::ShapeMismatch { .. })
        ));
        let mut dup = rec.clone();
        dup.frames[1].joint_positions = dup.frames[0].joint_positions.clone();
        dup.frames[4].joint_positions = vec![3.0, 0.0, 4.8];
        assert!(matches!(
            scan_from_recording(&dup),
            Err(Error::ShapeMismatch { .. })
        ));
        let mut nojoint = rec.clone();
        nojoint.frames[2].joint_positions.clear();
        assert!(matches!(
            scan_from_recording(&nojoint),
            Err(Error::ShapeMismatch { .. })
        ));
        let mut nan = rec;
        nan.frames[2].pads[0].values[0] = f64::NAN;
        assert!(matches!(
            scan_from_recording(&nan),
            Err(Error::NonFinite { .. })
        ));
    }

    #[test]
    fn one_pixel_scan_and_assemble_mismatch() {
        let mut s = scanner(6);
        s.place(Some(
            SimObject::placed(ObjectKind::Square, [50.0, 50.0], 0.0).unwrap(),
        ));
        let one = ScanConfig {
            origin_mm: [50.0, 50.0],
            cols: 1,
            rows: 1,
            ..ScanConfig::coarse()
        };
        let r = s.scan(&one).unwrap();
        assert_eq!(r.scan.pixels().dim(), (1, 6));
        assert!(r.truth_mask()[[0, 0]]);
        let rec = s
            .execute(&act("raster_scan", one.to_configuration()))
            .unwrap();
        assert_eq!(scan_from_recording(&rec).unwrap().x_mm, vec![50.0]);
        // Frames that do not fill the grid are a shape error, not a panic.
        let two = ScanConfig { cols: 2, ..one };
        assert!(matches!(
            assemble(&rec.frames, &two, tactile_core::Unit::Raw),
            Err(Error::ShapeMismatch { .. })
        ));
        let mut bad = rec.frames.clone();
        bad[0].pads[0].values.pop();
        assert!(matches!(
            assemble(&bad, &one, tactile_core::Unit::Raw),
            Err(Error::ShapeMismatch { .. })
        ));
        bad[0].pads.clear();
        assert!(assemble(&bad, &one, tactile_core::Unit::Raw).is_err());
    }

    #[test]
    fn gripper_metadata() {
        let s = scanner(0);
        assert_eq!(s.name(), DEVICE_NAME);
        assert_eq!(s.joints().len(), 3);
        assert!(
            s.joints()
                .iter()
                .all(|j| j.unit == tactile_core::JointUnit::Millimetres && j.min <= j.max)
        );
        // a tap's joint positions are inside the declared limits, in mm
        let mut s = scanner(0);
        let rec = s.execute(&act("tap", vec![10.0, 20.0])).unwrap();
        for f in &rec.frames {
            assert_eq!(f.joint_positions[..2], [10.0, 20.0]);
            for (v, j) in f.joint_positions.iter().zip(s.joints()) {
                assert!(
                    (j.min..=j.max).contains(v),
                    "{} = {v} outside {j:?}",
                    j.name
                );
            }
        }
        assert_eq!(s.pads()[0].layout.len(), 6);
        assert_eq!(s.primitives(), vec!["tap", "raster_scan"]);
        // Paper units: 0.904 x 1023 = 924.7, never reached by a few units of contact.
        assert!((s.stop_threshold() - 1023.0 * 160.0 / 177.0).abs() < 1e-9);
    }
}
