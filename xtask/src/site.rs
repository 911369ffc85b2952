//! Builds the static site: the page, its modules, the wasm, the docs
//! rendered to HTML (`docs/NAME.html`, see [`docs`](crate::docs)), the
//! vendored uPlot, copied from `node_modules` at build time (never
//! committed), and the service worker that keeps it all offline, sealed
//! with the build's version (see [`offline`](crate::offline)).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::install::{self, WASM_TARGET};
use crate::proc::{run, Result};
use crate::{docs, offline};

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

    let wasm = root
        .join("target")
        .join(WASM_TARGET)
        .join("release/bowden_wasm.wasm");
    install_fresh(dir, |fresh| {
        run(Command::new(&bindgen.cli)
            .args(["--target", "web", "--no-typescript", "--out-dir"])
            .arg(fresh.join("pkg"))
            .arg(&wasm))?;
        optimise_wasm(root, &fresh.join("pkg").join("bowden_wasm_bg.wasm"))?;
        copy(&root.join("index.html"), &fresh.join("index.html"))?;
        copy(&root.join("embed.html"), &fresh.join("embed.html"))?;
        copy_tree(&root.join("web"), &fresh.join("web"))?;
        // The worker is served from the root, sealed last.
        let worker = fresh.join("web").join(offline::WORKER);
        std::fs::remove_file(&worker)
            .map_err(|e| format!("cannot remove {}: {e}", worker.display()))?;
        let index_html = std::fs::read_to_string(root.join("index.html"))
            .map_err(|e| format!("cannot read index.html: {e}"))?;
        docs::write_site_docs(&root.join("docs"), &fresh.join("docs"), &index_html)?;
        let uplot = root.join("node_modules/uplot");
        for (from, to) in [
            ("dist/uPlot.esm.js", "uPlot.esm.js"),
            ("dist/uPlot.min.css", "uPlot.min.css"),
            ("LICENSE", "LICENSE"),
        ] {
            copy(&uplot.join(from), &fresh.join("vendor/uplot").join(to))?;
        }
        seal(root, fresh).map(drop)
    })?;
    Ok(dir.to_path_buf())
}

/// Binaryen's `wasm-opt -O3` on the page's wasm, in place, from the npm
/// package pinned in `package-lock.json` (it runs under Node). It keeps the
/// module's semantics, so a run's bits are those of the unoptimised build
/// (the browser tests compare the page's digests with the CLI's), and it
/// makes the Table I cells 5–14 % faster in V8 (docs/BENCHMARKS.md). The
/// wasm features are those the module's own `target_features` section names.
fn optimise_wasm(root: &Path, wasm: &Path) -> Result<()> {
    let tool = root.join("node_modules/binaryen/bin/wasm-opt");
    run(Command::new("node")
        .arg(&tool)
        .arg("-O3")
        .arg(wasm)
        .arg("-o")
        .arg(wasm)
        .current_dir(root))
}

/// Writes the service worker of the site in `dir`, sealed with the version
/// of its files as they are now (its source is `web/sw.js` under `root`).
/// Returns the version.
pub fn seal(root: &Path, dir: &Path) -> Result<String> {
    let source_path = root.join("web").join(offline::WORKER);
    let source = std::fs::read_to_string(&source_path)
        .map_err(|e| format!("cannot read {}: {e}", source_path.display()))?;
    let mut files = Vec::new();
    list_files(dir, dir, &mut files)?;
    offline::seal(dir, &files, &source)
}

