//! Paper 3's Barrett simulator: physical orderings (stiffer stops earlier, faster is
//! shorter, thicker touches earlier, memory foams recover slowly), the sensors' artefacts in
//! recordings (stale frames, the reversed cell, the unloaded palm of configuration 2),
//! validity, determinism and typed errors.

use std::ops::ControlFlow;

use tactile_core::{Action, Error, Gripper, Recording};
use tactile_hw::barrett::materials::{FoamSample, foams, objects};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::{BarrettSim, BarrettSimConfig, BarrettSpec, joint};

fn foam(name: &str) -> FoamSample {
    let f = foams().into_iter().find(|f| f.name == name).unwrap();
    FoamSample::draw(&f, 0.0, 0).unwrap() // the nominal sample
}

fn squeeze(c: Configuration, s: Speed) -> Action {
    Squeeze {
        configuration: c,
        speed: s,
    }
    .to_action()
}

fn run(name: &str, c: Configuration, s: Speed, seed: u64) -> (Recording, usize) {
    let mut sim = BarrettSim::new(BarrettSpec::default(), seed).unwrap();
    sim.place(foam(name));
    let r = sim.execute(&squeeze(c, s)).unwrap();
    let onset = sim.last_contact_step().expect("the fingers reach the foam");
    (r, onset)
}

fn final_f3_base(r: &Recording) -> f64 {
    r.frames.last().unwrap().joint_positions[joint::F3_BASE]
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0), |(s, n), x| (s + x, n + 1));
    s / n as f64
}

#[test]
fn a_stiffer_foam_stops_the_fingers_earlier() {
    // same families (rebonded RP, memory V/GV), same seed = same sensor offsets
    for (soft, stiff) in [("RP1725", "RP2865"), ("V4515", "GV5040")] {
        for c in [Configuration::Lateral, Configuration::Opposite] {
            let (a, _) = run(soft, c, Speed::Slow, 3);
            let (b, _) = run(stiff, c, Speed::Slow, 3);
            assert!(
                final_f3_base(&b) < final_f3_base(&a),
                "{c:?}: {stiff} {} vs {soft} {}",
                final_f3_base(&b),
                final_f3_base(&a)
            );
        }
    }
}

#[test]
fn a_faster_squeeze_gives_a_shorter_recording() {
    let lens: Vec<usize> = Speed::ALL
        .iter()
        .map(|s| run("GV5030", Configuration::Lateral, *s, 1).0.frames.len())
        .collect();
    assert!(lens[0] > lens[1] && lens[1] > lens[2], "{lens:?}");
}

#[test]
fn recordings_validate_with_the_hands_shapes() {
    for c in Configuration::ALL {
        let (r, onset) = run("RL4040", c, Speed::Medium, 2);
        r.validate().unwrap();
        assert!(onset >= 200, "a 1 s rest comes first: {onset}");
        assert!(onset < r.frames.len());
        let f = &r.frames[1];
        assert_eq!(f.pads.len(), 4);
        assert!(f.pads.iter().all(|p| p.values.len() == 24));
        assert_eq!((f.joint_positions.len(), f.joint_torques.len()), (8, 8));
        assert!((f.time_s - 0.005).abs() < 1e-12);
        assert_eq!(r.object.as_ref().unwrap().class, "RL4040");
    }
}

#[test]
fn pad_values_are_stale_for_about_eight_messages() {
    let (r, onset) = run("GV5030", Configuration::Lateral, Speed::Slow, 4);
    // F3's pad while the fingers press: count the messages between value changes
    let v: Vec<&Vec<f64>> = r.frames[onset..]
        .iter()
        .map(|f| &f.pads[3].values)
        .collect();
    let changes: Vec<usize> = (1..v.len()).filter(|&i| v[i] != v[i - 1]).collect();
    assert!(changes.len() > 10, "{}", changes.len());
    let gaps: Vec<usize> = changes.windows(2).map(|w| w[1] - w[0]).collect();
    // a refresh every 8 messages; a refresh may repeat the value when nothing changed
    assert!(gaps.iter().all(|g| g % 8 == 0), "{gaps:?}");
    assert!(gaps.iter().filter(|g| **g == 8).count() * 2 > gaps.len());
    // the joints are fresh every message
    let q: Vec<f64> = r.frames[onset..onset + 20]
        .iter()
        .map(|f| f.joint_positions[joint::F3_TIP])
        .collect();
    assert!(q.windows(2).all(|w| w[1] != w[0]));
}

