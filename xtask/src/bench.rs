//! `cargo xtask bench`: the core's benchmarks, natively (criterion) and in
//! wasm under Node. Each ends with a markdown table of medians beside the
//! targets; docs/BENCHMARKS.md records them. Nothing here fails on a timing.

use std::path::Path;
use std::process::Command;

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
        .current_dir(root))
}
