//! Builds the static site: the page, its modules, the wasm and the vendored
//! uPlot, copied from `node_modules` at build time (never committed).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::install::{self, WASM_TARGET};
use crate::proc::{run, Result};

/// A file that marks a folder as ours, so that rebuilding may clear it.
const MARKER: &str = ".bowden-site";

/// `target/site`, git-ignored.
pub fn default_dir(root: &Path) -> PathBuf {
    root.join("target/site")
}

/// Installs what is missing, builds the wasm (release), and writes the site
/// to `dir`. Returns `dir`.
pub fn build(root: &Path, dir: &Path) -> Result<PathBuf> {
    install::wasm_target()?;
    let bindgen = install::wasm_bindgen(root)?;
    install::npm_packages(root)?;

    run(Command::new("cargo")
        .args([
            "build",
            "--release",
            "--target",
            WASM_TARGET,
            "-p",
            "bowden_wasm",
        ])
        .current_dir(root))?;

    prepare_dir(dir)?;
    let wasm = root
        .join("target")
        .join(WASM_TARGET)
        .join("release/bowden_wasm.wasm");
    run(Command::new(&bindgen.cli)
        .args(["--target", "web", "--no-typescript", "--out-dir"])
        .arg(dir.join("pkg"))
        .arg(&wasm))?;

    copy(&root.join("index.html"), &dir.join("index.html"))?;
    copy_tree(&root.join("web"), &dir.join("web"))?;
    let uplot = root.join("node_modules/uplot");
    for (from, to) in [
        ("dist/uPlot.esm.js", "uPlot.esm.js"),
        ("dist/uPlot.min.css", "uPlot.min.css"),
        ("LICENSE", "LICENSE"),
    ] {
        copy(&uplot.join(from), &dir.join("vendor/uplot").join(to))?;
    }
    std::fs::write(dir.join(MARKER), "built by cargo xtask\n")
        .map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
    Ok(dir.to_path_buf())
}

/// Empties `dir` if it is a site we built; refuses to touch any other
/// non-empty folder.
fn prepare_dir(dir: &Path) -> Result<()> {
    if dir.join(MARKER).exists() {
        std::fs::remove_dir_all(dir).map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
    } else if std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some()) {
        return Err(format!(
            "{} exists and is not a site built by xtask; choose an empty or new folder",
            dir.display()
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

fn copy(from: &Path, to: &Path) -> Result<()> {
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    std::fs::copy(from, to)
        .map(drop)
        .map_err(|e| format!("cannot copy {} to {}: {e}", from.display(), to.display()))
}

fn copy_tree(from: &Path, to: &Path) -> Result<()> {
    let entries =
        std::fs::read_dir(from).map_err(|e| format!("cannot read {}: {e}", from.display()))?;
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot read {}: {e}", from.display()))?;
        let path = entry.path();
        let target = to.join(entry.file_name());
        if path.is_dir() {
            copy_tree(&path, &target)?;
        } else {
            copy(&path, &target)?;
        }
    }
    Ok(())
}

/// Prints the raw and gzip (level 9) size of each file of the site.
pub fn report_sizes(dir: &Path) -> Result<()> {
    use std::io::Write;
    let mut files = Vec::new();
    list_files(dir, dir, &mut files)?;
    files.sort();
    println!("| file | raw bytes | gzip -9 bytes |\n|---|---:|---:|");
    for file in &files {
        let bytes =
            std::fs::read(dir.join(file)).map_err(|e| format!("cannot read {file}: {e}"))?;
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(&bytes)
            .map_err(|e| format!("gzip {file}: {e}"))?;
        let gzipped = gz.finish().map_err(|e| format!("gzip {file}: {e}"))?;
        println!("| `{file}` | {} | {} |", bytes.len(), gzipped.len());
    }
    Ok(())
}

/// The site's files, as paths relative to `root`, without our marker.
fn list_files(root: &Path, dir: &Path, out: &mut Vec<String>) -> Result<()> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            list_files(root, &path, out)?;
        } else if let Ok(rel) = path.strip_prefix(root) {
            let rel = rel.to_string_lossy().into_owned();
            if rel != MARKER {
                out.push(rel);
            }
        }
    }
    Ok(())
}
