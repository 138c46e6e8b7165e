//! The importers on the real datasets of `shared/data` (read-only, never copied into the
//! repository). Expected values were computed with NumPy 2.4 / Python's csv module, e.g.
//!
//! ```text
//! a = np.load('taislab-tactile-images/images_u8.npy'); int(a[0].sum()), int(a[537].sum()), int(a.sum())
//!     -> 24328 32274 21536906
//! k = np.load('lstm-haptic-fusion/kinesthetic_raw_f64.npy'); k[5,3,40], k[2159,0,0], k[1000,2,17]
//!     -> 94.07 33.83 63.3
//! e = np.load('phac2-hold-biotac/electrodes_u16.npy'); e[7,1,18,999], e[0,0,0,0], e[59,1,5,500]
//!     -> 3484 3341 3448
//! len(set(content_group of tactile_norm_labels.csv)) -> 61
//! ```
//!
//! and the iCub values by reading the text files by hand (see each test).

use std::collections::BTreeMap;
use std::path::PathBuf;

use tactile_eval::EvalError;
use tactile_eval::io::{
    ClassOrder, CsvOptions, Dataset, ExportOptions, IcubOptions, LabelOptions, NpyKind, NpyOptions,
    final_frame_tabular, read_csv_table, read_dataset, read_icub_dir, read_labels_csv,
    read_npy_dataset, read_npy_info, write_csv_table, write_dataset,
};

fn data(rel: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/data/")).join(rel)
}

