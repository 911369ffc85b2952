//! `cargo xtask`: the project's build, serve and test commands.
//!
//! - `cargo xtask serve [--port N]`: build the site and serve it on 127.0.0.1.
//! - `cargo xtask dist [--out DIR]`: write the site as a static folder.
//! - `cargo xtask size`: build the site and print its download sizes.
//! - `cargo xtask test`: every test layer, ending with `N passed, N failed`.
//! - `cargo xtask bench`: the core's benchmarks, natively and in wasm under Node.
//!
//! Each command first installs what it needs and lacks (see [`install`]).

// No unwrap on anything a user can send; tests may.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

mod bench;
mod docs;
mod install;
mod offline;
mod proc;
mod serve;
mod site;
mod test;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "cargo xtask", about = "Build, serve and test Bowden Lab")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the site (release wasm) and serve it at http://127.0.0.1:PORT/.
    Serve {
        /// The TCP port on 127.0.0.1.
        #[arg(long, default_value_t = 8000)]
        port: u16,
    },
    /// Write the site as a static folder for any web host.
    Dist {
        /// Where to write it (default: target/site).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Build the site and print the size of what a browser downloads, raw and gzip.
    Size,
    /// Run every test layer: fmt, clippy (native and wasm32), cargo test,
    /// wasm tests under Node, JS unit tests, browser end-to-end tests.
    Test,
    /// Benchmark the core: criterion natively, then the wasm build under Node.
    Bench,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = project_root();
    let result = match cli.command {
        Command::Serve { port } => site::build(&root, &site::default_dir(&root))
            .and_then(|dir| serve::serve_forever(&root, &dir, port)),
        Command::Dist { out } => {
            let dir = out.unwrap_or_else(|| site::default_dir(&root));
            site::build(&root, &dir).map(|dir| println!("site written to {}", dir.display()))
        }
        Command::Size => {
            site::build(&root, &site::default_dir(&root)).and_then(|dir| site::report_sizes(&dir))
        }
        Command::Test => return test::run_all(&root),
        Command::Bench => bench::run_all(&root),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root: the parent of this crate's folder.
fn project_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}
