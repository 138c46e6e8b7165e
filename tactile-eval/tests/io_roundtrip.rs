//! Property tests: whatever we write, we read back bit for bit (CSV tables, dataset JSON,
//! recordings JSON Lines), plain and gzip.

use ndarray::Array2;
use proptest::prelude::*;
use tactile_core::strategies::{frame, tabular_dataset};
use tactile_core::{Action, ObjectId, Recording, SequenceDataset, TabularDataset};
use tactile_eval::io::{
    ClassOrder, CsvOptions, Dataset, ExportOptions, read_csv_table, read_dataset, read_recordings,
    write_csv_table, write_dataset, write_recordings,
};

/// Finite doubles of every magnitude, plus the awkward ones.
fn awkward_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<u64>()
            .prop_map(f64::from_bits)
            .prop_filter("finite", |v| v.is_finite()),
        -1e3..1e3f64,
        Just(-0.0),
        Just(5e-324),
        Just(0.1 + 0.2),
        Just(f64::MAX),
    ]
}

/// A dataset of `tabular_dataset`'s shape with awkward values in place of its features.
fn dataset() -> impl Strategy<Value = TabularDataset> {
    tabular_dataset(1..30, 4, 12, 5).prop_flat_map(|d| {
        let n = d.n_samples() * d.n_features();
        proptest::collection::vec(awkward_f64(), n).prop_map(move |v| {
            let mut d = d.clone();
            d.x = Array2::from_shape_vec(d.x.dim(), v).unwrap();
            d
        })
    })
}

fn bits<'a>(v: impl IntoIterator<Item = &'a f64>) -> Vec<u64> {
    v.into_iter().map(|x| x.to_bits()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn csv_export_import_is_exact(d in dataset(), gz in any::<bool>()) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(if gz { "t.csv.gz" } else { "t.csv" });
        write_csv_table(&path, &d, &ExportOptions::default(), false).unwrap();
        let o = CsvOptions {
            group_col: Some("group".into()),
            class_order: ClassOrder::Given(d.labels.class_names.clone()),
            ..CsvOptions::default()
        };
        let back = read_csv_table(&path, &o).unwrap();
        prop_assert_eq!(bits(&back.x), bits(&d.x));
        prop_assert_eq!(&back, &d);
    }

    #[test]
    fn dataset_json_is_exact(d in dataset(), gz in any::<bool>()) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(if gz { "d.json.gz" } else { "d.json" });
        write_dataset(&path, &d, false).unwrap();
        let back = read_dataset(&path).unwrap().into_tabular().unwrap();
        prop_assert_eq!(bits(&back.x), bits(&d.x));
        prop_assert_eq!(&back, &d);

        // The same numbers as sequences (one row each).
        let s = SequenceDataset::new(
            d.x.rows().into_iter().map(|r| r.to_owned().insert_axis(ndarray::Axis(0))).collect(),
            d.feature_names.clone(),
            d.labels.clone(),
        ).unwrap();
        let p2 = dir.path().join("s.json");
        write_dataset(&p2, &s, false).unwrap();
        prop_assert_eq!(read_dataset(&p2).unwrap(), Dataset::Sequences(s));
    }

    #[test]
    fn recordings_are_exact(
        frames in proptest::collection::vec(frame(6, 1e4), 1..8),
        speed in awkward_f64(),
        config in proptest::collection::vec(awkward_f64(), 0..4),
        gz in any::<bool>(),
    ) {
        let mut frames = frames;
        frames.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let rec = Recording {
            device: "sim".into(),
            object: Some(ObjectId { class: "foam".into(), instance: "foam_2".into() }),
            action: Action { primitive: "squeeze".into(), configuration: config, speed },
            trial: 3,
            frames,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(if gz { "r.jsonl.gz" } else { "r.jsonl" });
        write_recordings(&path, &[rec.clone(), rec.clone()], false).unwrap();
        let back = read_recordings(&path).unwrap();
        prop_assert_eq!(back.len(), 2);
        prop_assert_eq!(back[1].action.speed.to_bits(), rec.action.speed.to_bits());
        prop_assert_eq!(bits(&back[1].action.configuration), bits(&rec.action.configuration));
        for (a, b) in rec.frames.iter().zip(&back[1].frames) {
            prop_assert_eq!(a.time_s.to_bits(), b.time_s.to_bits());
            prop_assert_eq!(bits(&a.tactile_values()), bits(&b.tactile_values()));
        }
        prop_assert_eq!(&back[0], &rec);
    }
}
