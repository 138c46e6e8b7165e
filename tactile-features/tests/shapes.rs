//! Shape estimation (paper 4): rasterized ideal shapes, invariances, errors.

mod common;
use common::*;
use proptest::prelude::*;
use tactile_core::{
    RasterScan, Unit,
    ndarray::{Array2, Array3},
};
use tactile_features::{
    BaselineParams, FeatureError, ShapeClass, ShapeParams, ThresholdRule, estimate_shape,
};

fn params() -> ShapeParams {
    ShapeParams::default()
}

#[test]
fn empty_mask_and_tiny_objects_are_typed_errors() {
    let (mask, scan) = scan_of(&circle(10.0, [20.0, 20.0]), 41, 41, 1.0, 1.0);
    let empty = Array2::from_elem(mask.dim(), false);
    assert!(matches!(
        estimate_shape(&empty, &scan, &params()),
        Err(FeatureError::EmptyMask { .. })
    ));
    let mut one = empty.clone();
    one[[20, 20]] = true;
    assert!(matches!(
        estimate_shape(&one, &scan, &params()),
        Err(FeatureError::ObjectTooSmall { points: 1, min: 3 })
    ));
    let mut two = one.clone();
    two[[20, 21]] = true;
    assert!(matches!(
        estimate_shape(&two, &scan, &params()),
        Err(FeatureError::ObjectTooSmall { points: 2, .. })
    ));
    let wrong = Array2::from_elem((40, 41), true);
    assert!(matches!(
        estimate_shape(&wrong, &scan, &params()),
        Err(FeatureError::Core(
            tactile_core::Error::ShapeMismatch { .. }
        ))
    ));
    let bad = ShapeParams {
        t_percent: f64::NAN,
        ..params()
    };
    assert!(estimate_shape(&mask, &scan, &bad).is_err());
    let bad = ShapeParams {
        max_significant: 0,
        ..params()
    };
    assert!(estimate_shape(&mask, &scan, &bad).is_err());
    let bad = ShapeParams {
        fill_ratio: 0.0,
        ..params()
    };
    assert!(estimate_shape(&mask, &scan, &bad).is_err());
    let bad = ShapeParams {
        min_turn_deg: 180.0,
        ..params()
    };
    assert!(estimate_shape(&mask, &scan, &bad).is_err());
    // the input is not modified
    let before = (mask.clone(), scan.clone());
    let _ = estimate_shape(&mask, &scan, &params()).unwrap();
    assert_eq!(before, (mask, scan));
}

