//! `cargo xtask bench`: the core's benchmarks, natively (criterion) and in
//! wasm under Node, and the calibration as a whole process. Each ends with a
//! markdown table of medians beside the targets; docs/BENCHMARKS.md records
//! them. Nothing here fails on a timing.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::proc::{run, Result};
use crate::site;

/// Runs the criterion bench of `bowden_core`, builds the site, and times its
/// wasm under Node.
pub fn run_all(root: &Path) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    run(Command::new(cargo)
        .args(["bench", "-p", "bowden_core", "--bench", "closed_loop"])
        .current_dir(root))?;
    let dir = site::build(root, &site::default_dir(root))?;
    run(Command::new("node")
        .arg(root.join("tests/bench/wasm_bench.mjs"))
        .env("BOWDEN_PKG", dir.join("pkg"))
        .current_dir(root))?;
    calibration(root)
}

/// The calibration of docs/REPRODUCTION.md, timed as a whole release
/// process three times (target: ≤ 60 s natively).
fn calibration(root: &Path) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    run(Command::new(cargo)
        .args(["build", "--release", "-p", "bowden_cli"])
        .current_dir(root))?;
    let bowden = root.join("target/release/bowden");
    let mut secs = Vec::new();
    for _ in 0..3 {
        let start = Instant::now();
        let status = Command::new(&bowden)
            .args([
                "calibrate",
                "--trend-rows",
                "--link",
                "v=1&phi_ref_src=true&pid_units=lk&ad_lambda=55&obs_input=law&load_comp=none",
                "--format",
                "json",
            ])
            .stdout(Stdio::null())
            .status()
            .map_err(|e| format!("cannot start bowden calibrate: {e}"))?;
        if !status.success() {
            return Err(format!("bowden calibrate failed ({status})"));
        }
        secs.push(start.elapsed().as_secs_f64());
    }
    secs.sort_by(f64::total_cmp);
    println!("\n| benchmark | min | median | max | target: met |\n|---|---:|---:|---:|---|");
    println!(
        "| `bowden calibrate` (REPRODUCTION.md's command), wall s | {:.1} | {:.1} | {:.1} | ≤ 60 s: {} |",
        secs[0],
        secs[1],
        secs[2],
        if secs[1] <= 60.0 { "yes" } else { "no" }
    );
    Ok(())
}
