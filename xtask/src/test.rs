//! `cargo xtask test`: every layer, one tally, and a closing line
//! `N passed, N failed` (`, N skipped` when any were skipped).

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use crate::install::{self, WASM_TARGET};
use crate::proc::{first_line, run, run_captured, Result};
use crate::{serve, site};

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Tally {
    passed: usize,
    failed: usize,
    skipped: usize,
}

impl Tally {
    fn of(ok: bool) -> Self {
        Self {
            passed: usize::from(ok),
            failed: usize::from(!ok),
            skipped: 0,
        }
    }

    fn add(&mut self, other: Tally) {
        self.passed += other.passed;
        self.failed += other.failed;
        self.skipped += other.skipped;
    }
}

impl std::fmt::Display for Tally {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} passed, {} failed", self.passed, self.failed)?;
        if self.skipped > 0 {
            write!(f, ", {} skipped", self.skipped)?;
        }
        Ok(())
    }
}

struct Run {
    root: PathBuf,
    layers: Vec<(String, Tally)>,
}

impl Run {
    fn record(&mut self, name: &str, tally: Tally) {
        eprintln!("== {name}: {tally}");
        self.layers.push((name.to_string(), tally));
    }

    /// A step that passes or fails as a whole (formatting, lints, a build).
    fn check(&mut self, name: &str, cmd: &mut Command) -> bool {
        let ok = run_captured(cmd.current_dir(&self.root)).is_ok_and(|(ok, _)| ok);
        self.record(name, Tally::of(ok));
        ok
    }

    /// A layer whose runner prints counts; `parse` reads them.
    fn tests(&mut self, name: &str, cmd: &mut Command, parse: fn(&str) -> Tally) {
        let tally = match run_captured(cmd.current_dir(&self.root)) {
            Ok((ok, out)) => {
                let mut t = parse(&out);
                // A build error or crash before any test ran still fails.
                if !ok && t.failed == 0 {
                    t.failed = 1;
                }
                if ok && t.passed + t.failed + t.skipped == 0 {
                    eprintln!("xtask: {name} ran no test");
                    t.failed = 1;
                }
                t
            }
            Err(e) => {
                eprintln!("xtask: {e}");
                Tally::of(false)
            }
        };
        self.record(name, tally);
    }

    /// A setup step; its error is reported and counted as one failure.
    fn setup<T>(&mut self, name: &str, result: Result<T>) -> Option<T> {
        match result {
            Ok(v) => Some(v),
            Err(e) => {
                eprintln!("xtask: {name}: {e}");
                self.record(name, Tally::of(false));
                None
            }
        }
    }
}

