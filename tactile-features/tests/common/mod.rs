//! Test helpers: rasterize ideal shapes into a mask and a TakkTile-like raster scan.
#![allow(dead_code)]

use tactile_core::{
    RasterScan, Unit,
    ndarray::{Array2, Array3},
};

/// A polygon, vertices `[x, y]` in mm.
pub type Poly = Vec<[f64; 2]>;

/// Regular k-gon of circumradius `r` around `c`, first vertex at angle `rot` (rad).
pub fn regular(k: usize, r: f64, c: [f64; 2], rot: f64) -> Poly {
    (0..k)
        .map(|i| {
            let t = rot + i as f64 * std::f64::consts::TAU / k as f64;
            [c[0] + r * t.cos(), c[1] + r * t.sin()]
        })
        .collect()
}

/// A circle as a 256-gon.
pub fn circle(r: f64, c: [f64; 2]) -> Poly {
    regular(256, r, c, 0.0)
}

/// Right isosceles triangle with legs `leg`, centroid at `c`, rotated by `rot`.
pub fn right_triangle(leg: f64, c: [f64; 2], rot: f64) -> Poly {
    let base = [[0.0, 0.0], [leg, 0.0], [0.0, leg]];
    let g = [leg / 3.0, leg / 3.0];
    let (s, co) = rot.sin_cos();
    base.iter()
        .map(|p| {
            let (x, y) = (p[0] - g[0], p[1] - g[1]);
            [c[0] + co * x - s * y, c[1] + s * x + co * y]
        })
        .collect()
}

/// Even-odd point in polygon.
pub fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut ins = false;
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0];
            if p[0] < x {
                ins = !ins;
            }
        }
    }
    ins
}

/// TakkTile-like 2 x 3 taxel offsets around the tap point, mm (x: ±1.5, y: -2.5/0/+2.5).
pub const TAXEL_OFFSETS_MM: [[f64; 2]; 6] = [
    [-1.5, -2.5],
    [-1.5, 0.0],
    [-1.5, 2.5],
    [1.5, -2.5],
    [1.5, 0.0],
    [1.5, 2.5],
];

/// Air readings of the six taxels (paper 4, Table 1, kPa).
pub const AIR_KPA: [f64; 6] = [97.0, 39.0, 63.0, 104.0, 65.0, 73.0];

/// A scan of `poly` on a `cols x rows` grid of pitch (px, py) starting at (0, 0): taxel t
/// reads AIR + 6 kPa where its point touches the object. Mask = tap point inside.
pub fn scan_of(
    poly: &[[f64; 2]],
    cols: usize,
    rows: usize,
    px: f64,
    py: f64,
) -> (Array2<bool>, RasterScan) {
    let x: Vec<f64> = (0..cols).map(|c| c as f64 * px).collect();
    let y: Vec<f64> = (0..rows).map(|r| r as f64 * py).collect();
    let mask = Array2::from_shape_fn((rows, cols), |(r, c)| inside(poly, [x[c], y[r]]));
    let taxels = Array3::from_shape_fn((rows, cols, 6), |(r, c, t)| {
        let o = TAXEL_OFFSETS_MM[t];
        let touch = inside(poly, [x[c] + o[0], y[r] + o[1]]);
        AIR_KPA[t] + if touch { 6.0 } else { 0.0 }
    });
    (
        mask,
        RasterScan::new(x, y, taxels, Unit::Kilopascal).unwrap(),
    )
}
