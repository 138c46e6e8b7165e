//! Print the fault × device table (Markdown) and the health check's scores.
//!
//! ```text
//! cargo run -p tactile-hw --release --example fault_table -- [SEED]
//! cargo run -p tactile-hw --release --example fault_table -- --health
//! ```
//!
//! `--health` scores [`tactile_hw::health::SensorHealth`]: thresholds tuned on the
//! development seeds 0–7, precision and recall reported on the test seeds 100–119 (and,
//! for comparison, on the development seeds).

use tactile_hw::fault::report;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = std::env::args().nth(1);
    if arg.as_deref() == Some("--health") {
        let dev: Vec<u64> = (0..8).collect();
        let test: Vec<u64> = (100..120).collect();
        let dev_runs = report::health_runs(&dev)?;
        let tuned = report::tune(&dev_runs);
        let test_runs = report::health_runs(&test)?;
        println!(
            "{}",
            report::health_markdown(
                &test_runs,
                &tuned,
                "test seeds 100–119 (thresholds tuned on development seeds 0–7)"
            )
        );
        println!(
            "{}",
            report::health_markdown(
                &dev_runs,
                &tuned,
                "development seeds 0–7 (where the thresholds were tuned)"
            )
        );
        return Ok(());
    }
    let seed: u64 = match arg {
        Some(s) => s
            .parse()
            .map_err(|e| format!("SEED must be an integer: {e}"))?,
        None => 1,
    };
    let table = report::fault_table(seed)?;
    print!("{}", table.to_markdown());
    Ok(())
}
