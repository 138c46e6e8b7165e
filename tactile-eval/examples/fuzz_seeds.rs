//! Seed corpus of the fuzz targets (`fuzz/`): real files of `../shared/data` truncated and
//! mutated (CSV, `.npy`/`.npy.gz`, iCub text; recordings and dataset JSON converted from
//! them), plus files the crate's writers produce (model files, results.json, Barrett `.npz`,
//! ROS bags) and transcripts of the device emulators (line protocols, DSACON32).
//!
//! ```text
//! cargo run -p tactile-eval --example fuzz_seeds -- fuzz/corpus [../shared/data]
//! ```
//!
//! writes `fuzz/corpus/<target>/<seed>` (gitignored; never commit it: it holds pieces of
//! the shared data). Deterministic: mutations come from a fixed seed.

use std::path::{Path, PathBuf};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tactile_core::{Gripper, PluginConfig, Recording};
use tactile_eval::io::{self, NpyKind, NpyOptions};
use tactile_hw::barrett::materials::{FoamSample, foams};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::{BarrettSim, BarrettSpec};
use tactile_hw::dsacon::codec::{MatrixConfig, encode_packet};
use tactile_hw::dsacon::emulator::{DsaconEmulator, EmulatorFaults as DsaFaults};
use tactile_hw::transport::ScriptedStream;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

#[path = "../tests/support/bag_writer.rs"]
mod bag_writer;

struct Out {
    root: PathBuf,
    rng: ChaCha8Rng,
}

impl Out {
    fn put(&self, target: &str, name: &str, bytes: &[u8]) -> Result<()> {
        let dir = self.root.join(target);
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join(name), bytes).map_err(|e| format!("{target}/{name}: {e}").into())
    }

    /// `bytes`, and three mutants: cut at a random point, one byte changed, a span
    /// repeated.
    fn put_mutated(&mut self, target: &str, name: &str, bytes: &[u8]) -> Result<()> {
        self.put(target, name, bytes)?;
        if bytes.len() < 4 {
            return Ok(());
        }
        let n = bytes.len();
        let cut = self.rng.random_range(1..n);
        self.put(target, &format!("{name}.cut"), &bytes[..cut])?;
        let mut flipped = bytes.to_vec();
        let i = self.rng.random_range(0..n);
        flipped[i] = self.rng.random();
        self.put(target, &format!("{name}.flip"), &flipped)?;
        let a = self.rng.random_range(0..n);
        let b = (a + self.rng.random_range(1..=16)).min(n);
        let mut dup = bytes[..b].to_vec();
        dup.extend_from_slice(&bytes[a..]);
        self.put(target, &format!("{name}.dup"), &dup)
    }
}

/// Raw bytes of a `.npy` (gzip decoded when compressed).
fn npy_bytes(path: &Path) -> Result<Vec<u8>> {
    let raw = std::fs::read(path)?;
    if raw.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::new();
        std::io::Read::read_to_end(&mut flate2::read::MultiGzDecoder::new(&raw[..]), &mut out)?;
        Ok(out)
    } else {
        Ok(raw)
    }
}

/// The first `rows` rows (first axis) of a C-order `.npy` v1, with its header rewritten.
fn npy_head(bytes: &[u8], rows: usize) -> Result<Vec<u8>> {
    if !bytes.starts_with(b"\x93NUMPY") || bytes[6] != 1 {
        return Err("not a version-1 .npy".into());
    }
    let hlen = usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
    let header = std::str::from_utf8(&bytes[10..10 + hlen])?;
    let s = header.find("'shape': (").ok_or("no shape")? + 10;
    let e = s + header[s..].find(')').ok_or("no shape end")?;
    let dims: Vec<usize> = header[s..e]
        .split(',')
        .filter(|t| !t.trim().is_empty())
        .map(|t| t.trim().parse())
        .collect::<std::result::Result<_, _>>()?;
    let descr = header.find("'descr': '").ok_or("no descr")? + 10;
    let item: usize = header[descr + 2..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect::<String>()
        .parse()?;
    let row: usize = dims[1..].iter().product::<usize>() * item;
    let rows = rows.min(dims[0]);
    let mut shape: Vec<String> = dims.iter().map(ToString::to_string).collect();
    shape[0] = rows.to_string();
    let shape = if shape.len() == 1 {
        format!("({},)", shape[0])
    } else {
        format!("({})", shape.join(", "))
    };
    let mut h = format!("{}{}{}", &header[..s - 1], shape, &header[e + 1..]);
    let h_trim = h.trim_end().to_string();
    h = h_trim;
    while (10 + h.len() + 1) % 64 != 0 {
        h.push(' ');
    }
    h.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((h.len() as u16).to_le_bytes());
    out.extend(h.as_bytes());
    out.extend(&bytes[10 + hlen..10 + hlen + rows * row]);
    Ok(out)
}

fn gzip(bytes: &[u8]) -> Result<Vec<u8>> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut e, bytes)?;
    Ok(e.finish()?)
}

