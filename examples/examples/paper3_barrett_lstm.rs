//! Paper 3 end to end on the simulated Barrett Hand BH8-282: first one squeeze — a foam
//! sample within its datasheet's ±15 %, the action `(configuration, speed)`, the 200 Hz
//! topics with their stale taxel frames, the true first contact, the 107-channel LSTM input
//! — then the full reproduction: every dataset of Table 3.1 built from simulated squeezes,
//! one LSTM per dataset (classes, class-weighted intervals, SmoothL1 regression), the
//! results of chapter 4 beside the thesis's and the action-selection summary of §4.6
//! (`OUT_DIR/paper3/report.md`, `results.json`, confusion matrices, squeeze plots).
//!
//! ```text
//! cargo run --release -p tactile-examples --example paper3_barrett_lstm -- [OUT_DIR] [SEED] [--quick]
//! ```

use tactile_core::Gripper;
use tactile_eval::reproduce::ReproduceOptions;
use tactile_eval::reproduce::paper3;
use tactile_hw::barrett::kinematics::palm_distance_mm;
use tactile_hw::barrett::materials::{FoamSample, foams};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::{BarrettSim, BarrettSpec};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let mut pos = args.iter().filter(|a| !a.starts_with("--"));
    let out_dir = pos.next().cloned().unwrap_or_else(|| "out".into());
    let seed: u64 = pos.next().map(|s| s.parse()).transpose()?.unwrap_or(0);

    // One squeeze: the lateral configuration at 0.3 rad/s on a V4515 memory foam.
    let spec = BarrettSpec::default();
    let mut sim = BarrettSim::new(spec.clone(), seed)?;
    let v4515 = foams()
        .into_iter()
        .find(|f| f.name == "V4515")
        .ok_or_else(|| anyhow::anyhow!("V4515 is in Table 2.6"))?;
    let sample = FoamSample::draw(&v4515, 0.15, seed)?;
    println!(
        "{}: labelled CV40 {} kPa, this sample {:.2} kPa, density {:.1} kg/m³",
        v4515.name, v4515.cv40_label_kpa, sample.cv40_kpa, sample.density_kg_m3
    );
    sim.place(sample);
    let action = Squeeze {
        configuration: Configuration::Lateral,
        speed: Speed::Slow,
    };
    let rec = sim.execute(&action.to_action())?;
    let t0 = sim
        .last_contact_step()
        .ok_or_else(|| anyhow::anyhow!("the fingers never touched the foam"))?;
    let distinct = rec
        .frames
        .windows(2)
        .filter(|w| w[0].pads[1].values != w[1].pads[1].values)
        .count();
    println!(
        "{} on {} pads, {} joints: {} messages at 200 Hz, F1's pad changed {} times (about 25 Hz), \
         first contact at message {t0}, stopped by {:?}",
        sim.name(),
        sim.pads().len(),
        sim.joints().len(),
        rec.frames.len(),
        distinct,
        sim.last_stop()
    );
    let d0 = palm_distance_mm(&spec, &rec.frames[t0].joint_positions)?;
    let d1 = palm_distance_mm(&spec, &rec.frames[rec.frames.len() - 1].joint_positions)?;
    println!(
        "compression c = |d(t) − d(t0)| at the end: {:.1} mm (fingertips {d0:.1} → {d1:.1} mm from the palm)",
        (d1 - d0).abs()
    );
    let x = paper3::to_sequence(&rec, t0, 8)?;
    println!(
        "LSTM input: {} steps × {} channels (96 taxels, 8 joints, 3 fingertip torques; 8 messages per step)",
        x.nrows(),
        x.ncols()
    );

    // The reproduction: Table 3.1's datasets and chapter 4's experiments.
    let summary = paper3::run(&ReproduceOptions {
        out_dir: out_dir.into(),
        seed,
        quick,
        force: true,
    })?;
    println!("\n{}", summary.text);
    Ok(())
}