#[test]
fn the_reversed_palm_cell_moves_the_other_way() {
    let (r, onset) = run("RP2865", Configuration::Lateral, Speed::Slow, 5);
    let base = |c: usize| {
        mean(
            r.frames[onset - 100..onset]
                .iter()
                .map(|f| f.pads[0].values[c]),
        )
    };
    let end = |c: usize| {
        mean(
            r.frames[r.frames.len() - 10..]
                .iter()
                .map(|f| f.pads[0].values[c]),
        )
    };
    assert!(end(9) < base(9), "cell 9: {} -> {}", base(9), end(9));
    let rising = (0..24)
        .filter(|&c| c != 9 && end(c) > base(c) + 0.5)
        .count();
    assert!(rising >= 20, "{rising} palm cells rise");
}

#[test]
fn without_the_palm_the_palm_pad_stays_unloaded() {
    let palm_rise = |c: Configuration| {
        let (r, onset) = run("RL5045", c, Speed::Slow, 6);
        let before = mean(
            r.frames[onset - 100..onset]
                .iter()
                .flat_map(|f| f.pads[0].values.clone()),
        );
        let after = mean(
            r.frames[r.frames.len() - 10..]
                .iter()
                .flat_map(|f| f.pads[0].values.clone()),
        );
        after - before
    };
    let with = palm_rise(Configuration::Opposite);
    let without = palm_rise(Configuration::OppositeWithoutPalm);
    assert!(with > 0.3, "{with}");
    assert!(without.abs() < 0.05, "{without}"); // noise and drift only
}

#[test]
fn a_thicker_block_is_touched_earlier() {
    // lateral: the 65 mm sponge before the 56 mm cube before the 43 mm die
    let onset = |label: &str| {
        let mut sim = BarrettSim::new(BarrettSpec::default(), 1).unwrap();
        sim.place(objects().into_iter().find(|o| o.label == label).unwrap());
        let r = sim
            .execute(&squeeze(Configuration::Lateral, Speed::Medium))
            .unwrap();
        r.validate().unwrap();
        sim.last_contact_step().unwrap()
    };
    let (a, b, c) = (onset("yellowsponge"), onset("kinova"), onset("sbdie"));
    assert!(a < b && b < c, "{a} {b} {c}");
}

#[test]
fn a_memory_foam_is_still_compressed_at_the_next_squeeze() {
    // the second squeeze 30 s later: a V/GV foam is thinner (residual strain), so the
    // opposite fingers touch it later; an RL foam has recovered (placed at the same spot
    // both times, to isolate the memory)
    let onsets = |name: &str| {
        let still = BarrettSimConfig {
            placement_mm: 0.0,
            ..BarrettSimConfig::default()
        };
        let mut sim = BarrettSim::with_config(BarrettSpec::default(), still, 1).unwrap();
        sim.place(foam(name));
        let a = squeeze(Configuration::Opposite, Speed::Medium);
        sim.execute(&a).unwrap();
        let first = sim.last_contact_step().unwrap();
        let r = sim.execute(&a).unwrap();
        assert_eq!(r.trial, 1);
        (first, sim.last_contact_step().unwrap())
    };
    let (gv1, gv2) = onsets("GV5030");
    assert!(gv2 >= gv1 + 3, "memory foam: {gv1} -> {gv2}");
    let (rl1, rl2) = onsets("RL4040");
    assert_eq!(rl1, rl2, "RL recovers in 30 s");
}

#[test]
fn each_squeeze_places_the_block_a_little_differently() {
    // an RL foam recovers fully, so only the eye-placed offset moves the first contact
    let onsets = |placement_mm: f64| {
        let config = BarrettSimConfig {
            placement_mm,
            ..BarrettSimConfig::default()
        };
        let mut sim = BarrettSim::with_config(BarrettSpec::default(), config, 4).unwrap();
        sim.place(foam("RL4040"));
        let a = squeeze(Configuration::Opposite, Speed::Slow);
        (0..6)
            .map(|_| {
                sim.execute(&a).unwrap();
                sim.last_contact_step().unwrap()
            })
            .collect::<Vec<_>>()
    };
    let fixed = onsets(0.0);
    assert!(fixed.iter().all(|o| *o == fixed[0]), "{fixed:?}");
    let moved = onsets(4.0);
    assert!(moved.iter().any(|o| *o != moved[0]), "{moved:?}");
}

