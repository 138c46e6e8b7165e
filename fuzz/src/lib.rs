//! Helpers shared by the fuzz targets: the parsers that take a path get the input written
//! to a file in one temporary directory per process (overwritten for every input).

use std::cell::RefCell;
use std::path::PathBuf;

thread_local! {
    static DIR: RefCell<Option<tempfile::TempDir>> = const { RefCell::new(None) };
}

/// The path of `name` in this process's temporary directory.
pub fn temp_path(name: &str) -> PathBuf {
    DIR.with(|d| {
        let mut d = d.borrow_mut();
        let dir = d.get_or_insert_with(|| tempfile::tempdir().expect("a temporary directory"));
        dir.path().join(name)
    })
}

/// Write `data` to `name` in the temporary directory and return its path.
pub fn input_file(name: &str, data: &[u8]) -> PathBuf {
    let p = temp_path(name);
    std::fs::write(&p, data).expect("the temporary file is writable");
    p
}
