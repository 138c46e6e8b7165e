//! Paper 4's pixel labelling rule (Table 1): a pixel of a raster scan is *object* (1) when
//! every taxel reads strictly more than its own threshold ("λ1 > 98 & λ2 > 40 & …"),
//! otherwise *air* (0).

use ndarray::{Array2, ArrayView2};
use serde::{Deserialize, Serialize};
use tactile_core::{Error, RasterScan};

use crate::Result;

/// How [`ThresholdRule::from_baseline`] estimates thresholds from a scan.
///
/// Threshold of taxel t = the `percentile`-th percentile of taxel t over all pixels of the
/// scan (linear interpolation between order statistics, numpy's default) + `margin`.
/// A low percentile is a robust estimate of the air (no-contact) reading as long as less
/// than (100 − percentile) % of the scan is object; paper 4's objects cover 4–28 % of the
/// 100 × 100 mm area. Paper 4's Table 1 thresholds sit exactly 1 unit above the air
/// readings, hence the default margin of 1 (the unit of the scan, kPa for TakkTile); raise
/// it above the sensor's noise for noisy scans.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaselineParams {
    /// Percentile in [0, 100] taken as the air reading (default 10).
    pub percentile: f64,
    /// Added to the air reading, in the scan's unit (default 1.0).
    pub margin: f64,
}

impl Default for BaselineParams {
    fn default() -> Self {
        Self {
            percentile: 10.0,
            margin: 1.0,
        }
    }
}

/// Paper 4's labelling rule: one threshold per taxel; a pixel is object when *every* taxel
/// exceeds its threshold strictly.
///
/// ```
/// use tactile_features::ThresholdRule;
/// let rule = ThresholdRule::new(vec![98.0, 40.0, 64.0, 105.0, 66.0, 74.0]).unwrap();
/// assert!(rule.label(&[100.0, 44.0, 68.0, 110.0, 68.0, 76.0]).unwrap());
/// assert!(!rule.label(&[97.0, 39.0, 63.0, 105.0, 65.0, 73.0]).unwrap());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThresholdRule {
    /// One threshold per taxel, in the scan's unit.
    pub thresholds: Vec<f64>,
}

impl ThresholdRule {
    /// A rule with explicit thresholds.
    ///
    /// # Errors
    /// [`Error::Empty`] without thresholds, [`Error::NonFinite`] for a NaN/infinite one.
    pub fn new(thresholds: Vec<f64>) -> Result<Self> {
        let r = Self { thresholds };
        r.validate()?;
        Ok(r)
    }

