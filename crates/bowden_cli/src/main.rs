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
mod tune;
mod usb_link;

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
    /// Identify the plant's friction and inertia from recorded runs (CSV of `bowden run` or of the rig).
    ///
    /// Each FILE may carry what is known of its run after `#` as a link
    /// (`run90.csv#v=2&exp=ident&dur_s=17&phi_deg=90`); without one, the link
    /// the file's first line names (`bowden run --format csv` writes it) is
    /// used. What is neither given nor fitted takes the defaults. Recordings at two or more bends
    /// separate μ from F0 and b0 from b1 (docs/IDENTIFY.md).
    Identify {
        /// Recordings, each `FILE.csv` or `FILE.csv#LINK`.
        #[arg(required = true, value_name = "FILE[#LINK]")]
        files: Vec<String>,
        /// The parameters to fit, comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = bowden_core::ident::DEFAULT_FIT.map(String::from))]
        fit: Vec<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = TableFormat::Md)]
        format: TableFormat,
    },
    /// Tune the twisting controller's λ1, λ2, α and observer gains k1–k4 over a range of bends.
    ///
    /// The tuned gains pass the gain check ((14), (16), (19)) with λ0 from the
    /// largest disturbance over the φ × μ grid, and are no worse than the
    /// link's own gains (by default the paper's) at any grid point: checked
    /// on noise seeds the search never saw. Deterministic for a --seed
    /// (docs/TUNE.md). Exits 1 if no candidate beat the link's gains.
    Tune {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// The bending angles: LO:HI:N, N points from LO to HI (deg), or LO:HI.
        #[arg(long, value_name = "LO:HI:N", default_value = "0:360:4")]
        phi: String,
        /// The friction coefficients, LO:HI or LO:HI:N (default: the link's μ alone).
        #[arg(long, value_name = "LO:HI[:N]")]
        mu: Option<String>,
        /// What each point scores, relative to the link's gains: itae or itae+joule.
        #[arg(long, value_name = "OBJECTIVE", default_value = "itae")]
        objective: String,
        /// How the points' scores make one: worst or mean.
        #[arg(long, value_name = "worst|mean", default_value = "worst")]
        over: String,
        /// The optimiser's seed (and of the noise seeds it trains and checks on).
        #[arg(
            long,
            value_name = "N",
            default_value = "1",
            allow_hyphen_values = true
        )]
        seed: String,
        /// The units of the tuned gains: rad, or deg (the paper's convention).
        #[arg(long, value_name = "rad|deg", default_value = "rad")]
        units: String,
        /// Generations of the evolution strategy after its random starts.
        #[arg(long, value_name = "N", default_value_t = 24)]
        generations: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = TableFormat::Md)]
        format: TableFormat,
    },
    /// A guided lesson, each step with its link and its numbers (what the page's Lessons panel shows).
    ///
    /// Without a lesson, lists them. The page opens a step as `#lesson=<id>&step=<n>`.
    Lesson {
        /// Which lesson (omit to list them).
        id: Option<String>,
        /// Only this step (from 1); all of them by default.
        #[arg(long)]
        step: Option<usize>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = TableFormat::Md)]
        format: TableFormat,
    },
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
        Command::Lesson { id, step, format } => lesson_text(id.as_deref(), step, format),
        Command::Identify { files, fit, format } => identify_text(&files, &fit, format),
        Command::Tune {
            scenario,
            phi,
            mu,
            objective,
            over,
            seed,
            units,
            generations,
            format,
        } => {
            let args = bowden_core::tune::TuneText {
                phi: &phi,
                mu: mu.as_deref(),
                objective: &objective,
                over: &over,
                seed: &seed,
                units: &units,
                generations,
            };
            return match scenario
                .build()
                .map_err(|m| (m, 2))
                .and_then(|s| tune::run(&s, &args))
            {
                Ok(r) => {
                    let code = write_stdout(&match format {
                        TableFormat::Json => json(&bowden_core::tune::to_json(&r)),
                        TableFormat::Md => tune::markdown(&r),
                    });
                    // Printed, but not what was asked for: say so, exit 1.
                    match tune::held_out_failure(&r) {
                        Some(message) => {
                            eprintln!("bowden: {message}");
                            ExitCode::FAILURE
                        }
                        None => code,
                    }
                }
                Err((message, code)) => {
                    eprintln!("bowden: {message}");
                    ExitCode::from(code)
                }
            };
        }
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

