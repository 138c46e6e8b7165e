//! A raster scan: a tactile image assembled from taps of a small pad at grid positions
//! (paper 4's TakkTile scan, 20 × 34 taps × 6 taxels).

use ndarray::{Array2, Array3, Axis};
use serde::{Deserialize, Serialize};

use crate::{Error, Result, Unit};

/// Taxel readings of a pad tapped at every point of a rows × cols grid.
///
/// Pixel `(r, c)` is the tap at `(x_mm[c], y_mm[r])`; its readings are
/// `taxels[[r, c, ..]]`. Pixels are numbered row-major (`r * cols + c`) wherever they are
/// flattened.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RasterScan {
    /// Column coordinates (x), millimetres, strictly increasing.
    pub x_mm: Vec<f64>,
    /// Row coordinates (y), millimetres, strictly increasing.
    pub y_mm: Vec<f64>,
    /// rows × cols × taxels readings.
    pub taxels: Array3<f64>,
    /// Unit of the readings.
    pub unit: Unit,
}

impl RasterScan {
    /// Build and validate.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] when the coordinate lengths do not match the array,
    /// [`Error::InvalidParam`] for coordinates that do not increase, [`Error::NonFinite`].
    pub fn new(x_mm: Vec<f64>, y_mm: Vec<f64>, taxels: Array3<f64>, unit: Unit) -> Result<Self> {
        let s = Self {
            x_mm,
            y_mm,
            taxels,
            unit,
        };
        s.validate()?;
        Ok(s)
    }

    /// Check shapes, ordering and finiteness.
    ///
    /// # Errors
    /// As [`RasterScan::new`].
    pub fn validate(&self) -> Result<()> {
        let (rows, cols, _) = self.taxels.dim();
        if self.y_mm.len() != rows {
            return Err(Error::shape(
                "y coordinates vs scan rows",
                rows,
                self.y_mm.len(),
            ));
        }
        if self.x_mm.len() != cols {
            return Err(Error::shape(
                "x coordinates vs scan columns",
                cols,
                self.x_mm.len(),
            ));
        }
        for (name, v) in [("x_mm", &self.x_mm), ("y_mm", &self.y_mm)] {
            if v.iter().any(|x| !x.is_finite()) || v.windows(2).any(|w| w[1] <= w[0]) {
                return Err(Error::param(
                    name,
                    format!("{v:?}"),
                    "coordinates must be finite and strictly increasing",
                ));
            }
        }
        if let Some(((r, c, t), &value)) = self.taxels.indexed_iter().find(|(_, v)| !v.is_finite())
        {
            return Err(Error::NonFinite {
                what: format!("scan taxel {t}"),
                row: r,
                col: c,
                value,
            });
        }
        Ok(())
    }

    /// Number of grid rows.
    pub fn rows(&self) -> usize {
        self.taxels.len_of(Axis(0))
    }

    /// Number of grid columns.
    pub fn cols(&self) -> usize {
        self.taxels.len_of(Axis(1))
    }

    /// Number of taxels per tap.
    pub fn n_taxels(&self) -> usize {
        self.taxels.len_of(Axis(2))
    }

    /// The pixels × taxels matrix (row-major pixel order), paper 4's 680 × 6 array.
    ///
    /// ```
    /// # use tactile_core::{RasterScan, Unit, ndarray::Array3};
    /// let mut t = Array3::zeros((2, 3, 6));
    /// t[[1, 2, 5]] = 9.0;
    /// let s = RasterScan::new(vec![0.0, 3.0, 6.0], vec![0.0, 5.0], t, Unit::Kilopascal).unwrap();
    /// let p = s.pixels();
    /// assert_eq!(p.dim(), (6, 6));
    /// assert_eq!(p[[5, 5]], 9.0);
    /// assert_eq!(s.pixel_xy(5), (6.0, 5.0));
    /// ```
    pub fn pixels(&self) -> Array2<f64> {
        let (r, c, t) = self.taxels.dim();
        self.taxels
            .as_standard_layout()
            .into_owned()
            .into_shape_with_order((r * c, t))
            .expect("standard layout reshapes")
    }

    /// The (x, y) position in mm of flattened pixel `i`.
    ///
    /// # Panics
    /// When `i >= rows * cols`.
    pub fn pixel_xy(&self, i: usize) -> (f64, f64) {
        let c = self.cols();
        (self.x_mm[i % c], self.y_mm[i / c])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_coordinates_and_nan() {
        let t = Array3::zeros((2, 2, 1));
        assert!(matches!(
            RasterScan::new(vec![0.0], vec![0.0, 1.0], t.clone(), Unit::Raw),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            RasterScan::new(vec![1.0, 0.0], vec![0.0, 1.0], t.clone(), Unit::Raw),
            Err(Error::InvalidParam { .. })
        ));
        let mut n = t;
        n[[1, 0, 0]] = f64::NAN;
        assert!(matches!(
            RasterScan::new(vec![0.0, 1.0], vec![0.0, 1.0], n, Unit::Raw),
            Err(Error::NonFinite { row: 1, col: 0, .. })
        ));
    }
}