    fn validate(&self) -> Result<()> {
        if self.thresholds.is_empty() {
            return Err(Error::Empty {
                what: "threshold list".into(),
            }
            .into());
        }
        if let Some((col, &value)) = self
            .thresholds
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(Error::NonFinite {
                what: "threshold".into(),
                row: 0,
                col,
                value,
            }
            .into());
        }
        Ok(())
    }

    /// Estimate thresholds from a pixels × taxels matrix (see [`BaselineParams`]).
    ///
    /// Complexity: O(P log P) per taxel for P pixels.
    ///
    /// # Errors
    /// [`Error::Empty`] for no pixels or no taxels, [`Error::NonFinite`],
    /// [`Error::InvalidParam`] for a percentile outside [0, 100] or a non-finite margin.
    ///
    /// ```
    /// use tactile_features::{BaselineParams, ThresholdRule};
    /// use tactile_core::ndarray::array;
    /// let px = array![[97.0, 39.0], [97.0, 39.0], [100.0, 44.0]];
    /// let r = ThresholdRule::from_baseline(px.view(), &BaselineParams::default()).unwrap();
    /// assert_eq!(r.thresholds, vec![98.0, 40.0]);
    /// ```
    pub fn from_baseline(pixels: ArrayView2<'_, f64>, params: &BaselineParams) -> Result<Self> {
        let (n, d) = pixels.dim();
        if n == 0 || d == 0 {
            return Err(Error::Empty {
                what: format!("{n} x {d} pixel matrix for threshold estimation"),
            }
            .into());
        }
        if !(0.0..=100.0).contains(&params.percentile) {
            return Err(
                Error::param("percentile", params.percentile, "must be within [0, 100]").into(),
            );
        }
        if !params.margin.is_finite() {
            return Err(Error::param("margin", params.margin, "must be finite").into());
        }
        tactile_core::check_finite("pixel matrix", pixels)?;
        let thresholds = pixels
            .columns()
            .into_iter()
            .map(|col| {
                let mut v = col.to_vec();
                v.sort_by(f64::total_cmp);
                percentile_sorted(&v, params.percentile) + params.margin
            })
            .collect();
        Self::new(thresholds)
    }

    /// [`ThresholdRule::from_baseline`] on a scan's pixels.
    ///
    /// # Errors
    /// As [`ThresholdRule::from_baseline`].
    pub fn from_scan(scan: &RasterScan, params: &BaselineParams) -> Result<Self> {
        Self::from_baseline(scan.pixels().view(), params)
    }

    /// Label one pixel's taxel readings.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] when the number of readings differs from the thresholds,
    /// [`Error::NonFinite`].
    pub fn label(&self, readings: &[f64]) -> Result<bool> {
        self.validate()?;
        if readings.len() != self.thresholds.len() {
            return Err(Error::shape(
                "taxel readings of a pixel vs thresholds",
                self.thresholds.len(),
                readings.len(),
            )
            .into());
        }
        if let Some((col, &value)) = readings.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "taxel reading".into(),
                row: 0,
                col,
                value,
            }
            .into());
        }
        Ok(readings.iter().zip(&self.thresholds).all(|(r, t)| r > t))
    }

    /// Label every row of a pixels × taxels matrix (paper 4's 680 × 6 array).
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for the wrong number of columns, [`Error::NonFinite`]
    /// (row = pixel).
    pub fn label_pixels(&self, pixels: ArrayView2<'_, f64>) -> Result<Vec<bool>> {
        self.validate()?;
        if pixels.ncols() != self.thresholds.len() {
            return Err(Error::shape(
                "taxel columns of the pixel matrix vs thresholds",
                self.thresholds.len(),
                pixels.ncols(),
            )
            .into());
        }
        tactile_core::check_finite("pixel matrix", pixels)?;
        Ok(pixels
            .rows()
            .into_iter()
            .map(|row| row.iter().zip(&self.thresholds).all(|(r, t)| r > t))
            .collect())
    }

    /// Label every row as a class index (1 = object, 0 = air), as the paper's output column.
    ///
    /// # Errors
    /// As [`ThresholdRule::label_pixels`].
    pub fn label_classes(&self, pixels: ArrayView2<'_, f64>) -> Result<Vec<usize>> {
        Ok(self
            .label_pixels(pixels)?
            .into_iter()
            .map(usize::from)
            .collect())
    }

    /// Label a scan into a rows × cols mask (`mask[[r, c]]` is the tap at `(x_mm[c], y_mm[r])`).
    ///
    /// # Errors
    /// As [`ThresholdRule::label_pixels`].
    pub fn label_scan(&self, scan: &RasterScan) -> Result<Array2<bool>> {
        let flat = self.label_pixels(scan.pixels().view())?;
        Ok(Array2::from_shape_vec((scan.rows(), scan.cols()), flat)
            .expect("rows * cols labels by construction"))
    }
}