/// `bowden lesson`: the list of lessons, or one lesson's steps rendered.
fn lesson_text(
    id: Option<&str>,
    step: Option<usize>,
    format: TableFormat,
) -> Result<String, String> {
    use bowden_core::lessons::{lesson, render_step, LessonError, LESSONS};
    let Some(id) = id else {
        let mut out = String::new();
        for l in LESSONS {
            out.push_str(&format!(
                "{}\t{} ({} steps): {}\n",
                l.id,
                l.title,
                l.steps.len(),
                l.summary
            ));
        }
        return Ok(out);
    };
    let l = lesson(id).ok_or_else(|| LessonError::UnknownLesson(id.into()).to_string())?;
    let steps: Vec<usize> = match step {
        Some(n) => vec![n],
        None => (1..=l.steps.len()).collect(),
    };
    let rendered = steps
        .into_iter()
        .map(|n| render_step(id, n).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(match format {
        TableFormat::Json => json(&rendered),
        TableFormat::Md => {
            let mut out = format!("# {}\n\n{}\n", l.title, l.summary);
            for r in &rendered {
                out.push_str(&format!(
                    "\n## Step {} of {}: {}\n\n",
                    r.step, r.steps, r.title
                ));
                out.push_str(&format!("Link: `#{}`", r.link));
                if !r.change.is_empty() {
                    out.push_str(&format!(" (changes {})", r.change));
                }
                out.push_str(&format!("\n\n{}\n", r.notice));
            }
            if let Some(last) = rendered.last() {
                out.push_str(&format!("\n## Question\n\n{}\n", last.question));
            }
            out
        }
    })
}

/// `bowden identify`: reads each `FILE[#LINK]`, fits, and prints the values
/// with their intervals, the re-simulation's RMS and the link.
fn identify_text(files: &[String], fit: &[String], format: TableFormat) -> Result<String, String> {
    use bowden_core::ident::{identify, parse_csv, scenario_of};
    let mut runs = Vec::with_capacity(files.len());
    for arg in files {
        let (path, given) = match arg.split_once('#') {
            Some((path, link)) => (path, Some(link)),
            None => (arg.as_str(), None),
        };
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        // Without a `#link`, the one the file's first line names, else the defaults.
        let link = given.unwrap_or_else(|| bowden_core::ident::recorded_link(&text));
        let data = parse_csv(path, &text).map_err(|e| e.to_string())?;
        let scenario = scenario_of(path, link)?;
        runs.push((path, data, scenario));
    }
    let keys: Vec<&str> = fit
        .iter()
        .map(|k| k.trim())
        .filter(|k| !k.is_empty())
        .collect();
    let id = identify(&runs, &keys).map_err(|e| e.to_string())?;
    Ok(match format {
        TableFormat::Json => json(&bowden_core::ident::to_json(&id)),
        TableFormat::Md => {
            let mut out =
                String::from("| parameter | identified | 95 % interval |\n|---|---:|---|\n");
            for ((k, v), (_, [lo, hi])) in id.params.iter().zip(&id.ci95) {
                let note = if id.unidentified.contains(k) {
                    " (not identified by these recordings)"
                } else {
                    ""
                };
                out.push_str(&format!("| `{k}` | {v:.6} | {lo:.6} – {hi:.6}{note} |\n"));
            }
            out.push_str(&format!(
                "\nEquation residual {:.4} N·m RMS over {} samples in motion; the re-simulation differs from the recordings by {:.3}° RMS.\n\nRe-simulate: `bowden run --link '{}'`\n",
                id.equation_rms_nm, id.rows, id.residual_rms_deg, id.link
            ));
            out
        }
    })
}
