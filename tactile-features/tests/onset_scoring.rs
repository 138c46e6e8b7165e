//! Scoring of [`detect_contact`] against the Barrett simulator's true first contact
//! ([`BarrettSim::last_contact_step`]).
//!
//! The grid: every Table 2.6 foam (a fresh ±15 % sample per seed) and every Table 2.5
//! object, × 3 configurations × 3 speeds (the blue and pink dice do not fit the lateral
//! configuration): 255 squeezes per seed. Development seeds 0–4 chose the rule and its
//! parameters; held-out seeds 100–104 score it (module docs of `grasp_series` hold the
//! numbers).
//!
//! - `onset_sweep_on_development_seeds` (ignored): the parameter sweep;
//! - `onset_report` (ignored): the tables on development and held-out seeds
//!   (`cargo test --release -p tactile-features --test onset_scoring -- --ignored --nocapture`);
//! - `detector_stays_within_its_documented_bounds_on_held_out_seeds`: a fast check on one
//!   held-out seed that fails when the detector degrades past the bounds in the module docs.

use tactile_core::{Gripper, Recording};
use tactile_features::grasp_series::{ContactCue, ContactParams, HandLayout, detect_contact};
use tactile_hw::barrett::materials::{FoamSample, foams, objects};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::sim::{BarrettSim, Placed};
use tactile_hw::barrett::{BarrettSpec, PAD_NAMES, joint};

/// One scored squeeze.
#[derive(Debug, Clone, Copy)]
struct Scored {
    configuration: Configuration,
    speed: Speed,
    foam: bool,
    /// detected − true, samples (`None`: no detection).
    error: Option<i64>,
}

/// Every squeeze of the grid for `seed`, passed to `f` with its true contact step.
fn for_each_squeeze(seed: u64, mut f: impl FnMut(&Recording, usize, Configuration, Speed, bool)) {
    let mut sim = BarrettSim::new(BarrettSpec::default(), seed).unwrap();
    let mut placed: Vec<Placed> = foams()
        .iter()
        .enumerate()
        .map(|(i, foam)| {
            FoamSample::draw(foam, 0.15, seed * 1000 + i as u64)
                .unwrap()
                .into()
        })
        .collect();
    placed.extend(objects().into_iter().map(Placed::from));
    for p in placed {
        let foam = matches!(p, Placed::Foam(_));
        for configuration in Configuration::ALL {
            if configuration == Configuration::Lateral && !p.fits_lateral() {
                continue;
            }
            for speed in Speed::ALL {
                sim.place(p.clone());
                let rec = sim
                    .execute(
                        &Squeeze {
                            configuration,
                            speed,
                        }
                        .to_action(),
                    )
                    .unwrap();
                let truth = sim.last_contact_step().expect("every grid squeeze touches");
                f(&rec, truth, configuration, speed, foam);
            }
        }
    }
}

fn score(seeds: &[u64], p: &ContactParams, with_speed: bool) -> Vec<Scored> {
    let layout = HandLayout::barrett();
    let mut out = Vec::new();
    for &seed in seeds {
        for_each_squeeze(seed, |rec, truth, configuration, speed, foam| {
            let s = with_speed.then_some(rec.action.speed);
            let found = detect_contact(rec, &layout, p, s).ok();
            let error = found.map(|o| o.step as i64 - truth as i64);
            if std::env::var("ONSET_DEBUG").is_ok_and(|v| v == "all") {
                eprintln!(
                    "ROW {} {} {foam} {:?} {:?}",
                    configuration.id(),
                    speed.rad_s(),
                    error,
                    found.map(|o| match o.cue {
                        ContactCue::Taxel { pad, .. } => format!("pad{pad}"),
                        ContactCue::PadSum { pad } => format!("sum{pad}"),
                        c => format!("{c:?}"),
                    })
                );
            } else if std::env::var("ONSET_DEBUG").is_ok()
                && error.is_none_or(|e| !(-EARLY..=100).contains(&e))
            {
                eprintln!(
                    "{:?} {configuration:?} {speed:?} truth {truth} n {} -> {found:?}",
                    rec.object.as_ref().map(|o| o.class.clone()),
                    rec.frames.len()
                );
            }
            out.push(Scored {
                configuration,
                speed,
                foam,
                error,
            });
        });
    }
    out
}

/// Summary of a set of scored squeezes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Summary {
    n: usize,
    median_abs: i64,
    p90_abs: i64,
    missed: usize,
    /// detections more than [`EARLY`] samples before the true contact
    early: usize,
}

/// A detection counts as a false early one when it is more than 10 samples (50 ms) before
/// the true contact.
const EARLY: i64 = 10;

fn summary<'a>(s: impl Iterator<Item = &'a Scored>) -> Summary {
    let mut abs = Vec::new();
    let (mut n, mut missed, mut early) = (0, 0, 0);
    for x in s {
        n += 1;
        match x.error {
            None => missed += 1,
            Some(e) => {
                abs.push(e.abs());
                if e < -EARLY {
                    early += 1;
                }
            }
        }
    }
    abs.sort_unstable();
    let q = |p: f64| {
        if abs.is_empty() {
            -1
        } else {
            abs[((abs.len() - 1) as f64 * p).round() as usize]
        }
    };
    Summary {
        n,
        median_abs: q(0.5),
        p90_abs: q(0.9),
        missed,
        early,
    }
}