#[test]
fn taislab_images_22_classes_of_50() {
    let d = read_npy_dataset(
        data("taislab-tactile-images/images_u8.npy"),
        data("taislab-tactile-images/labels.csv"),
        &NpyOptions::new(NpyKind::Images),
    )
    .unwrap()
    .into_images()
    .unwrap();
    assert_eq!(d.images.dim(), (1100, 28, 50));
    assert_eq!(d.labels.n_classes(), 22);
    assert_eq!(d.labels.class_counts(), vec![50; 22]);
    assert_eq!(d.labels.class_names[0], "adhesive");
    assert_eq!(d.labels.class_names[21], "tube");
    let sum = |i: usize| d.images.index_axis(ndarray::Axis(0), i).sum();
    assert_eq!(sum(0), 24328.0);
    assert_eq!(sum(537), 32274.0);
    assert_eq!(d.images.sum(), 21_536_906.0);
    assert!(
        d.images
            .iter()
            .all(|&v| (0.0..=255.0).contains(&v) && v.fract() == 0.0)
    );
    // The sorted class order agrees with the file's own class_id column.
    let by_id = read_labels_csv(
        data("taislab-tactile-images/labels.csv"),
        &LabelOptions {
            class_col: "class_id".into(),
            class_order: ClassOrder::LengthThenName, // numeric order for "0".."21"
            ..LabelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(by_id.y, d.labels.y);
}

#[test]
fn kinesthetic_raw_is_channels_first() {
    let o = NpyOptions {
        channels_first: true,
        ..NpyOptions::new(NpyKind::Sequences)
    };
    let d = read_npy_dataset(
        data("lstm-haptic-fusion/kinesthetic_raw_f64.npy"),
        data("lstm-haptic-fusion/kinesthetic_raw_labels.csv"),
        &o,
    )
    .unwrap()
    .into_sequences()
    .unwrap();
    assert_eq!(d.n_samples(), 2160);
    assert_eq!(d.channel_names, ["c0", "c1", "c2", "c3"]);
    assert!(d.sequences.iter().all(|s| s.dim() == (41, 4)));
    assert_eq!(d.labels.n_classes(), 36);
    assert_eq!(d.labels.class_counts(), vec![60; 36]);
    // seq[i][[t, c]] = array[i, c, t]
    assert_eq!(d.sequences[5][[40, 3]], 94.07);
    assert_eq!(d.sequences[2159][[0, 0]], 33.83);
    assert_eq!(d.sequences[1000][[17, 2]], 63.3);
    assert_eq!(d.labels.class_names[d.labels.y[5]], "antiseptic_bottle");
    assert_eq!(d.labels.class_names[d.labels.y[2159]], "world_ball");
}

#[test]
fn tactile_norm_gz_header_and_4d_rejection() {
    let path = data("lstm-haptic-fusion/tactile_norm_u8.npy.gz");
    let info = read_npy_info(&path).unwrap();
    assert_eq!(info.shape, [1440, 50, 28, 21]);
    assert_eq!(info.dtype, "|u1");
    assert!(!info.fortran_order);
    let labels = data("lstm-haptic-fusion/tactile_norm_labels.csv");
    for kind in [NpyKind::Sequences, NpyKind::Images, NpyKind::Tabular] {
        let e = read_npy_dataset(&path, &labels, &NpyOptions::new(kind)).unwrap_err();
        match &e {
            EvalError::Format {
                path: p, reason, ..
            } => {
                assert_eq!(p, &path);
                assert!(
                    reason.contains("4-D") && reason.contains("[1440, 50, 28, 21]"),
                    "{e}"
                );
            }
            other => panic!("expected a format error, got {other}"),
        }
    }
    // The duplicated content must be split by content_group: 61 groups, 24 classes.
    let l = read_labels_csv(
        &labels,
        &LabelOptions {
            group_col: Some("content_group".into()),
            ..LabelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(l.len(), 1440);
    assert_eq!(l.n_classes(), 24);
    let groups: std::collections::BTreeSet<&String> = l.groups.iter().collect();
    assert_eq!(groups.len(), 61);
}

#[test]
fn phac2_electrodes_flattened_or_rejected() {
    let path = data("phac2-hold-biotac/electrodes_u16.npy");
    let labels = data("phac2-hold-biotac/labels.csv");
    let o = NpyOptions {
        channels_first: true,
        ..NpyOptions::new(NpyKind::Sequences)
    };
    let e = read_npy_dataset(&path, &labels, &o).unwrap_err();
    assert!(e.to_string().contains("flatten_channel_axes"), "{e}");
    let o = NpyOptions {
        flatten_channel_axes: true,
        ..o
    };
    let d = read_npy_dataset(&path, &labels, &o)
        .unwrap()
        .into_sequences()
        .unwrap();
    assert_eq!(d.n_samples(), 60);
    assert!(d.sequences.iter().all(|s| s.dim() == (1000, 38)));
    assert_eq!(d.channel_names[0], "c0_0");
    assert_eq!(d.channel_names[37], "c1_18");
    assert_eq!(d.labels.class_counts(), vec![10; 6]);
    // seq[i][[t, finger * 19 + electrode]] = array[i, finger, electrode, t]
    assert_eq!(d.sequences[7][[999, 37]], 3484.0);
    assert_eq!(d.sequences[0][[0, 0]], 3341.0);
    assert_eq!(d.sequences[59][[500, 19 + 5]], 3448.0);
}

#[test]
fn biotac_gz_header_only() {
    // 33 MB compressed: only the header is decompressed.
    let info = read_npy_info(data("biotac-slide-20-50/bio_i16.npy.gz")).unwrap();
    assert_eq!(info.shape, [789_957, 44]);
    assert_eq!(info.dtype, "<i2");
}

#[test]
fn icub_203_grasps_of_10_classes() {
    let s = read_icub_dir(data("icub-grasp/iCubGraspDataset"), &IcubOptions::default()).unwrap();
    assert_eq!(s.n_samples(), 203);
    assert_eq!(s.channel_names.len(), 69);
    let counts: BTreeMap<&str, usize> = s
        .labels
        .class_names
        .iter()
        .map(String::as_str)
        .zip(s.labels.class_counts())
        .collect();
    let expected: BTreeMap<&str, usize> = [
        ("blue_bear", 20),
        ("book", 20),
        ("empty_coke", 21),
        ("empty_vitamin_water", 20),
        ("full_vitamin_water", 20),
        ("lotion", 20),
        ("med_coke", 20),
        ("med_vitamin_water", 20),
        ("monkey_toy", 20),
        ("none", 22),
    ]
    .into_iter()
    .collect();
    assert_eq!(counts, expected);
    let lengths: Vec<usize> = s.sequences.iter().map(|q| q.nrows()).collect();
    assert_eq!(lengths.iter().min(), Some(&4));
    assert_eq!(lengths.iter().max(), Some(&22)); // 24 only in full_coke
    // Raw taxel readings are capacitive values 142..=255 (README).
    let taxels = s.sequences.iter().flat_map(|q| {
        q.indexed_iter()
            .filter(|((_, c), _)| *c >= 9)
            .map(|(_, &v)| v)
    });
    let (lo, hi) = taxels.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    assert_eq!((lo, hi), (142.0, 255.0));
    // monkey_toy_17.txt, time slice 2: encoder 3 is 42.7057 (line 9, 4th value), index
    // finger taxel 5 is 235.0 (line 12, 6th value), middle finger taxel 5 is 242.0 (line 13).
    let m = s
        .labels
        .groups
        .iter()
        .position(|g| g == "monkey_toy_17")
        .unwrap();
    assert_eq!(s.sequences[m].nrows(), 15);
    assert_eq!(s.sequences[m][[1, 3]], 42.7057);
    assert_eq!(s.sequences[m][[1, 9 + 12 + 5]], 235.0);
    assert_eq!(s.sequences[m][[1, 9 + 24 + 5]], 242.0);

    // Final frame: book_1.txt (sample 20, after blue_bear's 20) ends with encoder 0 = 20.591,
    // thumb taxel 0 = 242.0, little finger taxel 11 = 245.0.
    let t = final_frame_tabular(&s).unwrap();
    assert_eq!(t.x.dim(), (203, 69));
    assert_eq!(t.labels.groups[20], "book_1");
    assert_eq!(t.x[[20, 0]], 20.591);
    assert_eq!(t.x[[20, 9]], 242.0);
    assert_eq!(t.x[[20, 68]], 245.0);

    let all = read_icub_dir(
        data("icub-grasp"),
        &IcubOptions {
            include_full_coke: true,
            include_finger_max: true,
        },
    )
    .unwrap();
    assert_eq!(all.n_samples(), 230);
    assert_eq!(all.labels.n_classes(), 11);
    assert_eq!(all.channel_names.len(), 74);
}

#[test]
fn icub_final_frame_csv_and_json_round_trips() {
    let s = read_icub_dir(data("icub-grasp"), &IcubOptions::default()).unwrap();
    let t = final_frame_tabular(&s).unwrap();
    let dir = tempfile::tempdir().unwrap();

    let csv = dir.path().join("icub.csv");
    write_csv_table(&csv, &t, &ExportOptions::default(), false).unwrap();
    let back = read_csv_table(&csv, &CsvOptions::with_label("label").group("group")).unwrap();
    assert_eq!(back, t);

    let peers = dir.path().join("icub-peers.csv");
    write_csv_table(&peers, &t, &ExportOptions::for_peers(), false).unwrap();
    let back = read_csv_table(&peers, &CsvOptions::with_label("label")).unwrap();
    assert_eq!(back.x, t.x);
    assert_eq!(back.labels.y, t.labels.y);
    assert_eq!(
        back.labels.groups[0], "0",
        "no group column: every row its own group"
    );

    let json = dir.path().join("icub.json.gz");
    write_dataset(&json, &s, false).unwrap();
    assert_eq!(read_dataset(&json).unwrap(), Dataset::Sequences(s));
}
