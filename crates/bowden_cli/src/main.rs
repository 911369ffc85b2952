//! `bowden`: runs Bowden Lab scenarios natively, with the same numbers as the page.
//!
//! Bad input exits with code 2 and one line that says what is wrong.

use std::io::Write;
use std::process::ExitCode;

use bowden_core::{export, run, Metrics, Scenario};
use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "bowden",
    version,
    about = "Bowden Lab: simulate the Bowden-cable actuator of the paper"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scenario and print its metrics and digest (json) or its samples (csv).
    Run {
        /// Set a parameter, `key=value`, with the page's keys (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Json)]
        format: Format,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Json,
    Csv,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run { sets, format } => match scenario_from(&sets) {
            Ok(scenario) => print_run(&scenario, format),
            Err(message) => {
                eprintln!("bowden: {message}");
                ExitCode::from(2)
            }
        },
    }
}

fn scenario_from(sets: &[String]) -> Result<Scenario, String> {
    let mut scenario = Scenario::default();
    for pair in sets {
        let Some((key, value)) = pair.split_once('=') else {
            return Err(format!("--set `{pair}`: expected KEY=VALUE"));
        };
        scenario.set(key, value).map_err(|e| e.to_string())?;
    }
    Ok(scenario)
}

fn print_run(scenario: &Scenario, format: Format) -> ExitCode {
    let trajectory = run(scenario);
    let text = match format {
        Format::Csv => export::csv(&trajectory),
        Format::Json => {
            let metrics = Metrics::of_step(&trajectory);
            let value = serde_json::json!({
                "digest": trajectory.digest_hex(),
                "samples": trajectory.len(),
                "metrics": metrics,
            });
            // Serialising a `Value` cannot fail.
            let mut s = serde_json::to_string_pretty(&value).unwrap_or_default();
            s.push('\n');
            s
        }
    };
    // A closed pipe (`bowden run | head`) is not an error worth a panic.
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bowden: cannot write output: {e}");
            ExitCode::FAILURE
        }
    }
}