/// Runs every layer and prints the tally.
pub fn run_all(root: &Path) -> ExitCode {
    let mut r = Run {
        root: root.to_path_buf(),
        layers: Vec::new(),
    };
    let target_ok = r
        .setup("install wasm32 target", install::wasm_target())
        .is_some();
    let bindgen = r.setup("install wasm-bindgen-cli", install::wasm_bindgen(root));
    let npm_ok = r.setup("npm ci", install::npm_packages(root)).is_some();

    r.check(
        "cargo fmt --check",
        cargo().args(["fmt", "--all", "--check"]),
    );
    r.check(
        "clippy (native)",
        cargo().args([
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ]),
    );
    if target_ok {
        r.check(
            "clippy (wasm32, libm-only rules)",
            cargo()
                .args([
                    "clippy",
                    "--target",
                    WASM_TARGET,
                    "-p",
                    "bowden_core",
                    "-p",
                    "bowden_wasm",
                ])
                .args(["--", "-D", "warnings"])
                .env("CLIPPY_CONF_DIR", root.join("xtask/clippy_wasm")),
        );
    }
    r.tests(
        "cargo test (native)",
        cargo().args(["test", "--workspace", "--no-fail-fast"]),
        parse_cargo,
    );
    if let (true, Some(bindgen)) = (target_ok, &bindgen) {
        for (package, tests) in wasm_tests(root) {
            let mut cmd = cargo();
            cmd.args(["test", "--target", WASM_TARGET, "-p", &package])
                .env(
                    "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER",
                    &bindgen.test_runner,
                );
            for t in &tests {
                cmd.args(["--test", t]);
            }
            r.tests(
                &format!("wasm-bindgen-test under Node ({package})"),
                &mut cmd,
                parse_cargo,
            );
        }
    }
    r.tests(
        "node --test (JS modules)",
        &mut node_test(&js_files(&root.join("tests/js"))),
        parse_node,
    );
    if npm_ok && bindgen.is_some() {
        end_to_end(&mut r);
    }

    let mut total = Tally::default();
    eprintln!();
    for (name, t) in &r.layers {
        eprintln!("  {name}: {t}");
        total.add(*t);
    }
    println!("{total}");
    if total.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn end_to_end(r: &mut Run) {
    let root = r.root.clone();
    if !r.check(
        "build the bowden CLI",
        cargo().args(["build", "-p", "bowden_cli"]),
    ) {
        return;
    }
    python_can_interop(r);
    let dir = root.join("target/site");
    let Some(dir) = r.setup("build the site", site::build(&root, &dir)) else {
        return;
    };
    let Some(chromium) = r.setup("Chromium for the browser tests", install::chromium()) else {
        return;
    };
    let Some((url, _server)) = r.setup("serve the site", serve::spawn(&root, &dir, 0)) else {
        return;
    };
    let artifacts = root.join("target/e2e");
    std::fs::create_dir_all(&artifacts).ok();
    let rebuild = artifacts.join("rebuild");
    let Some((rebuild_url, _rebuild_server)) = r.setup(
        "serve a copy of the site and a rebuild of it",
        rebuild_fixture(&root, &dir, &rebuild),
    ) else {
        return;
    };
    let mut cmd = node_test(&js_files(&root.join("tests/e2e")));
    cmd.env("BOWDEN_URL", &url)
        .env("BOWDEN_CLI", root.join("target/debug/bowden"))
        .env("BOWDEN_CHROMIUM", chromium)
        .env("BOWDEN_ARTIFACTS", &artifacts)
        .env("BOWDEN_REBUILD_URL", &rebuild_url)
        .env("BOWDEN_REBUILD_SITE", rebuild.join("site"))
        .env("BOWDEN_REBUILD_NEXT", rebuild.join("next"));
    r.tests(
        "browser end-to-end (headless Chromium)",
        &mut cmd,
        parse_node,
    );
}

/// For the offline tests, a site whose build changes under its server:
/// `scratch/site`, a copy of the built site in `built`, served on a port of
/// its own (its own origin, so its own service worker), and `scratch/next`,
/// the same site with a new title, sealed again as a build seals it. A test
/// swaps `next` in by renames, as a rebuild swaps a fresh folder in.
fn rebuild_fixture(
    root: &Path,
    built: &Path,
    scratch: &Path,
) -> Result<(String, std::thread::JoinHandle<()>)> {
    if scratch.exists() {
        std::fs::remove_dir_all(scratch)
            .map_err(|e| format!("cannot clear {}: {e}", scratch.display()))?;
    }
    let (site, next) = (scratch.join("site"), scratch.join("next"));
    site::copy_tree(built, &site)?;
    site::copy_tree(built, &next)?;
    let index = next.join("index.html");
    let html = std::fs::read_to_string(&index).map_err(|e| format!("cannot read the copy: {e}"))?;
    let rebuilt = html.replacen(
        "<title>Bowden Lab</title>",
        "<title>Bowden Lab (rebuilt)</title>",
        1,
    );
    if rebuilt == html {
        return Err("index.html has no <title>Bowden Lab</title> to change".into());
    }
    std::fs::write(&index, rebuilt).map_err(|e| format!("cannot write the copy: {e}"))?;
    site::seal(root, &next)?;
    serve::spawn(root, &site, 0)
}

/// The python-can release the interop layer pins, and pyserial, the serial
/// backend its `slcan` and `seeedstudio` interfaces need.
const PYTHON_CAN: &str = "4.6.1";
const PYSERIAL: &str = "3.5";

/// python-can, a client we did not write, against `bowden rig --pty`
/// through its `slcan` and `seeedstudio` interfaces.
fn python_can_interop(r: &mut Run) {
    let root = r.root.clone();
    let Some(python) = r.setup("install python-can", python_can_venv(&root)) else {
        return;
    };
    let mut cmd = Command::new(python);
    cmd.arg(root.join("tests/interop/python_can_talks_to_the_pty_rig.py"))
        .arg(root.join("target/debug/bowden"));
    r.tests(
        "python-can interop (slcan, seeedstudio)",
        &mut cmd,
        parse_unittest,
    );
}

/// A venv at `target/python` with python-can and pyserial at the pinned
/// versions; skipped quickly when they import at that version. Its Python.
fn python_can_venv(root: &Path) -> Result<PathBuf> {
    let venv = root.join("target/python");
    let python = if cfg!(windows) {
        venv.join("Scripts/python.exe")
    } else {
        venv.join("bin/python")
    };
    let installed = || {
        first_line(
            &python,
            &["-c", "import can, serial; print(can.__version__)"],
        )
    };
    if installed().as_deref() == Some(PYTHON_CAN) {
        return Ok(python);
    }
    if !python.exists() {
        run(Command::new("python3").args(["-m", "venv"]).arg(&venv)).map_err(|e| {
            format!(
                "{e}: cannot create a venv at {} (on Debian: apt-get install python3-venv)",
                venv.display()
            )
        })?;
    }
    run(Command::new(&python).args([
        "-m",
        "pip",
        "install",
        "--disable-pip-version-check",
        "--quiet",
        &format!("python-can=={PYTHON_CAN}"),
        &format!("pyserial=={PYSERIAL}"),
    ]))
    .map_err(|e| {
        format!(
            "{e}: cannot install python-can {PYTHON_CAN} from PyPI, which the interop layer needs"
        )
    })?;
    match installed() {
        Some(v) if v == PYTHON_CAN => Ok(python),
        other => Err(format!(
            "pip installed python-can {PYTHON_CAN} but the venv imports {}",
            other.as_deref().unwrap_or("nothing")
        )),
    }
}

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

fn node_test(files: &[PathBuf]) -> Command {
    let mut cmd = Command::new("node");
    // One file at a time: each browser test file starts its own Chromium, and
    // the machine has two cores.
    cmd.args(["--test", "--test-reporter=tap", "--test-concurrency=1"])
        .args(files);
    cmd
}

/// `*.test.mjs` under `dir`, sorted.
fn js_files(dir: &Path) -> Vec<PathBuf> {
    sorted_entries(dir)
        .into_iter()
        .filter(|p| p.to_string_lossy().ends_with(".test.mjs"))
        .collect()
}

/// For each crate under `crates/`, its integration tests that hold
/// wasm-bindgen tests, found by what they contain, not by their name:
/// `tests/NAME.rs` or `tests/NAME/main.rs`, as cargo finds them.
fn wasm_tests(root: &Path) -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    for dir in sorted_entries(&root.join("crates")) {
        let mut tests: Vec<String> = sorted_entries(&dir.join("tests"))
            .into_iter()
            .filter_map(|path| {
                let (name, source) = if path.is_dir() {
                    (path.file_name()?, path.join("main.rs"))
                } else if path.extension()? == "rs" {
                    (path.file_stem()?, path.clone())
                } else {
                    return None;
                };
                let text = std::fs::read_to_string(&source).ok()?;
                is_wasm_test(&text).then(|| name.to_string_lossy().into_owned())
            })
            .collect();
        tests.sort();
        if let (false, Some(package)) = (tests.is_empty(), dir.file_name()) {
            out.push((package.to_string_lossy().into_owned(), tests));
        }
    }
    out
}

