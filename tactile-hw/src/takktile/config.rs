//! The settings of a scan, shared by the simulator ([`crate::takktile::scanner`]) and the
//! serial device ([`crate::takktile::serial`]): the grid of tap points ([`ScanConfig`]) and
//! how the arm taps ([`TapConfig`]).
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
//! Paper 4's shape experiment (`tactile_eval::reproduce::paper4::experiment`) uses the
//! latter: 38 mm of tap rows cannot hold the 6 cm circle, the square's 5.7 cm diagonal or
//! the right triangle, whose outlines the border would cut.

use serde::{Deserialize, Serialize};
use tactile_core::{Error, Result};

use super::objects::DEFAULT_THICKNESS_MM;
use super::spec::{DEFAULT_MAX_INDENTATION_MM, PAPER_MAX_KPA, PAPER_THRESHOLD_KPA};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
