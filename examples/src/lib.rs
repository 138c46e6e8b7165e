//! One runnable example per paper lives in `examples/` of this crate; run one with
//! `cargo run --release -p tactile-examples --example <name>`. This library is empty on
//! purpose: the examples use only the public API of the `tactile-*` crates.
