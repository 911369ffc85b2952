//! Benchmarks of the closed loop and of Table I, natively.
//!
//! `cargo bench -p bowden_core --bench closed_loop` (or `cargo xtask bench`,
//! which also times the wasm build under Node). The figures and the targets
//! they are held against are in `docs/BENCHMARKS.md`. These are measurements,
//! never tests: nothing here asserts a timing.
//!
//! - `closed_loop/*`: one whole run of the default scenario (a 3 s, 60° step:
//!   600 control periods of 50 plant sub-steps), for each plant model. The
//!   throughput is in plant sub-steps, so criterion's `thrpt` reads as
//!   sub-steps per second. The real-time factor is 3 s over the time.
//! - `plant/two_mass_replay`: the two-mass plant alone, driven by the torques
//!   the default run recorded, period by period. It integrates exactly the
//!   sub-steps of `closed_loop/two_mass`, without encoder, observer,
//!   controller or recording, so the difference between the two is what the
//!   loop around the plant costs.
//! - `table1/*`: `table1::table1` on the default scenario (12 step runs, their
//!   metrics and digests, then the trends, which run two 1 Hz sine runs), and
//!   the 12 step cells alone.
//! - `latency/*`: chains of 1,000 calls, each waiting for the last as each
//!   plant sub-step waits for the one before: `libm::sin` near 60° (the
//!   load torque), `libm::exp(−x²)` near x = 1 (the Stribeck curve near
//!   rest), a division, and a multiply-add, which each of the others also
//!   carries. They bound how fast the sub-step's recurrence can go.
//!
//! After criterion's own report, the bench prints markdown tables of the
//! medians it has just written, with the real-time factor and the time per
//! plant sub-step, beside the targets.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use bowden_core::figures::PAPER_PHIS_DEG;
use bowden_core::plant::{Plant, PlantParams, TwoMass};
use bowden_core::sim::Steps;
use bowden_core::table1::{self, CONTROLLERS};
use bowden_core::{run, Metrics, ModelKind, Scenario};
use criterion::{criterion_group, Criterion, SamplingMode, Throughput};

/// The default scenario with `model` as the plant.
fn with_model(model: ModelKind) -> Scenario {
    Scenario {
        model,
        ..Scenario::default()
    }
}

/// The plant sub-steps of one run of `scenario`.
fn substeps(scenario: &Scenario) -> u64 {
    let steps = Steps::of(scenario);
    (steps.periods * steps.substeps) as u64
}

fn closed_loop(c: &mut Criterion) {
    let mut group = c.benchmark_group("closed_loop");
    for (name, model) in [
        ("two_mass", ModelKind::TwoMass),
        ("rigid", ModelKind::Rigid),
        ("double_integrator", ModelKind::DoubleIntegrator),
    ] {
        let scenario = with_model(model);
        group.throughput(Throughput::Elements(substeps(&scenario)));
        group.bench_function(name, |b| b.iter(|| run(black_box(&scenario))));
    }
    group.finish();
}

fn plant(c: &mut Criterion) {
    // Without sample-time jitter, so that every period has the fixed
    // sub-step the replay integrates with.
    let scenario = Scenario {
        jitter_ms: 0.0,
        ..Scenario::default()
    };
    let steps = Steps::of(&scenario);
    let params = PlantParams::from_scenario(&scenario);
    // The torque held over period k is the one recorded in row k.
    let recorded = run(&scenario);
    let torques = &recorded.tau_nm[..steps.periods];
    let replay = |params: PlantParams| {
        let mut plant = TwoMass::new(params);
        for &tau in torques {
            for _ in 0..steps.substeps {
                plant.step(tau, steps.dt_secs);
            }
        }
        plant.angle_rad()
    };
    // Not a timing: the replay must integrate the very run it stands for.
    assert_eq!(replay(params), recorded.theta_s_rad[steps.periods]);
    let mut group = c.benchmark_group("plant");
    group.throughput(Throughput::Elements(substeps(&scenario)));
    group.bench_function("two_mass_replay", |b| b.iter(|| replay(black_box(params))));
    group.finish();
}

/// Calls in each latency chain.
const CHAIN_CALLS: u64 = 1000;

