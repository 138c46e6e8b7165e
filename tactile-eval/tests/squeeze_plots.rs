//! The squeeze plots of paper 3 (§3.2.3) on a simulated Barrett Hand squeeze.

use tactile_core::Gripper;
use tactile_eval::report::squeeze::active_taxel_map;
use tactile_eval::report::squeeze_plots;
use tactile_hw::barrett::materials::{FoamSample, foams};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::sim::BarrettSim;
use tactile_hw::barrett::{BarrettSpec, kinematics::palm_distance_mm};

#[test]
fn a_simulated_lateral_squeeze_gives_every_plot() {
    let spec = BarrettSpec::default();
    let mut sim = BarrettSim::new(spec.clone(), 3).unwrap();
    let gv = foams().into_iter().find(|f| f.name == "GV5030").unwrap();
    sim.place(FoamSample::draw(&gv, 0.15, 1).unwrap());
    let a = Squeeze {
        configuration: Configuration::Lateral,
        speed: Speed::Fast,
    }
    .to_action();
    let rec = sim.execute(&a).unwrap();
    let t0 = sim.last_contact_step().unwrap();
    let d: Vec<f64> = rec
        .frames
        .iter()
        .map(|f| palm_distance_mm(&spec, &f.joint_positions).unwrap())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let files = squeeze_plots(dir.path(), "gv5030", &rec, Some(t0), Some(&d), false).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let mut expected: Vec<String> = ["palm", "finger1", "finger2", "finger3"]
        .iter()
        .map(|p| format!("gv5030_taxels_{p}.svg"))
        .collect();
    expected.extend(
        ["pressure", "joints", "torques"]
            .iter()
            .map(|p| format!("gv5030_{p}.svg")),
    );
    // plot 2 for every pad with an active taxel, in pad order
    let actives: Vec<&String> = names
        .iter()
        .filter(|n| n.starts_with("gv5030_active_taxels_"))
        .collect();
    assert!(!actives.is_empty(), "{names:?}");
    expected.extend(actives.iter().map(|s| s.to_string()));
    expected.extend(
        [
            "active_pressure",
            "torque_pressure",
            "compression",
            "torque_pressure_compression",
        ]
        .iter()
        .map(|p| format!("gv5030_{p}.svg")),
    );
    assert_eq!(names, expected);
    // the per-taxel plot names every taxel of the pad
    let palm = std::fs::read_to_string(dir.path().join("gv5030_taxels_palm.svg")).unwrap();
    assert!(palm.contains("taxel 0") && palm.contains("taxel 23"));
    // plot 8's x axis is the compression, plot 7's the time
    let p8 =
        std::fs::read_to_string(dir.path().join("gv5030_torque_pressure_compression.svg")).unwrap();
    assert!(p8.contains("compression (mm)") && p8.contains("torque 7"));
    // plot 10 on the simulator's pad geometry: the same active counts as plot 4's legend
    let map = dir.path().join("gv5030_active_map.svg");
    let counts = active_taxel_map(&map, &rec, t0, sim.pads(), false).unwrap();
    assert_eq!(counts.len(), 4);
    let p4 = std::fs::read_to_string(dir.path().join("gv5030_active_pressure.svg")).unwrap();
    for (pad, k) in ["palm", "finger1", "finger2", "finger3"]
        .iter()
        .zip(&counts)
    {
        if *k > 0 {
            assert!(p4.contains(&format!("{pad} ({k} active)")), "{pad} {k}");
        }
    }
    let svg = std::fs::read_to_string(&map).unwrap();
    assert!(svg.contains("active taxels after first contact"));
    assert!(
        active_taxel_map(&map, &rec, t0, sim.pads(), false).is_err(),
        "exists"
    );
    assert!(active_taxel_map(&dir.path().join("m2.svg"), &rec, 0, sim.pads(), false).is_err());
    assert!(
        active_taxel_map(
            &dir.path().join("m3.svg"),
            &rec,
            t0,
            &sim.pads()[..3],
            false
        )
        .is_err()
    );
    assert!(!dir.path().join("m3.svg").exists());
    let active = std::fs::read_to_string(dir.path().join("gv5030_active_pressure.svg")).unwrap();
    assert!(active.contains("active)"), "some pad has active taxels");
    // the fingers press towards the palm: the compression grows
    let c = tactile_features::grasp_series::compression(&d, t0).unwrap();
    assert!(c.last().unwrap() > &1.0, "compression {:?}", c.last());
    // existing files are not overwritten; bad inputs are typed errors
    assert!(squeeze_plots(dir.path(), "gv5030", &rec, None, None, false).is_err());
    assert!(squeeze_plots(dir.path(), "x", &rec, Some(0), None, false).is_err());
    assert!(squeeze_plots(dir.path(), "y", &rec, Some(t0), Some(&d[1..]), false).is_err());
    assert!(
        !dir.path().join("y_pressure.svg").exists(),
        "no partial plots on a bad call"
    );
    let mut empty = rec.clone();
    empty.frames.clear();
    assert!(squeeze_plots(dir.path(), "z", &empty, None, None, false).is_err());
}