/// Builds a site with `fill` into a fresh folder beside `dir`, then swaps
/// it in: a server already serving `dir` never finds it half built or
/// deleted (it reads its files by path, so it serves the new build from the
/// swap on). Refuses to replace a non-empty folder that is not a site built
/// here.
pub fn install_fresh(dir: &Path, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    if !dir.join(MARKER).exists() && std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some()) {
        return Err(format!(
            "{} exists and is not a site built by xtask; choose an empty or new folder",
            dir.display()
        ));
    }
    let parent = dir.parent().unwrap_or(Path::new("."));
    let name = dir
        .file_name()
        .map_or_else(|| "site".into(), |n| n.to_string_lossy().into_owned());
    let pid = std::process::id();
    let fresh = parent.join(format!(".{name}.new-{pid}"));
    let old = parent.join(format!(".{name}.old-{pid}"));
    for leftover in [&fresh, &old] {
        if leftover.exists() {
            std::fs::remove_dir_all(leftover)
                .map_err(|e| format!("cannot clear {}: {e}", leftover.display()))?;
        }
    }
    std::fs::create_dir_all(&fresh)
        .map_err(|e| format!("cannot create {}: {e}", fresh.display()))?;
    if let Err(e) = fill(&fresh) {
        std::fs::remove_dir_all(&fresh).ok();
        return Err(e);
    }
    std::fs::write(fresh.join(MARKER), "built by cargo xtask\n")
        .map_err(|e| format!("cannot write {}: {e}", fresh.display()))?;
    // Two renames: the folder is missing for the moment between them, not
    // for the build.
    if dir.exists() {
        std::fs::rename(dir, &old)
            .map_err(|e| format!("cannot move {} aside: {e}", dir.display()))?;
    }
    std::fs::rename(&fresh, dir).map_err(|e| format!("cannot put the new site in place: {e}"))?;
    if old.exists() {
        std::fs::remove_dir_all(&old)
            .map_err(|e| format!("cannot remove {}: {e}", old.display()))?;
    }
    Ok(())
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

/// Copies the folder `from` to `to`, every file and folder in it.
pub fn copy_tree(from: &Path, to: &Path) -> Result<()> {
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

/// The site's files, as paths relative to `root` with `/` between
/// folders, without our marker.
fn list_files(root: &Path, dir: &Path, out: &mut Vec<String>) -> Result<()> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            list_files(root, &path, out)?;
        } else if let Ok(rel) = path.strip_prefix(root) {
            let parts: Vec<_> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy())
                .collect();
            let rel = parts.join("/");
            if rel != MARKER {
                out.push(rel);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::install_fresh;
    use std::io::{Read, Write};
    use std::net::TcpStream;
    use std::path::Path;

    fn get(addr: &str, path: &str) -> String {
        let mut s = TcpStream::connect(addr).unwrap_or_else(|e| panic!("{e}"));
        write!(
            s,
            "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
        )
        .unwrap_or_default();
        let mut out = String::new();
        s.read_to_string(&mut out).unwrap_or_default();
        out
    }

    #[test]
    fn a_rebuild_swaps_in_a_fresh_folder_under_a_running_server() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let base = std::env::temp_dir().join(format!("bowden-site-swap-{}", std::process::id()));
        std::fs::create_dir_all(&base).unwrap_or_default();
        let dir = base.join("site");
        install_fresh(&dir, |d| {
            std::fs::write(d.join("a.js"), "1\n").map_err(|e| e.to_string())
        })
        .unwrap_or_else(|e| panic!("{e}"));
        let (url, _server) = crate::serve::spawn(&root, &dir, 0).unwrap_or_else(|e| panic!("{e}"));
        let addr = url
            .trim_start_matches("http://")
            .trim_end_matches('/')
            .to_string();
        assert!(get(&addr, "/a.js").ends_with("\r\n\r\n1\n"));
        // A failed build leaves the served site as it was.
        let failed = install_fresh(&dir, |_| Err("the build failed".into()));
        assert_eq!(failed, Err("the build failed".into()));
        assert!(get(&addr, "/a.js").ends_with("\r\n\r\n1\n"));
        // A rebuild: the running server serves the new files at once.
        install_fresh(&dir, |d| {
            std::fs::write(d.join("a.js"), "2\n").map_err(|e| e.to_string())
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(get(&addr, "/a.js").ends_with("\r\n\r\n2\n"));
        // Nothing is left beside it.
        let left: Vec<_> = std::fs::read_dir(&base)
            .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
            .unwrap_or_default();
        assert_eq!(left, vec![std::ffi::OsString::from("site")]);
        // A folder that is not ours is never replaced.
        let foreign = base.join("foreign");
        std::fs::create_dir_all(&foreign).unwrap_or_default();
        std::fs::write(foreign.join("notes.txt"), "mine").unwrap_or_default();
        assert!(install_fresh(&foreign, |_| Ok(())).is_err());
        assert!(foreign.join("notes.txt").exists());
        std::fs::remove_dir_all(base).unwrap_or_default();
    }
}
