//! Scans of paper 4's four objects with the coarse and fine grids, and the Gripper contract.

use std::ops::ControlFlow;

use tactile_core::{Action, Gripper, Sensor};
use tactile_hw::takktile::spec::TABLE1_AIR;
use tactile_hw::takktile::{
    ObjectKind, R12Scanner, ScanConfig, SimObject, TakkTileFingertip, TakkTileSpec, TapConfig,
    scan_from_recording, simulate_scans,
};

/// Pixels where every taxel exceeds its air value by more than one unit: paper 4's
/// labelling rule with Table 1's thresholds (air + 1).
fn rule_mask(scan: &tactile_core::RasterScan) -> Vec<bool> {
    let p = scan.pixels();
    p.rows()
        .into_iter()
        .map(|row| row.iter().zip(TABLE1_AIR).all(|(v, a)| *v > a + 1.0))
        .collect()
}

#[test]
fn coarse_scans_of_the_four_objects_find_them() {
    let cfg = ScanConfig::coarse();
    let scans = simulate_scans(
        &ObjectKind::ALL,
        1,
        &cfg,
        &TakkTileSpec::paper_units(),
        2026,
    )
    .unwrap();
    assert_eq!(scans.len(), 4);
    for r in &scans {
        let obj = r.object.as_ref().unwrap();
        assert_eq!(r.scan.pixels().dim(), (680, 6));
        let truth: Vec<bool> = r.truth_mask().iter().copied().collect();
        let rule = rule_mask(&r.scan);
        // Every pixel the rule calls object is inside or next to the object (no far
        // false positives), and the rule finds most of the object's interior: pixels at
        // least 8 mm (the half footprint) inside the outline.
        for (i, &on) in rule.iter().enumerate() {
            let (x, y) = r.scan.pixel_xy(i);
            if on {
                assert!(
                    obj.distance_mm(x, y) < 3.0,
                    "{} pixel {i} far from the object",
                    obj.class
                );
            }
        }
        let deep: Vec<usize> = (0..680)
            .filter(|&i| {
                let (x, y) = r.scan.pixel_xy(i);
                truth[i]
                    && obj.vertices_mm.iter().enumerate().all(|(k, a)| {
                        let b = obj.vertices_mm[(k + 1) % obj.vertices_mm.len()];
                        seg_dist(*a, b, [x, y]) > 8.0
                    })
            })
            .collect();
        assert!(
            deep.iter().all(|&i| rule[i]),
            "{}: deep interior not all detected",
            obj.class
        );
        // Truth pixel count matches the area over the 15 mm^2 pixel cell, within the
        // boundary's share.
        let n_truth = truth.iter().filter(|&&t| t).count() as f64;
        let expected = obj.area_mm2() / 15.0;
        assert!(
            (n_truth - expected).abs() < 0.25 * expected + 4.0,
            "{} {n_truth} vs {expected}",
            obj.class
        );
    }
}

fn seg_dist(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

#[test]
fn fine_scans_have_the_documented_grids_and_resolve_more_pixels() {
    let spec = TakkTileSpec::paper_units();
    let sq = SimObject::placed(ObjectKind::Square, [50.0, 50.0], 0.4).unwrap();
    let mut arm = R12Scanner::new(spec, TapConfig::default(), 8).unwrap();
    arm.place(Some(sq));
    let coarse = arm.scan(&ScanConfig::coarse()).unwrap();
    let fine = arm.scan(&ScanConfig::fine()).unwrap();
    let full = arm.scan(&ScanConfig::fine_full_area()).unwrap();
    assert_eq!((fine.scan.rows(), fine.scan.cols()), (20, 34));
    assert_eq!((full.scan.rows(), full.scan.cols()), (40, 35));
    let count = |m: &tactile_core::ndarray::Array2<bool>| m.iter().filter(|&&b| b).count();
    // 1600 mm^2 over 4 mm^2 pixels vs 15 mm^2 pixels: about 3.75 times as many pixels.
    let (nc, nf) = (
        count(&coarse.truth_mask()) as f64,
        count(&full.truth_mask()) as f64,
    );
    assert!((nf / nc - 3.75).abs() < 0.6, "{nf} / {nc}");
    // The 34 x 20 fine window is 38 mm tall: a 40 mm square (57 mm across at 0.4 rad)
    // overflows it, as documented.
    assert!(fine.truth_mask().row(0).iter().any(|&b| b));
}

#[test]
fn gripper_contract_raster_recording_and_streaming() {
    let mut arm = R12Scanner::new(TakkTileSpec::paper_units(), TapConfig::default(), 5).unwrap();
    arm.place(Some(
        SimObject::placed(ObjectKind::RightTriangle, [40.0, 40.0], 1.0).unwrap(),
    ));
    let cfg = ScanConfig::coarse();
    let action = Action {
        primitive: "raster_scan".into(),
        configuration: cfg.to_configuration(),
        speed: 0.0,
    };
    let rec = arm.execute(&action).unwrap();
    rec.validate().unwrap();
    assert_eq!(rec.frames.len(), 680);
    assert_eq!(rec.object.as_ref().unwrap().class, "right_triangle");
    for f in &rec.frames {
        assert_eq!(f.pads.len(), arm.pads().len());
        assert_eq!(f.joint_positions.len(), arm.joints().len());
        assert_eq!(f.pads[0].values.len(), 6);
    }
    let scan = scan_from_recording(&rec).unwrap();
    assert_eq!(scan.x_mm, cfg.x_mm());
    assert_eq!(scan.y_mm, cfg.y_mm());
    // Frames are row-major pixels.
    assert_eq!(
        scan.taxels[[3, 5, 2]],
        rec.frames[3 * 34 + 5].pads[0].values[2]
    );
    // Streaming stops early on request.
    let mut seen = 0;
    let part = arm
        .execute_streaming(&action, &mut |_| {
            seen += 1;
            if seen == 10 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert_eq!(part.frames.len(), 10);
    assert_eq!(part.trial, 1);
}

#[test]
fn fingertip_sensor_contract() {
    let mut f = TakkTileFingertip::new(TakkTileSpec::kilopascal(), 0).unwrap();
    assert_eq!(f.name(), "takktile-2x3");
    let spec = f.spec().clone();
    assert_eq!(f.layout().grid.map(|g| (g.rows, g.cols)), Some((2, 3)));
    for _ in 0..100 {
        let r = f.read().unwrap();
        assert_eq!(r.values.len(), f.layout().len());
        assert!(
            r.values
                .iter()
                .all(|&v| v >= spec.range_min && v <= spec.range_max)
        );
    }
}