/// `CHAIN_CALLS` calls of `f`, each on the result of the last.
fn chain(f: impl Fn(f64) -> f64) -> f64 {
    let mut x = black_box(1.0);
    for _ in 0..CHAIN_CALLS {
        x = f(x);
    }
    x
}

fn latency(c: &mut Criterion) {
    let mut group = c.benchmark_group("latency");
    group.measurement_time(Duration::from_secs(2));
    group.throughput(Throughput::Elements(CHAIN_CALLS));
    // Each keeps x near its start, so every call takes the same path.
    group.bench_function("sin_at_60deg", |b| {
        b.iter(|| chain(|x| 1.047 + 1e-9 * libm::sin(x)))
    });
    group.bench_function("stribeck_exp", |b| {
        b.iter(|| chain(|x| 1.0 + 1e-9 * libm::exp(-x * x)))
    });
    // The plant's own e^{−y}, which the Stribeck fall now uses.
    group.bench_function("exp_neg", |b| {
        b.iter(|| chain(|x| 1.0 + 1e-9 * bowden_core::math::exp_neg(x * x)))
    });
    group.bench_function("division", |b| b.iter(|| chain(|x| 1.0 + 1e-9 / x)));
    group.bench_function("mul_add", |b| b.iter(|| chain(|x| 1.0 + 1e-9 * x)));
    group.finish();
}

/// Every Table I cell of the two-mass plant: the workload the page and the
/// calibration run, where the default run (φ = 0, twisting) is one case.
fn cells(c: &mut Criterion) {
    let base = Scenario::default();
    let mut group = c.benchmark_group("cell");
    for (ctrl, key) in CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            let s = table1::scenario(&base, ctrl, phi);
            group.throughput(Throughput::Elements(substeps(&s)));
            group.bench_function(format!("{key}_{phi}"), |b| b.iter(|| run(black_box(&s))));
        }
    }
    group.finish();
}

fn table_one(c: &mut Criterion) {
    let base = Scenario::default();
    let mut group = c.benchmark_group("table1");
    // Tens of ms an iteration: flat sampling fits 20 samples in the 3 s.
    group.sampling_mode(SamplingMode::Flat);
    group.bench_function("full", |b| b.iter(|| table1::table1(black_box(&base))));
    // What `table1` does for each cell, without the trends' two sine runs.
    group.bench_function("step_cells_12", |b| {
        b.iter(|| {
            let mut digests = Vec::with_capacity(12);
            for (ctrl, _) in CONTROLLERS {
                for phi in PAPER_PHIS_DEG {
                    let s = table1::scenario(black_box(&base), ctrl, phi);
                    let traj = run(&s);
                    digests.push((Metrics::of(&traj, &s), traj.digest_hex()));
                }
            }
            digests
        })
    });
    group.finish();
}

/// Short runs, so that the whole bench takes about a minute on a shared
/// two-core machine.
fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(20)
}

criterion_group! {
    name = benches;
    config = config();
    targets = closed_loop, cells, plant, table_one, latency
}

/// What `criterion_main!` does, then the summary.
fn main() {
    let start = SystemTime::now();
    benches();
    Criterion::default().configure_from_args().final_summary();
    summary(&criterion_dir(), start);
}

/// Where criterion writes its estimates, found as criterion finds it.
fn criterion_dir() -> PathBuf {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return home.into();
    }
    if let Some(target) = std::env::var_os("CARGO_TARGET_DIR") {
        return Path::new(&target).join("criterion");
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/criterion")
}

/// The median time of benchmark `id` in seconds, if this process measured it
/// (its estimates are newer than `start`; a filtered run skips the rest).
fn median_secs(dir: &Path, id: &str, start: SystemTime) -> Option<f64> {
    let path = dir.join(id).join("new/estimates.json");
    let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok()?;
    if modified < start {
        return None;
    }
    let json = std::fs::read_to_string(&path).ok()?;
    // `{"mean":{…},"median":{"confidence_interval":{…},"point_estimate":N,…},…}`
    let median = &json[json.find("\"median\":")?..];
    let value = &median[median.find("\"point_estimate\":")? + "\"point_estimate\":".len()..];
    let end = value.find([',', '}'])?;
    value[..end].parse::<f64>().ok().map(|ns| ns * 1e-9)
}

