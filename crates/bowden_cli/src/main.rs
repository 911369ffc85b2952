//! `bowden`: runs Bowden Lab scenarios natively, with the same numbers as the page.
//!
//! Bad input exits with code 2 and one line that says what is wrong.
//!
//! `bowden rig --pty` serves the virtual rig on a pseudo-terminal and
//! `bowden drive` runs the rig session over a serial port; see
//! [`serve_rig`] and [`drive`] for their output and exit codes.

// No unwrap on anything a user can send; tests may.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

mod calibrate;
mod drive;
#[cfg(unix)]
mod pty;
mod report;
mod rig_args;
#[cfg(unix)]
mod rig_log;
mod serial_link;
mod serve_rig;
mod signals;

use std::io::Write;
use std::process::ExitCode;

use bowden_core::figures::{figure, FIGURES};
use bowden_core::{budget, export, link, run, table1, Metrics, Scenario};
use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "bowden",
    version,
    about = "Bowden Lab: simulate the Bowden-cable actuator of the paper, with the page's numbers bit for bit"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The scenario options shared by the commands.
#[derive(clap::Args)]
struct ScenarioArgs {
    /// An experiment link: a whole URL or just its fragment (`v=2&phi_deg=90`).
    #[arg(long, value_name = "LINK")]
    link: Option<String>,
    /// Set a parameter, `key=value`, with the link's keys (repeatable; applied after --link).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scenario: metrics, gain check and digest (json) or every sample (csv).
    Run {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Output format.
        #[arg(long, value_enum, default_value_t = RunFormat::Json)]
        format: RunFormat,
    },
    /// Table I: 4 bending angles × 3 controllers beside the paper's numbers.
    Table1 {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Output format.
        #[arg(long, value_enum, default_value_t = TableFormat::Md)]
        format: TableFormat,
    },
    /// Fit the plant's unknown parameters (friction, cable, encoder noise) to the paper's numbers.
    ///
    /// Prints the fitted set and, for every number of the paper it uses, the
    /// paper's value, the simulated one and the residual: training, held out
    /// and infeasible apart, then Table I's trends at the fitted set.
    Calibrate {
        #[command(flatten)]
        scenario: ScenarioArgs,
        #[command(flatten)]
        fit: calibrate::FitArgs,
        /// Output format.
        #[arg(long, value_enum, default_value_t = TableFormat::Md)]
        format: TableFormat,
    },
    /// The data of one of the paper's figures.
    Figure {
        /// Which figure.
        #[arg(value_parser = clap::builder::PossibleValuesParser::new(FIGURES))]
        name: String,
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Output format.
        #[arg(long, value_enum, default_value_t = FigureFormat::Csv)]
        format: FigureFormat,
    },
    /// Write docs/REPRODUCTION.md: Table I, Figs. 6 and 11 and the trends, regenerated.
    Reproduce,
    /// Serve the virtual rig (emulated adapter and LK motor on the scenario's plant) on a pty until Ctrl-C.
    ///
    /// Prints the tty path alone on the first line; logs `bowden rig: <t> s: motor on|off`
    /// and `adapter open|closed` to stderr. Unix only.
    Rig(serve_rig::RigArgs),
    /// Run the experiment on a rig over a serial port (a real adapter or `bowden rig --pty`).
    ///
    /// Exits 0 when the experiment finished, 1 on a safety stop, 2 on bad input,
    /// 130 on Ctrl-C (after sending motor off).
    Drive(drive::DriveArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum RunFormat {
    Json,
    Csv,
}

#[derive(Clone, Copy, ValueEnum)]
enum TableFormat {
    Md,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum FigureFormat {
    Csv,
    Json,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let output = match cli.command {
        Command::Rig(args) => return exit_code(serve_rig::serve(&args)),
        Command::Drive(args) => return exit_code(drive::drive(&args)),
        Command::Run { scenario, format } => scenario
            .build_for(budget::Command::Run)
            .map(|s| run_output(&s, format)),
        Command::Table1 { scenario, format } => {
            scenario.build_for(budget::Command::Table1).map(|s| {
                let t = table1::table1(&s);
                match format {
                    TableFormat::Md => report::table1_report(&t),
                    TableFormat::Json => json(&t),
                }
            })
        }
        Command::Calibrate {
            scenario,
            fit,
            format,
        } => scenario.build().and_then(|s| {
            let options = fit.options()?;
            budget::check(budget::Command::Calibrate(&options), &s).map_err(|e| e.to_string())?;
            let c = calibrate::run(&s, &options)?;
            Ok(match format {
                TableFormat::Md => calibrate::markdown(&c),
                TableFormat::Json => json(&calibrate::json(&c)),
            })
        }),
        Command::Figure {
            name,
            scenario,
            format,
        } => scenario
            .build_for(budget::Command::Figure(&name))
            .and_then(|s| {
                let fig = figure(&name, &s).ok_or_else(|| format!("unknown figure `{name}`"))?;
                Ok(match format {
                    FigureFormat::Csv => fig.to_csv(),
                    FigureFormat::Json => json(&fig),
                })
            }),
        Command::Reproduce => Ok(report::reproduction()),
    };
    match output {
        Ok(text) => write_stdout(&text),
        Err(message) => {
            eprintln!("bowden: {message}");
            ExitCode::from(2)
        }
    }
}

impl ScenarioArgs {
    /// The scenario, refused if `command` on it is over its budget.
    fn build_for(&self, command: budget::Command<'_>) -> Result<Scenario, String> {
        let s = self.build()?;
        budget::check(command, &s).map_err(|e| e.to_string())?;
        Ok(s)
    }

    fn build(&self) -> Result<Scenario, String> {
        let mut scenario = match &self.link {
            Some(l) => link::decode(l).map_err(|e| format!("--link: {e}"))?,
            None => Scenario::default(),
        };
        for pair in &self.sets {
            let Some((key, value)) = pair.split_once('=') else {
                return Err(format!("--set `{pair}`: expected KEY=VALUE"));
            };
            scenario
                .set(key, value)
                .map_err(|e| format!("--set: {e}"))?;
        }
        Ok(scenario)
    }
}

/// The code of a command that ran, or 2 with one line for bad input.
fn exit_code(result: Result<ExitCode, String>) -> ExitCode {
    result.unwrap_or_else(|message| {
        eprintln!("bowden: {message}");
        ExitCode::from(2)
    })
}

fn run_output(scenario: &Scenario, format: RunFormat) -> String {
    let trajectory = run(scenario);
    match format {
        RunFormat::Csv => export::csv_of_run(scenario, &trajectory),
        RunFormat::Json => {
            let metrics = Metrics::of(&trajectory, scenario);
            export::Summary::of(scenario, &trajectory, &metrics).to_json()
        }
    }
}

fn json<T: serde::Serialize>(value: &T) -> String {
    // Our values serialise without error; NaN becomes null.
    let mut s = serde_json::to_string_pretty(value).unwrap_or_default();
    s.push('\n');
    s
}

fn write_stdout(text: &str) -> ExitCode {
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