#[test]
fn paper_objects_on_the_fine_2mm_scan() {
    // paper 4's objects: square 4 cm side, circle 6 cm diameter, right triangle 5 cm legs,
    // pentagon 2 cm side, on the 2 x 2 mm fine-scan grid over 100 x 100 mm
    let c = [50.0, 50.0];
    let cases = [
        (circle(30.0, c), ShapeClass::Circle),
        (right_triangle(50.0, c, 0.4), ShapeClass::Triangle),
        (regular(4, 20.0 * 2f64.sqrt(), c, 0.2), ShapeClass::Square),
        (
            regular(5, 10.0 / 36f64.to_radians().sin(), c, 0.1),
            ShapeClass::Pentagon,
        ),
    ];
    for (poly, want) in cases {
        let (mask, scan) = scan_of(&poly, 51, 51, 2.0, 2.0);
        let e = estimate_shape(&mask, &scan, &params()).unwrap();
        assert_eq!(e.shape, want, "{e:?}");
        assert!(e.used_taxels);
        assert!(e.simplified.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(e.fill.len(), e.simplified.len());
        assert!(e.significant.len() <= 5);
        // the sharp edges lie near true corners
        if want != ShapeClass::Circle {
            for (p, s) in e.significant.iter().zip(&e.sharp) {
                if *s {
                    let near = poly
                        .iter()
                        .map(|v| ((v[0] - p[0]).powi(2) + (v[1] - p[1]).powi(2)).sqrt())
                        .fold(f64::INFINITY, f64::min);
                    assert!(near < 5.0, "sharp point {p:?} is {near} mm from a corner");
                }
            }
        }
    }
}

#[test]
fn threshold_labelling_then_shape() {
    // the whole paper 4 chain on a simulated scan: threshold rule -> mask -> shape
    let (_, scan) = scan_of(
        &regular(4, 20.0 * 2f64.sqrt(), [50.0, 50.0], 0.3),
        51,
        51,
        2.0,
        2.0,
    );
    let rule = ThresholdRule::from_scan(&scan, &BaselineParams::default()).unwrap();
    assert_eq!(
        rule.thresholds,
        AIR_KPA.iter().map(|a| a + 1.0).collect::<Vec<_>>()
    );
    let mask = rule.label_scan(&scan).unwrap();
    let e = estimate_shape(&mask, &scan, &params()).unwrap();
    assert_eq!(e.shape, ShapeClass::Square, "{e:?}");
}

#[test]
fn paper_t20_collapses_the_outline_to_two_points() {
    // eps = 0.2 x perimeter exceeds every corner's distance from the split chord: the
    // closed-ring DP keeps only its two split points, so no polygon can show its corners
    let (mask, scan) = scan_of(
        &regular(4, 20.0 * 2f64.sqrt(), [50.0, 50.0], 0.2),
        51,
        51,
        2.0,
        2.0,
    );
    let e = estimate_shape(
        &mask,
        &scan,
        &ShapeParams {
            t_percent: 20.0,
            ..params()
        },
    )
    .unwrap();
    assert_eq!(e.simplified.len(), 2);
    assert_ne!(e.shape, ShapeClass::Square);
}

#[test]
fn no_taxel_contrast_falls_back_to_the_mask() {
    let (mask, scan) = scan_of(&regular(3, 20.0, [30.0, 30.0], 0.0), 61, 61, 1.0, 1.0);
    let flat = RasterScan::new(
        scan.x_mm.clone(),
        scan.y_mm.clone(),
        Array3::from_elem(scan.taxels.dim(), 50.0),
        Unit::Kilopascal,
    )
    .unwrap();
    let e = estimate_shape(&mask, &flat, &params()).unwrap();
    assert!(!e.used_taxels);
    assert_eq!(e.shape, ShapeClass::Triangle);
}

#[test]
fn a_concave_notch_is_not_a_sharp_edge() {
    // a square with a deep V notch cut into one side: the notch tip turns sharply, but
    // its disc is more than half full (concave), so it is not counted
    let c = [30.0, 30.0];
    let poly = vec![
        [c[0] - 18.0, c[1] - 18.0],
        [c[0] + 18.0, c[1] - 18.0],
        [c[0] + 18.0, c[1] + 18.0],
        [c[0] + 4.0, c[1] + 18.0],
        [c[0], c[1] + 6.0],
        [c[0] - 4.0, c[1] + 18.0],
        [c[0] - 18.0, c[1] + 18.0],
    ];
    let (mask, scan) = scan_of(&poly, 61, 61, 1.0, 1.0);
    let e = estimate_shape(
        &mask,
        &scan,
        &ShapeParams {
            max_significant: 7,
            ..params()
        },
    )
    .unwrap();
    for (p, s) in e.significant.iter().zip(&e.sharp) {
        if ((p[0] - c[0]).powi(2) + (p[1] - c[1] - 6.0).powi(2)).sqrt() < 3.0 {
            assert!(!s, "the notch tip {p:?} was called sharp: {e:?}");
        }
    }
}

fn shift(mask: &Array2<bool>, dr: usize, dc: usize) -> Array2<bool> {
    let (rows, cols) = mask.dim();
    Array2::from_shape_fn((rows, cols), |(r, c)| {
        r >= dr && c >= dc && mask[[r - dr, c - dc]]
    })
}

fn shift_scan(scan: &RasterScan, dr: usize, dc: usize) -> RasterScan {
    let (rows, cols, nt) = scan.taxels.dim();
    let t = Array3::from_shape_fn((rows, cols, nt), |(r, c, k)| {
        if r >= dr && c >= dc {
            scan.taxels[[r - dr, c - dc, k]]
        } else {
            AIR_KPA[k]
        }
    });
    RasterScan::new(scan.x_mm.clone(), scan.y_mm.clone(), t, scan.unit).unwrap()
}

fn shape_of(k: usize) -> ShapeClass {
    ShapeClass::from_sharp_edges(k)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A whole-pixel shift of the object (mask and readings) shifts the outline and the
    /// significant points by exactly the shift and changes nothing else.
    #[test]
    fn shape_is_invariant_to_whole_pixel_translation(
        k in prop::sample::select(vec![0usize, 3, 4, 5]),
        rot in 0.0..std::f64::consts::TAU,
        dr in 0usize..12,
        dc in 0usize..12,
    ) {
        let c = [24.0, 24.0];
        let poly = if k == 0 { circle(16.0, c) } else { regular(k, 18.0, c, rot) };
        let (mask, scan) = scan_of(&poly, 60, 60, 1.0, 1.0);
        let a = estimate_shape(&mask, &scan, &params()).unwrap();
        let b = estimate_shape(&shift(&mask, dr, dc), &shift_scan(&scan, dr, dc), &params()).unwrap();
        prop_assert_eq!(a.shape, b.shape);
        prop_assert_eq!(a.sharp_edges, b.sharp_edges);
        prop_assert_eq!(&a.simplified, &b.simplified);
        prop_assert_eq!(a.outline.len(), b.outline.len());
        for (p, q) in a.outline.iter().zip(&b.outline) {
            prop_assert_eq!([p[0] + dc as f64, p[1] + dr as f64], *q);
        }
        for (p, q) in a.significant.iter().zip(&b.significant) {
            prop_assert_eq!([p[0] + dc as f64, p[1] + dr as f64], *q);
        }
    }

    /// Rotating a rasterized ideal polygon (any angle, any centre offset) keeps its class.
    #[test]
    fn shape_is_invariant_to_rotation(
        k in prop::sample::select(vec![0usize, 3, 4, 5]),
        rot in 0.0..std::f64::consts::TAU,
        r in 16.0..22.0f64,
        cx in 29.0..31.0f64,
        cy in 29.0..31.0f64,
    ) {
        let c = [cx, cy];
        let poly = if k == 0 { circle(r, c) } else { regular(k, r, c, rot) };
        let (mask, scan) = scan_of(&poly, 61, 61, 1.0, 1.0);
        let e = estimate_shape(&mask, &scan, &params()).unwrap();
        prop_assert_eq!(e.shape, shape_of(k), "{:?}", e);
    }
}
