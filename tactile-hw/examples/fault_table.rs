//! Print the fault × device table (Markdown) and the health check's scores.
//!
//! ```text
//! cargo run -p tactile-hw --release --example fault_table -- [SEED]
//! ```

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seed: u64 = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|e| format!("SEED must be an integer: {e}"))?,
        None => 1,
    };
    let table = tactile_hw::fault::report::fault_table(seed)?;
    print!("{}", table.to_markdown());
    Ok(())
}