/// Whether a test file's source holds a `#[wasm_bindgen_test]` or configures
/// wasm-bindgen-test: then only the wasm layer runs its tests.
fn is_wasm_test(source: &str) -> bool {
    source.lines().map(str::trim_start).any(|line| {
        line.starts_with("#[wasm_bindgen_test") || line.starts_with("wasm_bindgen_test_configure!")
    })
}

/// The entries of `dir`, sorted; none if it cannot be read.
fn sorted_entries(dir: &Path) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .collect();
    paths.sort();
    paths
}

/// Sums cargo's test binaries. Each prints `running N tests`, a line a test
/// (`test NAME ... ok`), then `test result: … N passed; N failed; N
/// ignored`. A binary that crashed prints no result: the tests it reported
/// count as they did, and the rest of its N as failed.
fn parse_cargo(out: &str) -> Tally {
    let mut t = Tally::default();
    // The binary that has not printed its result yet: its N, and what its
    // tests reported.
    let mut open: Option<(usize, Tally)> = None;
    for line in out.lines().map(str::trim_start) {
        if let Some(n) = running_count(line) {
            if let Some(crashed) = open.replace((n, Tally::default())) {
                t.add(unreported_failed(crashed));
            }
        } else if line.starts_with("test result:") {
            t.add(result_counts(line));
            open = None;
        } else if let (Some((_, seen)), Some(outcome)) = (open.as_mut(), test_outcome(line)) {
            seen.add(outcome);
        }
    }
    if let Some(crashed) = open {
        t.add(unreported_failed(crashed));
    }
    t
}