fn line(name: &str, s: Summary) -> String {
    // 200 Hz: 5 ms per sample
    format!(
        "| {name} | {} | {} ({} ms) | {} ({} ms) | {} | {} |",
        s.n,
        s.median_abs,
        s.median_abs * 5,
        s.p90_abs,
        s.p90_abs * 5,
        s.missed,
        s.early
    )
}

fn table(scored: &[Scored]) -> String {
    let mut out = vec![
        "| squeezes | n | median \\|error\\| | p90 \\|error\\| | missed | early > 50 ms |"
            .to_string(),
        "|---|---|---|---|---|---|".to_string(),
        line("all", summary(scored.iter())),
        line("foams", summary(scored.iter().filter(|s| s.foam))),
        line(
            "Table 2.5 objects",
            summary(scored.iter().filter(|s| !s.foam)),
        ),
    ];
    for c in Configuration::ALL {
        for v in Speed::ALL {
            out.push(line(
                &format!("config {} {:?}", c.id(), v),
                summary(
                    scored
                        .iter()
                        .filter(|s| s.configuration == c && s.speed == v),
                ),
            ));
        }
    }
    out.join("\n")
}

const DEVELOPMENT: [u64; 5] = [0, 1, 2, 3, 4];
const HELD_OUT: [u64; 5] = [100, 101, 102, 103, 104];

#[test]
fn the_barrett_layout_matches_the_simulator() {
    let l = HandLayout::barrett();
    for (k, f) in l.fingers.iter().enumerate() {
        let (b, t) = joint::FINGER[k];
        assert_eq!(f.base_joint, b);
        // the fingertip torque is published as the tip joint's effort
        assert_eq!(f.tip_torque, Some(t));
        assert_eq!(PAD_NAMES[f.pad.unwrap()], format!("finger{}", k + 1));
    }
    assert_eq!(
        l.shared_pads
            .iter()
            .map(|&p| PAD_NAMES[p])
            .collect::<Vec<_>>(),
        ["palm"]
    );
}

#[test]
#[ignore = "development seeds: the parameter sweep (prints)"]
fn onset_sweep_on_development_seeds() {
    let base = ContactParams::default();
    let mut cands = vec![base];
    // ONSET_GRID="pad_k,pad_h,pad_jump,torque_k,torque_h,torque_jump;…"
    let grid = std::env::var("ONSET_GRID").unwrap_or_default();
    for t in grid.split(';').filter(|t| !t.is_empty()) {
        let v: Vec<f64> = t.split(',').map(|x| x.parse().unwrap()).collect();
        cands.push(ContactParams {
            pad_k: v[0],
            pad_h: v[1],
            pad_jump: v[2],
            torque_k: v[3],
            torque_h: v[4],
            torque_jump: v[5],
            pad_sum_k: v[6],
            pad_sum_h: v[7],
            ..base
        });
    }
    for p in cands {
        let s = score(&DEVELOPMENT, &p, true);
        let all = summary(s.iter());
        let foam = summary(s.iter().filter(|s| s.foam));
        eprintln!(
            "pad k {} h {} jump {} torque k {} h {} jump {} sum k {} h {}: all {all:?} foams {foam:?} objects {:?}",
            p.pad_k,
            p.pad_h,
            p.pad_jump,
            p.torque_k,
            p.torque_h,
            p.torque_jump,
            p.pad_sum_k,
            p.pad_sum_h,
            summary(s.iter().filter(|s| !s.foam))
        );
    }
}

#[test]
#[ignore = "development and held-out seeds: the tables of the module docs (prints)"]
fn onset_report() {
    for (name, seeds) in [
        ("development 0-4", DEVELOPMENT),
        ("held-out 100-104", HELD_OUT),
    ] {
        let s = score(&seeds, &ContactParams::default(), true);
        eprintln!("## {name}\n{}\n", table(&s));
    }
    let s = score(&HELD_OUT, &ContactParams::default(), false);
    eprintln!(
        "## held-out, speed not given\n{}",
        line("all", summary(s.iter()))
    );
}

/// The bounds documented in `grasp_series`'s module docs, for one held-out seed (255
/// squeezes): the detector scored median 20 / p90 67 frames, no miss and 8 early
/// detections in 1275 held-out squeezes (objects median 8, p90 31); seed 100 alone 19 / 69,
/// 1 early (objects 7 / 23). The bounds leave room for one seed's spread, not for a
/// regression (the threshold detector it replaces scored median 89 and missed 295 of 900
/// foam squeezes).
#[test]
fn detector_stays_within_its_documented_bounds_on_held_out_seeds() {
    let s = score(&[HELD_OUT[0]], &ContactParams::default(), true);
    let all = summary(s.iter());
    let objs = summary(s.iter().filter(|s| !s.foam));
    assert_eq!(all.n, 255);
    assert!(all.median_abs <= 25, "{all:?}");
    assert!(all.p90_abs <= 100, "{all:?}");
    assert!(all.missed <= 1, "{all:?}");
    assert!(all.early <= 4, "{all:?}");
    eprintln!(
        "held-out seed {}: all {all:?}, objects {objs:?}",
        HELD_OUT[0]
    );
    assert!(objs.median_abs <= 15 && objs.p90_abs <= 45, "{objs:?}");
}