#[test]
fn the_same_seed_gives_the_same_recording() {
    let (a, _) = run("T2030", Configuration::Opposite, Speed::Fast, 9);
    let (b, _) = run("T2030", Configuration::Opposite, Speed::Fast, 9);
    let (c, _) = run("T2030", Configuration::Opposite, Speed::Fast, 10);
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn streaming_can_stop_early() {
    let mut sim = BarrettSim::new(BarrettSpec::default(), 1).unwrap();
    sim.place(foam("T3240"));
    let mut n = 0;
    let r = sim
        .execute_streaming(&squeeze(Configuration::Lateral, Speed::Fast), &mut |_| {
            n += 1;
            if n == 50 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert_eq!(r.frames.len(), 50);
}

#[test]
fn bad_requests_are_typed_errors() {
    let mut sim = BarrettSim::new(BarrettSpec::default(), 1).unwrap();
    let a = squeeze(Configuration::Opposite, Speed::Slow);
    assert!(matches!(sim.execute(&a), Err(Error::InvalidParam { name, .. }) if name == "object"));
    sim.place(foam("T2545"));
    let mut bad = a.clone();
    bad.primitive = "palpate".into();
    assert!(matches!(sim.execute(&bad), Err(Error::Unsupported { .. })));
    let mut bad = a.clone();
    bad.speed = 0.45;
    assert!(matches!(sim.execute(&bad), Err(Error::InvalidParam { name, .. }) if name == "speed"));
    let mut bad = a.clone();
    bad.configuration = vec![4.0];
    assert!(sim.execute(&bad).is_err());
    let die = objects().into_iter().find(|o| o.label == "bbdie").unwrap();
    sim.place(die);
    let e = sim
        .execute(&squeeze(Configuration::Lateral, Speed::Slow))
        .unwrap_err();
    assert!(
        e.to_string().contains("bbdie") && e.to_string().contains("lateral"),
        "{e}"
    );
    // the opposite configuration still takes it
    assert!(sim.execute(&a).is_ok());
}

#[test]
fn a_bad_config_is_a_typed_error() {
    use tactile_hw::barrett::BarrettSimConfig;
    for bad in [
        BarrettSimConfig {
            breakaway_nm: 0.0,
            ..Default::default()
        },
        BarrettSimConfig {
            idle_s: f64::NAN,
            ..Default::default()
        },
        BarrettSimConfig {
            samples_per_link: 1,
            ..Default::default()
        },
    ] {
        assert!(matches!(
            BarrettSim::with_config(BarrettSpec::default(), bad, 1),
            Err(Error::InvalidParam { .. })
        ));
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// Any foam sample, action and seed: a valid recording inside the pads' range and the
    /// joint limits, the onset (if any) inside it, and a stop event that ended it.
    #[test]
    fn every_squeeze_is_a_valid_recording(f in 0usize..20, a in 0usize..9, seed in 0u64..1000) {
        let spec = BarrettSpec::default();
        let foam = &foams()[f];
        let mut sim = BarrettSim::new(spec.clone(), seed).unwrap();
        sim.place(FoamSample::draw(foam, 0.15, seed).unwrap());
        let r = sim.execute(&Squeeze::all()[a].to_action()).unwrap();
        r.validate().unwrap();
        proptest::prop_assert!(sim.last_stop().is_some());
        if let Some(on) = sim.last_contact_step() {
            proptest::prop_assert!(on < r.frames.len());
        }
        for fr in &r.frames {
            tactile_hw::barrett::kinematics::check_joints(&spec, &fr.joint_positions, 1e-9).unwrap();
            proptest::prop_assert!(fr.tactile_values().iter().all(|v| (0.0..=10.0).contains(v)));
            proptest::prop_assert!(fr.joint_torques.iter().all(|t| t.abs() <= 1.0));
        }
    }
}

#[test]
fn a_new_session_keeps_the_hand_and_restarts_the_noise() {
    // the idle frames (nothing touched yet) show the hand's per-cell offsets plus noise
    let idle = |hand: u64, session: Option<u64>| {
        let mut sim = BarrettSim::new(BarrettSpec::default(), hand).unwrap();
        if let Some(s) = session {
            sim.new_session(s);
        }
        sim.place(foam("RL4040"));
        let r = sim
            .execute(&squeeze(Configuration::Lateral, Speed::Fast))
            .unwrap();
        let n = 80.0;
        let mean: Vec<f64> = (0..r.frames[0].pads[1].values.len())
            .map(|c| {
                r.frames[..80]
                    .iter()
                    .map(|f| f.pads[1].values[c])
                    .sum::<f64>()
                    / n
            })
            .collect();
        (r, mean)
    };
    let (a, ma) = idle(3, Some(10));
    let (b, mb) = idle(3, Some(11));
    let (_, mc) = idle(4, Some(10));
    assert_ne!(a, b, "another session draws other noise");
    let dist = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| (p - q).abs()).sum::<f64>();
    // the same hand's offsets agree far better than another hand's
    assert!(
        dist(&ma, &mb) * 3.0 < dist(&ma, &mc),
        "{} {}",
        dist(&ma, &mb),
        dist(&ma, &mc)
    );
    let (d, _) = idle(3, Some(10));
    assert_eq!(a, d);
}