/// A target of docs/BENCHMARKS.md.
#[derive(Clone, Copy)]
enum Target {
    /// At least this real-time factor.
    RealTime(f64),
    /// At most this many seconds.
    AtMostSecs(f64),
}

/// Prints the medians beside the targets.
fn summary(dir: &Path, start: SystemTime) {
    let scenario = Scenario::default();
    let run_secs = scenario.dur_s;
    let substeps = substeps(&scenario) as f64;
    // (id, whether it integrates the default run's sub-steps, target)
    let rows = [
        ("closed_loop/two_mass", true, Some(Target::RealTime(5000.0))),
        ("closed_loop/rigid", true, None),
        ("closed_loop/double_integrator", true, None),
        ("plant/two_mass_replay", true, None),
        ("table1/full", false, Some(Target::AtMostSecs(0.050))),
        (
            "table1/step_cells_12",
            false,
            Some(Target::AtMostSecs(0.050)),
        ),
    ];
    let mut measured = rows
        .iter()
        .filter_map(|&row| Some((row, median_secs(dir, row.0, start)?)))
        .peekable();
    if measured.peek().is_some() {
        println!();
        println!("Medians; the default run is {run_secs} s simulated, {substeps} plant sub-steps:");
        println!();
        println!("| benchmark | median | real-time factor | ns per sub-step | target: met |");
        println!("|---|---:|---:|---:|---|");
    }
    for ((id, is_run, target), t) in measured {
        let (rtf, ns) = if is_run {
            let ns = t * 1e9 / substeps;
            (format!("{:.0}×", run_secs / t), format!("{ns:.1}"))
        } else {
            (String::new(), String::new())
        };
        let verdict = match target {
            None => String::new(),
            Some(Target::RealTime(x)) => format!("≥ {x}× real time: {}", yes(run_secs / t >= x)),
            Some(Target::AtMostSecs(x)) => format!("≤ {} ms: {}", x * 1e3, yes(t <= x)),
        };
        println!("| `{id}` | {:.3} ms | {rtf} | {ns} | {verdict} |", t * 1e3);
    }

    let cell_rows: Vec<(String, f64)> = CONTROLLERS
        .iter()
        .flat_map(|(_, key)| {
            PAPER_PHIS_DEG
                .iter()
                .map(move |phi| format!("cell/{key}_{phi}"))
        })
        .filter_map(|id| Some((id.clone(), median_secs(dir, &id, start)?)))
        .collect();
    if !cell_rows.is_empty() {
        println!();
        println!("Every Table I cell of the two-mass plant ({run_secs} s step each):");
        println!();
        println!("| cell | median | real-time factor | target: met |");
        println!("|---|---:|---:|---|");
        for (id, t) in &cell_rows {
            let rtf = run_secs / t;
            println!(
                "| `{id}` | {:.3} ms | {rtf:.0}× | ≥ 5000×: {} |",
                t * 1e3,
                yes(rtf >= 5000.0)
            );
        }
        let mean = cell_rows.iter().map(|(_, t)| t).sum::<f64>() / cell_rows.len() as f64;
        let slowest = cell_rows.iter().map(|(_, t)| *t).fold(0.0, f64::max);
        println!(
            "| the mix (mean of {}) | {:.3} ms | {:.0}× (slowest {:.0}×) | |",
            cell_rows.len(),
            mean * 1e3,
            run_secs / mean,
            run_secs / slowest
        );
    }

    let mut links = [
        "sin_at_60deg",
        "stribeck_exp",
        "exp_neg",
        "division",
        "mul_add",
    ]
    .iter()
    .filter_map(|name| {
        let id = format!("latency/{name}");
        let t = median_secs(dir, &id, start)?;
        Some((id, t))
    })
    .peekable();
    if links.peek().is_some() {
        println!();
        println!("| latency chain | ns per call (median) |");
        println!("|---|---:|");
    }
    for (id, t) in links {
        println!("| `{id}` | {:.2} |", t * 1e9 / CHAIN_CALLS as f64);
    }
}

fn yes(met: bool) -> &'static str {
    if met {
        "yes"
    } else {
        "no"
    }
}