fn barrett_recording(seed: u64, frames: usize) -> Result<Recording> {
    let mut sim = BarrettSim::new(BarrettSpec::default(), seed)?;
    let gv = foams()
        .into_iter()
        .find(|f| f.name == "GV5030")
        .ok_or("foam")?;
    sim.place(FoamSample::draw(&gv, 0.15, seed)?);
    let a = Squeeze {
        configuration: Configuration::Lateral,
        speed: Speed::Fast,
    }
    .to_action();
    let mut r = sim.execute(&a)?;
    let step = (r.frames.len() / frames).max(1);
    r.frames = r.frames.into_iter().step_by(step).take(frames).collect();
    Ok(r)
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(root) = args.first() else {
        return Err("usage: fuzz_seeds OUT_DIR [DATA_DIR (default ../shared/data)]".into());
    };
    let data = PathBuf::from(args.get(1).map_or("../shared/data", String::as_str));
    let mut out = Out {
        root: PathBuf::from(root),
        rng: ChaCha8Rng::seed_from_u64(14),
    };
    let tmp = tempfile::tempdir()?;

    // CSV: the shared labels/index CSVs, first lines; a tabular CSV of real images
    for (i, rel) in [
        "taislab-tactile-images/labels.csv",
        "lstm-haptic-fusion/kinesthetic_raw_labels.csv",
        "biotac-slide-20-50/index.csv",
        "phac2-hold-biotac/labels.csv",
    ]
    .iter()
    .enumerate()
    {
        let text = std::fs::read_to_string(data.join(rel)).map_err(|e| format!("{rel}: {e}"))?;
        let head: String = text.lines().take(6).map(|l| format!("{l}\n")).collect();
        let head = head.replacen("class_name", "label", 1);
        out.put_mutated("csv_table", &format!("labels{i}.csv"), head.as_bytes())?;
    }
    let images = data.join("taislab-tactile-images/images_u8.npy");
    let labels = data.join("taislab-tactile-images/labels.csv");
    let mut opts = NpyOptions::new(NpyKind::Tabular);
    opts.flatten_channel_axes = true;
    let img_head = npy_head(&npy_bytes(&images)?, 8)?;
    let lab_head: String = std::fs::read_to_string(&labels)?
        .lines()
        .take(9)
        .map(|l| format!("{l}\n"))
        .collect();
    let (ip, lp) = (tmp.path().join("i.npy"), tmp.path().join("l.csv"));
    std::fs::write(&ip, &img_head)?;
    std::fs::write(&lp, &lab_head)?;
    let tab = io::read_npy_dataset(&images, &labels, &opts)?
        .into_tabular()
        .ok_or("tabular")?;
    // 8 images of two classes, 6 taxels of their row 14
    let rows = [0, 1, 2, 3, 50, 51, 52, 53];
    let cols: Vec<usize> = (14 * 50 + 20..14 * 50 + 26).collect();
    let x = tab
        .x
        .select(ndarray::Axis(0), &rows)
        .select(ndarray::Axis(1), &cols);
    let names = cols.iter().map(|c| format!("taxel{c}")).collect();
    let y: Vec<usize> = rows.iter().map(|&r| tab.labels.y[r]).collect();
    let mut labels8 = tactile_core::Labels::new(tab.labels.class_names.clone(), y)?;
    labels8.groups = (0..8).map(|i| format!("g{}", i % 4)).collect();
    let small = tactile_core::TabularDataset::new(x, names, labels8)?;
    let csv = tmp.path().join("t.csv");
    io::write_csv_table(&csv, &small, &io::ExportOptions::default(), true)?;
    out.put_mutated("csv_table", "images.csv", &std::fs::read(&csv)?)?;

    // npy: every shared array, first rows; one gzip-compressed
    for (k, rel) in [
        "taislab-tactile-images/images_u8.npy",
        "lstm-haptic-fusion/kinesthetic_raw_f64.npy",
        "lstm-haptic-fusion/tactile_norm_u8.npy.gz",
        "phac2-hold-biotac/electrodes_u16.npy",
        "phac2-hold-biotac/joint_eff_pos_vel_f64.npy",
        "biotac-slide-20-50/bio_i16.npy.gz",
    ]
    .iter()
    .enumerate()
    {
        let b = npy_bytes(&data.join(rel)).map_err(|e| format!("{rel}: {e}"))?;
        let head = npy_head(&b, 1)?;
        // keep seeds small: at most 4 kB of data
        let cut = head.len().min(4096);
        let head = if cut < head.len() {
            npy_head(&b, 0)?
        } else {
            head
        };
        out.put_mutated("npy", &format!("a{k}.npy"), &head)?;
    }
    out.put(
        "npy",
        "a0.npy.gz",
        &gzip(&img_head[..img_head.len().min(2000)])?,
    )?;

    // iCub: the first one or two time slices of a few grasps
    for (i, name) in ["book_11.txt", "none_15.txt", "lotion_6.txt"]
        .iter()
        .enumerate()
    {
        let text = std::fs::read_to_string(data.join("icub-grasp/iCubGraspDataset").join(name))?;
        let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
        let take = 1 + 7 * (1 + i % 2);
        let head: String = lines.iter().take(take).map(|l| format!("{l}\n")).collect();
        out.put_mutated("icub", name, head.as_bytes())?;
    }

    // recordings and datasets, as the writers write them
    let rec = barrett_recording(3, 4)?;
    let p = tmp.path().join("r.jsonl");
    io::write_recordings(&p, std::slice::from_ref(&rec), true)?;
    out.put_mutated("recordings", "barrett.jsonl", &std::fs::read(&p)?)?;
    let p = tmp.path().join("d.json");
    io::write_dataset(&p, &small, true)?;
    out.put_mutated("dataset_json", "tabular.json", &std::fs::read(&p)?)?;
    let kin = data.join("lstm-haptic-fusion/kinesthetic_raw_f64.npy");
    let kin_head = npy_head(&npy_bytes(&kin)?, 3)?;
    let kin_labels: String =
        std::fs::read_to_string(data.join("lstm-haptic-fusion/kinesthetic_raw_labels.csv"))?
            .lines()
            .take(4)
            .map(|l| format!("{l}\n"))
            .collect();
    std::fs::write(&ip, &kin_head)?;
    std::fs::write(&lp, &kin_labels)?;
    let mut seq_opts = NpyOptions::new(NpyKind::Sequences);
    seq_opts.flatten_channel_axes = true;
    if let Ok(mut d) = io::read_npy_dataset(&ip, &lp, &seq_opts) {
        if let io::Dataset::Sequences(s) = &mut d {
            for q in &mut s.sequences {
                let keep = q.nrows().min(5);
                *q = q.slice_axis(ndarray::Axis(0), (..keep).into()).to_owned();
            }
        }
        let p = tmp.path().join("s.json");
        io::write_dataset(&p, &d, true)?;
        out.put_mutated("dataset_json", "sequences.json", &std::fs::read(&p)?)?;
    }

    // experiment configs
    for (i, text) in [
        r#"{"classifiers":[{"name":"knn","params":{"k":3}},{"name":"svm"}]}"#,
        r#"{"classifiers":[{"name":"mlp","params":{"hidden":4,"alpha":0.01}},{"name":"decision_tree","params":{"max_depth":3}}]}"#,
        r#"{"classifiers":[{"name":"emr"},{"name":"kde_nb"},{"name":"gaussian_nb"},{"name":"svm_linear"}]}"#,
    ]
    .iter()
    .enumerate()
    {
        out.put_mutated("experiment_config", &format!("exp{i}.json"), text.as_bytes())?;
    }

    // model files: the golden files of tests/data/models
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/models");
    for e in std::fs::read_dir(&models)? {
        let p = e?.path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".expected.json") {
            out.put("model_file", &name, &std::fs::read(&p)?)?;
        }
    }

    // results.json of a small cross-validation
    let run = tmp.path().join("run");
    let req = tactile_eval::cli::EvalRequest {
        data: tactile_eval::cli::DataSource {
            data: csv.clone(),
            labels: None,
            label_col: "label".into(),
            group_col: Some("group".into()),
            npy_kind: NpyKind::Tabular,
            channels_first: false,
            flatten_channel_axes: false,
        },
        classifiers: vec!["gaussian_nb".into(), "decision_tree".into()],
        config: None,
        descriptor: None::<PluginConfig>,
        folds: 2,
        grouped: false,
        seed: 0,
        repeats: 1,
        jobs: Some(1),
        out_dir: run.clone(),
        force: true,
    };
    match tactile_eval::cli::eval(&req) {
        Ok(()) => out.put_mutated(
            "results_json",
            "results.json",
            &std::fs::read(run.join("results.json"))?,
        )?,
        Err(e) => eprintln!("no results.json seed: {}", e.message),
    }

    // Barrett .npz and ROS bag of a simulated squeeze
    let p = tmp.path().join("b.npz");
    io::write_barrett_npz(&p, &rec, &io::NpzKeys::default(), true)?;
    out.put_mutated("barrett_npz", "squeeze.npz", &std::fs::read(&p)?)?;
    let p = tmp.path().join("b.bag");
    let conns = [
        bag_writer::joint_conn(),
        bag_writer::tactile_conn("/bhand_node/tact_array"),
    ];
    bag_writer::write_bag(&p, &conns, &bag_writer::messages_of(&rec, 1), 2);
    out.put_mutated("rosbag", "squeeze.bag", &std::fs::read(&p)?)?;

    // line protocols: host scripts (emulator side) and the emulators' replies (client side)
    let strain_host = "HELLO\nSPEED 200\nROT 0\nCLOSE 5\nREAD\nREAD\nOPEN\nCLOSE 40\nREAD\n";
    let takk_host = "HELLO\nMOVE 10 10 6\nREAD\nMOVE 12 10 6\nREAD\n";
    {
        use tactile_hw::strain_gripper::serial::{EmulatorFaults, StrainGripperEmulator};
        use tactile_hw::strain_gripper::{
            StrainGripperConfig, StrainGripperPhysics, nominal_object,
        };
        let mut physics = StrainGripperPhysics::new(StrainGripperConfig::default(), 1)?;
        physics.place(nominal_object("apple"));
        let mut s = ScriptedStream::new(strain_host);
        StrainGripperEmulator::new(physics, EmulatorFaults::default()).serve(&mut s)?;
        out.put_mutated(
            "line_emulator",
            "strain",
            &[b"\x00", strain_host.as_bytes()].concat(),
        )?;
        out.put_mutated("line_client", "strain", &[b"\x00", s.written()].concat())?;
    }
    {
        use tactile_hw::takktile::TakkTileSpec;
        use tactile_hw::takktile::procedure::ScannerPhysics;
        use tactile_hw::takktile::serial::{EmulatorFaults, TakkTileEmulator};
        let physics = ScannerPhysics::new(TakkTileSpec::paper_units(), 50.0, 1)?;
        let mut s = ScriptedStream::new(takk_host);
        TakkTileEmulator::new(physics, EmulatorFaults::default()).serve(&mut s)?;
        out.put_mutated(
            "line_emulator",
            "takktile",
            &[b"\x01", takk_host.as_bytes()].concat(),
        )?;
        out.put_mutated("line_client", "takktile", &[b"\x01", s.written()].concat())?;
    }

    // DSACON32: the host's connect + frame commands, and the emulator's replies
    let mut host = Vec::new();
    for (id, payload) in [
        (0x03u8, &[0u8, 0, 0][..]),
        (0x01, &[]),
        (0x02, &[]),
        (0x0B, &[0]),
        (0x0B, &[1]),
        (0x03, &[0x80, 0, 0]),
        (0x03, &[0x81, 0, 0]),
        (0x03, &[0xC1, 10, 0]),
    ] {
        host.extend(encode_packet(id, payload)?);
    }
    let m = vec![MatrixConfig::grid(2, 3, 3.4), MatrixConfig::grid(1, 2, 3.4)];
    let frames = vec![vec![vec![9, 4095, 0, 1, 2, 3], vec![7, 8]]];
    let emu = DsaconEmulator::new(m, frames, DsaFaults::default())?;
    let mut s = ScriptedStream::new(host.clone());
    emu.serve(&mut s)?;
    out.put_mutated("dsacon_emulator", "connect_and_frames", &host)?;
    out.put_mutated("dsacon_client", "connect_and_frames", s.written())?;
    out.put_mutated("dsacon_codec", "host", &host)?;
    out.put_mutated("dsacon_codec", "replies", s.written())?;

    let mut n = 0;
    for e in std::fs::read_dir(&out.root)? {
        n += std::fs::read_dir(e?.path())?.count();
    }
    println!("{n} seeds in {}", out.root.display());
    Ok(())
}
