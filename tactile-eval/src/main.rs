//! The `tactile` command-line tool.
fn main() {}
