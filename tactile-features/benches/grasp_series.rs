//! criterion bench: paper 3's whole preprocessing of one squeeze — contact onset
//! ([`detect_contact`]) → the recording as a `T × 96` taxel array → per-taxel baseline →
//! active taxels → calibration → truncation → total pressure per pad, and the compression
//! `c(t)` of the lateral configuration (fingertip height above the palm by forward
//! kinematics, F3).
//!
//! The recording: the Barrett simulator (seed 7) squeezing a GV5030 sample laterally at
//! 0.3 rad/s (1 s rest, then the closing until the taxel threshold), held at its last frame
//! up to 2000 frames: 10 s at 200 Hz, 4 pads × 24 taxels, 8 joints, 8 efforts (3
//! fingertip torques). Built outside the timed loop.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ndarray::Array2;
use tactile_core::{Gripper, Recording};
use tactile_features::grasp_series::{
    ACTIVE_RATIO, BASELINE_WINDOW, ContactParams, HandLayout, active_cells, baseline, calibrate,
    compression, detect_contact, total_pressure, truncate,
};
use tactile_hw::barrett::kinematics::finger_frames;
use tactile_hw::barrett::materials::{FoamSample, foams};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::sim::BarrettSim;
use tactile_hw::barrett::{BarrettSpec, joint};

const FRAMES: usize = 2000;

fn recording() -> Recording {
    let mut sim = BarrettSim::new(BarrettSpec::default(), 7).expect("default spec");
    let gv = foams()
        .into_iter()
        .find(|f| f.name == "GV5030")
        .expect("Table 2.6 has GV5030");
    sim.place(FoamSample::draw(&gv, 0.15, 7).expect("valid tolerance"));
    let mut rec = sim
        .execute(
            &Squeeze {
                configuration: Configuration::Lateral,
                speed: Speed::Slow,
            }
            .to_action(),
        )
        .expect("the sample fits the lateral configuration");
    let last = rec.frames.last().expect("frames").clone();
    while rec.frames.len() < FRAMES {
        let mut f = last.clone();
        f.time_s = rec.frames.len() as f64 / 200.0;
        rec.frames.push(f);
    }
    rec.frames.truncate(FRAMES);
    rec
}

/// The whole chain; returns something of every step so nothing is optimised away.
fn chain(rec: &Recording, spec: &BarrettSpec, areas: &[Vec<f64>]) -> (usize, usize, f64, f64) {
    let layout = HandLayout::barrett();
    let onset = detect_contact(
        rec,
        &layout,
        &ContactParams::default(),
        Some(rec.action.speed),
    )
    .expect("the squeeze touches");
    let t0 = onset.step;
    let width = 96;
    let mut x = Array2::zeros((rec.frames.len(), width));
    for (mut row, f) in x.rows_mut().into_iter().zip(&rec.frames) {
        let mut c = 0;
        for p in &f.pads {
            for &v in &p.values {
                row[c] = v;
                c += 1;
            }
        }
    }
    let cells: Vec<usize> = (0..width).collect();
    let base = baseline(x.view(), &cells, t0, BASELINE_WINDOW).expect("t0 > 0");
    // the reversed cell (palm cell 9) is ignored in the detection, kept as data
    let active = active_cells(x.view(), &cells, &base, t0, ACTIVE_RATIO, &[9]).expect("shapes");
    let cal = calibrate(x.view(), &cells, &base).expect("shapes");
    let after = truncate(cal.view(), t0).expect("t0 is a frame");
    let mut last_p = 0.0;
    for (pad, a) in areas.iter().enumerate() {
        let pc: Vec<usize> = (pad * 24..pad * 24 + 24).collect();
        let tp = total_pressure(after.view(), &pc, a).expect("areas");
        last_p += tp.last().map_or(0.0, |v| v.1);
    }
    // lateral: the F3 fingertip's height above the palm
    let (b, t) = joint::FINGER[2];
    let d: Vec<f64> = rec
        .frames
        .iter()
        .map(|f| {
            let fr = finger_frames(&spec.dh, 3, 0.0, f.joint_positions[b], f.joint_positions[t])
                .expect("finite joints");
            fr[3][(2, 3)]
        })
        .collect();
    let c = compression(&d, t0).expect("t0 is a frame");
    (
        t0,
        active.iter().filter(|a| **a).count(),
        last_p,
        c.last().copied().unwrap_or(0.0),
    )
}

fn bench(c: &mut Criterion) {
    let rec = recording();
    let spec = BarrettSpec::default();
    let areas: Vec<Vec<f64>> = sim_areas(&spec);
    let mut g = c.benchmark_group("grasp_series");
    g.bench_with_input(
        BenchmarkId::new("full_chain", format!("{FRAMES}_frames")),
        &rec,
        |b, rec| b.iter(|| black_box(chain(black_box(rec), &spec, &areas))),
    );
    g.bench_with_input(
        BenchmarkId::new("detect_contact", format!("{FRAMES}_frames")),
        &rec,
        |b, rec| {
            b.iter(|| {
                detect_contact(
                    black_box(rec),
                    &HandLayout::barrett(),
                    &ContactParams::default(),
                    Some(rec.action.speed),
                )
            })
        },
    );
    g.finish();
}

/// The cells' areas of the four pads, cm².
fn sim_areas(spec: &BarrettSpec) -> Vec<Vec<f64>> {
    let sim = BarrettSim::new(spec.clone(), 0).expect("default spec");
    sim.pads()
        .iter()
        .map(|p| p.layout.cells.iter().map(|c| c.area_mm2 / 100.0).collect())
        .collect()
}

criterion_group!(benches, bench);
criterion_main!(benches);
