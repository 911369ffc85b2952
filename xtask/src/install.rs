//! Installs what the commands need and the machine lacks, and skips quickly
//! when it is there: the wasm32 target, the wasm-bindgen CLI at the version
//! in `Cargo.lock`, the npm packages, and (for tests) Debian's Chromium.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::proc::{first_line, run, Result};

/// The Rust target the page is built for.
pub const WASM_TARGET: &str = "wasm32-unknown-unknown";

/// Where Debian's `chromium` package puts the browser.
pub const CHROMIUM: &str = "/usr/bin/chromium";

/// `rustup target add wasm32-unknown-unknown`, unless it is installed.
pub fn wasm_target() -> Result<()> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map_err(|e| format!("cannot run rustup: {e}"))?;
    if String::from_utf8_lossy(&installed.stdout)
        .lines()
        .any(|l| l.trim() == WASM_TARGET)
    {
        return Ok(());
    }
    run(Command::new("rustup").args(["target", "add", WASM_TARGET]))
}

/// The wasm-bindgen tools at exactly the version of `wasm-bindgen` in
/// `Cargo.lock`, installed with `cargo install` if missing or different.
pub struct WasmBindgen {
    /// The `wasm-bindgen` CLI.
    pub cli: PathBuf,
    /// The `wasm-bindgen-test-runner`, used as the cargo runner for wasm tests.
    pub test_runner: PathBuf,
}

/// See [`WasmBindgen`].
pub fn wasm_bindgen(root: &Path) -> Result<WasmBindgen> {
    let version = locked_version(root, "wasm-bindgen")?;
    let bin = cargo_bin_dir();
    let tools = WasmBindgen {
        cli: bin.join("wasm-bindgen"),
        test_runner: bin.join("wasm-bindgen-test-runner"),
    };
    let wanted = format!("wasm-bindgen {version}");
    let have = first_line(&tools.cli, &["--version"]);
    if have.as_deref() == Some(wanted.as_str()) && tools.test_runner.exists() {
        return Ok(tools);
    }
    eprintln!(
        "xtask: installing wasm-bindgen-cli {version} (found: {}); this takes a few minutes once",
        have.as_deref().unwrap_or("none")
    );
    // No `--locked`: a pin of the CLI's own dependencies can be missing from
    // the registry mirror.
    run(Command::new("cargo").args([
        "install",
        "wasm-bindgen-cli",
        "--force",
        "--version",
        &version,
    ]))?;
    Ok(tools)
}

/// `npm ci`, unless `node_modules` was installed from this very lock file.
pub fn npm_packages(root: &Path) -> Result<()> {
    let lock = std::fs::read(root.join("package-lock.json"))
        .map_err(|e| format!("cannot read package-lock.json: {e}"))?;
    let stamp = root.join("node_modules/.bowden-installed-lock");
    if std::fs::read(&stamp).ok().as_deref() == Some(lock.as_slice()) {
        return Ok(());
    }
    run(Command::new("npm").arg("ci").current_dir(root))?;
    std::fs::write(&stamp, &lock).map_err(|e| format!("cannot write {}: {e}", stamp.display()))
}

/// Debian's Chromium for the browser tests: `apt-get install -y chromium`
/// when it is missing and we are root; otherwise a clear error.
pub fn chromium() -> Result<PathBuf> {
    let path = PathBuf::from(CHROMIUM);
    if path.exists() {
        return Ok(path);
    }
    if !is_root() {
        return Err(format!(
            "the browser tests need Debian's Chromium at {CHROMIUM}; it is missing and we are not \
             root, so it cannot be installed here. Run `sudo apt-get install -y chromium`, then \
             run the tests again."
        ));
    }
    run(Command::new("apt-get").arg("update"))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "chromium"])
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    if path.exists() {
        Ok(path)
    } else {
        Err(format!(
            "apt-get installed chromium but {CHROMIUM} is still missing"
        ))
    }
}

/// The version of `package` recorded in `Cargo.lock`.
fn locked_version(root: &Path, package: &str) -> Result<String> {
    let lock = std::fs::read_to_string(root.join("Cargo.lock"))
        .map_err(|e| format!("cannot read Cargo.lock: {e}"))?;
    let name_line = format!("name = \"{package}\"");
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == name_line {
            if let Some(v) = lines
                .next()
                .and_then(|l| l.trim().strip_prefix("version = \""))
                .and_then(|l| l.strip_suffix('"'))
            {
                return Ok(v.to_string());
            }
        }
    }
    Err(format!("Cargo.lock has no package `{package}`"))
}

fn cargo_bin_dir() -> PathBuf {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .unwrap_or_else(|| PathBuf::from(".cargo"))
        .join("bin")
}

fn is_root() -> bool {
    first_line(Path::new("id"), &["-u"]).as_deref() == Some("0")
}