/// `running N tests` (or `running 1 test`): N.
fn running_count(line: &str) -> Option<usize> {
    let (n, word) = line.strip_prefix("running ")?.split_once(' ')?;
    matches!(word, "test" | "tests").then(|| n.parse().ok())?
}

/// `test NAME ... ok`, `... FAILED` or `... ignored[, why]`: one test's tally.
fn test_outcome(line: &str) -> Option<Tally> {
    let (_, outcome) = line.strip_prefix("test ")?.rsplit_once(" ... ")?;
    let mut t = Tally::default();
    match outcome {
        "ok" => t.passed = 1,
        "FAILED" => t.failed = 1,
        o if o.starts_with("ignored") => t.skipped = 1,
        _ => return None,
    }
    Some(t)
}

/// The counts of a `test result: … N passed; N failed; N ignored` line.
fn result_counts(line: &str) -> Tally {
    let mut t = Tally::default();
    for part in line.split([';', '.']) {
        let mut words = part.split_whitespace().rev();
        let (Some(label), Some(n)) = (words.next(), words.next()) else {
            continue;
        };
        let Ok(n) = n.parse::<usize>() else { continue };
        match label {
            "passed" => t.passed += n,
            "failed" => t.failed += n,
            "ignored" => t.skipped += n,
            _ => {}
        }
    }
    t
}

/// A binary of `n` tests that ended without its result: what it reported,
/// and every test it did not report as failed.
fn unreported_failed((n, mut seen): (usize, Tally)) -> Tally {
    seen.failed += n.saturating_sub(seen.passed + seen.failed + seen.skipped);
    seen
}

/// Reads node's TAP summary: `# pass N`, `# fail N`, `# cancelled N`,
/// `# skipped N`, `# todo N`. A test that timed out is cancelled, and fails.
fn parse_node(out: &str) -> Tally {
    let mut t = Tally::default();
    for line in out.lines() {
        let mut words = line.split_whitespace();
        let (Some("#"), Some(label), Some(n)) = (words.next(), words.next(), words.next()) else {
            continue;
        };
        let Ok(n) = n.parse::<usize>() else { continue };
        match label {
            "pass" => t.passed += n,
            "fail" | "cancelled" => t.failed += n,
            "skipped" | "todo" => t.skipped += n,
            _ => {}
        }
    }
    t
}