/// Percentile of sorted finite values with linear interpolation (numpy's default).
fn percentile_sorted(v: &[f64], q: f64) -> f64 {
    let pos = q / 100.0 * (v.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    v[lo] + (pos - lo as f64) * (v[hi] - v[lo])
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    /// Paper 4, Table 1: seven pixels of the circle scan (pixel no. 558–564), taxels S1–S6,
    /// and the paper's output class.
    fn table1() -> (Array2<f64>, Vec<usize>) {
        (
            array![
                [97.0, 39.0, 63.0, 104.0, 65.0, 73.0],
                [97.0, 39.0, 63.0, 104.0, 65.0, 73.0],
                [100.0, 44.0, 68.0, 110.0, 68.0, 76.0],
                [100.0, 44.0, 68.0, 107.0, 68.0, 76.0],
                [100.0, 44.0, 68.0, 106.0, 68.0, 76.0],
                [100.0, 44.0, 68.0, 110.0, 69.0, 76.0],
                [97.0, 39.0, 63.0, 105.0, 65.0, 73.0],
            ],
            vec![0, 0, 1, 1, 1, 1, 0],
        )
    }

    #[test]
    fn edge_cases() {
        assert!(ThresholdRule::new(vec![]).is_err());
        assert!(ThresholdRule::new(vec![1.0, f64::NAN]).is_err());
        let r = ThresholdRule::new(vec![1.0, 2.0]).unwrap();
        assert!(matches!(
            r.label(&[1.0]),
            Err(crate::FeatureError::Core(Error::ShapeMismatch { .. }))
        ));
        assert!(r.label(&[2.0, f64::NAN]).is_err());
        assert!(r.label_pixels(Array2::zeros((3, 3)).view()).is_err());
        assert!(
            r.label_pixels(Array2::zeros((0, 2)).view())
                .unwrap()
                .is_empty()
        );
        // strictly greater: equal to the threshold is air
        assert!(!r.label(&[1.0, 3.0]).unwrap());
        assert!(r.label(&[1.0 + 1e-9, 3.0]).unwrap());
        let e =
            ThresholdRule::from_baseline(Array2::zeros((0, 6)).view(), &BaselineParams::default());
        assert!(e.is_err());
        let bad = BaselineParams {
            percentile: 101.0,
            ..BaselineParams::default()
        };
        assert!(ThresholdRule::from_baseline(Array2::zeros((2, 2)).view(), &bad).is_err());
        let mut nan = Array2::zeros((2, 2));
        nan[[1, 1]] = f64::NAN;
        assert!(ThresholdRule::from_baseline(nan.view(), &BaselineParams::default()).is_err());
    }

    #[test]
    fn paper_table1_rows_get_the_paper_classes() {
        let (px, expected) = table1();
        let rule = ThresholdRule::new(vec![98.0, 40.0, 64.0, 105.0, 66.0, 74.0]).unwrap();
        assert_eq!(rule.label_classes(px.view()).unwrap(), expected);
    }

    #[test]
    fn baseline_estimate_reproduces_table1_thresholds() {
        // the 10th percentile of each taxel over the seven pixels is the air reading;
        // + 1 unit gives exactly the paper's thresholds
        let (px, expected) = table1();
        let rule = ThresholdRule::from_baseline(px.view(), &BaselineParams::default()).unwrap();
        assert_eq!(rule.thresholds, vec![98.0, 40.0, 64.0, 105.0, 66.0, 74.0]);
        assert_eq!(rule.label_classes(px.view()).unwrap(), expected);
    }

    #[test]
    fn percentile_matches_numpy() {
        // np.percentile([1, 2, 3, 4], [0, 10, 50, 100]) -> [1.0, 1.3, 2.5, 4.0]
        let v = [1.0, 2.0, 3.0, 4.0];
        for (q, want) in [(0.0, 1.0), (10.0, 1.3), (50.0, 2.5), (100.0, 4.0)] {
            assert!((percentile_sorted(&v, q) - want).abs() < 1e-12);
        }
        assert_eq!(percentile_sorted(&[5.0], 37.0), 5.0);
    }

    #[test]
    fn labels_a_scan_into_a_mask() {
        let mut t = ndarray::Array3::zeros((2, 3, 2));
        t[[1, 2, 0]] = 5.0;
        t[[1, 2, 1]] = 5.0;
        t[[0, 1, 0]] = 5.0; // only one taxel above: air
        let scan = RasterScan::new(
            vec![0.0, 3.0, 6.0],
            vec![0.0, 5.0],
            t,
            tactile_core::Unit::Kilopascal,
        )
        .unwrap();
        let rule = ThresholdRule::from_scan(&scan, &BaselineParams::default()).unwrap();
        assert_eq!(rule.thresholds, vec![1.0, 1.0]);
        let m = rule.label_scan(&scan).unwrap();
        assert_eq!(m, array![[false, false, false], [false, false, true]]);
    }
}
