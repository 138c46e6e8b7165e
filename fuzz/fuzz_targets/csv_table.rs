//! CSV tables (`read_csv_table`) and labels CSVs (`read_labels_csv`). A table that reads
//! writes back (`write_csv_table`) and reads back equal.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::{
    CsvOptions, ExportOptions, LabelOptions, read_csv_table, read_labels_csv, write_csv_table,
};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("in.csv", data);
    let _ = read_labels_csv(
        &p,
        &LabelOptions {
            group_col: Some("group".into()),
            ..LabelOptions::default()
        },
    );
    let opts = CsvOptions::default().group("group");
    let opts = match read_csv_table(&p, &opts) {
        Ok(_) => opts,
        Err(_) => CsvOptions::default(),
    };
    if let Ok(t) = read_csv_table(&p, &opts) {
        let out = tactile_fuzz::temp_path("out.csv");
        let export = ExportOptions {
            target_col: None,
            ..ExportOptions::default()
        };
        // a feature named like the label or group column cannot be written: a typed error
        if write_csv_table(&out, &t, &export, true).is_ok() {
            let back = read_csv_table(&out, &CsvOptions::default().group("group"))
                .expect("a written table reads back");
            assert_eq!(back.x, t.x, "features round trip");
            assert_eq!(back.feature_names, t.feature_names);
            assert_eq!(back.labels.class_names, t.labels.class_names);
            assert_eq!(back.labels.y, t.labels.y);
            if opts.group_col.is_some() {
                assert_eq!(back.labels.groups, t.labels.groups);
            }
        }
    }
});