/// Reads unittest's closing lines: `Ran N tests in …`, then `OK`, or
/// `FAILED (failures=F, errors=E)`, either with `skipped=S` in parentheses.
fn parse_unittest(out: &str) -> Tally {
    let mut ran = 0;
    let mut t = Tally::default();
    for line in out.lines().map(str::trim) {
        if let Some(rest) = line.strip_prefix("Ran ") {
            if let Some(Ok(n)) = rest.split_whitespace().next().map(str::parse::<usize>) {
                ran += n;
            }
            continue;
        }
        let Some(counts) = ["OK", "FAILED"].into_iter().find_map(|status| {
            let rest = line.strip_prefix(status)?;
            if rest.is_empty() {
                Some("")
            } else {
                rest.strip_prefix(" (")?.strip_suffix(')')
            }
        }) else {
            continue;
        };
        for pair in counts.split(',') {
            let Some((label, n)) = pair.trim().split_once('=') else {
                continue;
            };
            let Ok(n) = n.parse::<usize>() else { continue };
            match label {
                "failures" | "errors" | "unexpected successes" => t.failed += n,
                "skipped" => t.skipped += n,
                _ => {}
            }
        }
    }
    t.passed = ran.saturating_sub(t.failed + t.skipped);
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_summary_lines_are_summed() {
        let out = "test result: ok. 7 passed; 0 failed; 2 ignored; 0 measured; 0 filtered out; finished in 0.00s\n\
                   test result: FAILED. 1 passed; 3 failed; 0 ignored; 0 measured; 0 filtered out\n\
                   test foo ... ok\n";
        assert_eq!(
            parse_cargo(out),
            Tally {
                passed: 8,
                failed: 3,
                skipped: 2
            }
        );
    }

    #[test]
    fn a_crashed_test_binary_fails_every_test_it_did_not_report() {
        // What `cargo test --no-fail-fast` printed for a binary of five tests
        // one of which called `process::abort()`, between two that passed:
        // its results never came.
        let out = "running 0 tests\n\n\
                   test result: ok. 0 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out; finished in 0.00s\n\n\
                   running 5 tests\n\
                   error: test failed, to rerun pass `--test a`\n\n\
                   Caused by:\n  process didn't exit successfully: `target/debug/deps/a-fe48` (signal: 6, SIGABRT: process abort signal)\n\
                   running 1 test\ntest fine ... ok\n\n\
                   test result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out; finished in 0.00s\n";
        assert_eq!(
            parse_cargo(out),
            Tally {
                passed: 1,
                failed: 5,
                skipped: 0
            }
        );
        // One that had reported some of its tests, last in the output: those
        // count as they did.
        let out = "running 4 tests\ntest a ... ok\ntest b ... ignored, slow\ntest c ... FAILED\n";
        assert_eq!(
            parse_cargo(out),
            Tally {
                passed: 1,
                failed: 2,
                skipped: 1
            }
        );
    }

    #[test]
    fn node_tap_summary_is_read() {
        let out = "ok 1 - a\n# tests 5\n# suites 0\n# pass 3\n# fail 1\n# cancelled 0\n# skipped 1\n# todo 0\n";
        assert_eq!(
            parse_node(out),
            Tally {
                passed: 3,
                failed: 1,
                skipped: 1
            }
        );
    }

    #[test]
    fn node_tests_that_timed_out_are_cancelled_and_count_as_failed() {
        // What node 20 prints for one test that passed and two that ran past
        // their timeout: they are not in `# fail`.
        let out = "not ok 2 - slow\n  ---\n  failureType: 'testTimeoutFailure'\n  ...\n\
                   1..3\n# tests 3\n# suites 0\n# pass 1\n# fail 0\n# cancelled 2\n# skipped 0\n# todo 0\n";
        assert_eq!(
            parse_node(out),
            Tally {
                passed: 1,
                failed: 2,
                skipped: 0
            }
        );
    }

    #[test]
    fn unittest_summary_is_read() {
        let ok = "test_a (__main__.A.test_a) ... ok\n\n------\nRan 6 tests in 1.585s\n\nOK\n";
        assert_eq!(
            parse_unittest(ok),
            Tally {
                passed: 6,
                failed: 0,
                skipped: 0
            }
        );
        let failed = "Ran 6 tests in 1.4s\n\nFAILED (failures=2, errors=1, skipped=1)\n";
        assert_eq!(
            parse_unittest(failed),
            Tally {
                passed: 2,
                failed: 3,
                skipped: 1
            }
        );
        assert_eq!(
            parse_unittest("Traceback …\nModuleNotFoundError: can\n"),
            Tally::default()
        );
    }

    #[test]
    fn wasm_tests_are_found_by_what_they_hold_not_by_their_name() {
        let root = std::env::temp_dir().join(format!("xtask-wasm-tests-{}", std::process::id()));
        let tests = root.join("crates/some_crate/tests");
        std::fs::create_dir_all(tests.join("in_a_folder")).unwrap();
        let wasm = "#![cfg(target_arch = \"wasm32\")]\nuse wasm_bindgen_test::*;\n\n#[wasm_bindgen_test]\nfn f() {}\n";
        std::fs::write(tests.join("renamed_handles.rs"), wasm).unwrap();
        std::fs::write(tests.join("in_a_folder/main.rs"), wasm).unwrap();
        std::fs::write(
            tests.join("configured.rs"),
            "wasm_bindgen_test_configure!(run_in_browser);\n",
        )
        .unwrap();
        // Native: a mention in a comment is not a test.
        std::fs::write(
            tests.join("wasm_named_but_native.rs"),
            "// Not a #[wasm_bindgen_test].\n#[test]\nfn g() {}\n",
        )
        .unwrap();
        std::fs::write(tests.join("notes.txt"), "#[wasm_bindgen_test]\n").unwrap();
        std::fs::create_dir_all(root.join("crates/native_only/tests")).unwrap();
        let found = wasm_tests(&root);
        std::fs::remove_dir_all(&root).ok();
        assert_eq!(
            found,
            vec![(
                "some_crate".to_string(),
                vec![
                    "configured".to_string(),
                    "in_a_folder".to_string(),
                    "renamed_handles".to_string()
                ]
            )]
        );
    }

    #[test]
    fn every_wasm_only_test_file_of_this_workspace_is_run_as_a_wasm_test() {
        // A file compiled for wasm32 only has no test natively: unless the
        // wasm layer runs it, its tests run nowhere.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let found = wasm_tests(&root);
        let mut wasm_only = 0;
        for dir in sorted_entries(&root.join("crates")) {
            let package = dir.file_name().unwrap().to_string_lossy().into_owned();
            for file in sorted_entries(&dir.join("tests")) {
                let text = std::fs::read_to_string(&file).unwrap_or_default();
                if !text.contains("#![cfg(target_arch = \"wasm32\")]") {
                    continue;
                }
                wasm_only += 1;
                let name = file.file_stem().unwrap().to_string_lossy().into_owned();
                assert!(
                    found
                        .iter()
                        .any(|(p, tests)| *p == package && tests.contains(&name)),
                    "{}: wasm-only, and not found as a wasm test",
                    file.display()
                );
            }
        }
        assert!(
            wasm_only > 0,
            "no wasm-only test file under {}",
            root.display()
        );
    }

    #[test]
    fn closing_line_mentions_skipped_only_when_some_were() {
        let t = Tally {
            passed: 4,
            failed: 0,
            skipped: 0,
        };
        assert_eq!(t.to_string(), "4 passed, 0 failed");
        let t = Tally { skipped: 2, ..t };
        assert_eq!(t.to_string(), "4 passed, 0 failed, 2 skipped");
    }
}
