//! The site offline: the service worker `sw.js` at the site's root, sealed
//! with the build it serves.
//!
//! The build's version is a digest of every file it emits (path and bytes),
//! so any change to any file is a new version, and the same files are the
//! same version. The worker's source is `web/sw.js`; the build writes it to
//! the root (so that its scope is the whole site) after a first line that
//! names the version and every file to precache. A browser compares the
//! worker's bytes to decide on an update, so a new build is a new worker,
//! which caches the new files under `bowden-lab-<version>` and deletes the
//! other versions' caches. `build.json` says which build the server has,
//! for the worker to ask before a page load.

use std::path::Path;

use bowden_core::digest::Fnv1a;

use crate::proc::Result;

/// The worker, at the site's root.
pub const WORKER: &str = "sw.js";
/// The build the server has: `{"version":"…"}`.
pub const VERSION_FILE: &str = "build.json";

/// The version of the build of `files` (paths relative to `dir`, `/`
/// between folders): FNV-1a 64 over each file's path, length and bytes, in
/// path order, as 16 hex digits. The worker and the version file, which
/// carry the version, are not part of it.
pub fn version(dir: &Path, files: &[String]) -> Result<String> {
    let mut sorted: Vec<&String> = files.iter().filter(|f| !is_sealing(f)).collect();
    sorted.sort();
    let mut hash = Fnv1a::new();
    for file in sorted {
        let bytes =
            std::fs::read(dir.join(file)).map_err(|e| format!("cannot read {file}: {e}"))?;
        hash.write(file.as_bytes());
        hash.write(&[0]);
        hash.write(&(bytes.len() as u64).to_le_bytes());
        hash.write(&bytes);
    }
    Ok(format!("{:016x}", hash.finish()))
}

/// The files the seal writes.
fn is_sealing(file: &str) -> bool {
    file == WORKER || file == VERSION_FILE
}

/// Seals the site in `dir`, whose files are `files`: writes `sw.js`, the
/// worker's `source` after its build line, and `build.json`. Returns the
/// version.
pub fn seal(dir: &Path, files: &[String], source: &str) -> Result<String> {
    let version = version(dir, files)?;
    let mut precache: Vec<&String> = files.iter().filter(|f| !is_sealing(f)).collect();
    precache.sort();
    let list: Vec<String> = precache.iter().map(|f| js_string(f)).collect();
    let worker = format!(
        "// Written by the build (xtask/src/offline.rs): this build's version and every file it precaches.\n\
         const BUILD = {{ version: {}, files: [{}] }};\n\n{source}",
        js_string(&version),
        list.join(", ")
    );
    std::fs::write(dir.join(WORKER), worker).map_err(|e| format!("cannot write {WORKER}: {e}"))?;
    std::fs::write(
        dir.join(VERSION_FILE),
        format!("{{\"version\":{}}}\n", js_string(&version)),
    )
    .map_err(|e| format!("cannot write {VERSION_FILE}: {e}"))?;
    Ok(version)
}

/// A JavaScript (and JSON) string literal of `s`.
fn js_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{2028}' || c == '\u{2029}' => {
                out.push_str(&format!("\\u{:04x}", c as u32));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn site(name: &str, files: &[(&str, &str)]) -> (std::path::PathBuf, Vec<String>) {
        let dir = std::env::temp_dir().join(format!("bowden-seal-{name}-{}", std::process::id()));
        std::fs::remove_dir_all(&dir).ok();
        for (path, text) in files {
            let path = dir.join(path);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        (dir, files.iter().map(|(p, _)| p.to_string()).collect())
    }

    #[test]
    fn any_changed_byte_added_or_renamed_file_is_a_new_version_and_the_same_files_the_same() {
        let base = [
            ("index.html", "<p>a</p>"),
            ("web/main.js", "1;"),
            ("pkg/x.wasm", "\0asm"),
        ];
        let (a, files) = site("a", &base);
        let (same, same_files) = site("same", &base);
        let v = version(&a, &files).unwrap();
        assert_eq!(v.len(), 16);
        assert_eq!(version(&same, &same_files).unwrap(), v, "the same files");
        // The order files are listed in does not matter.
        let mut reversed = files.clone();
        reversed.reverse();
        assert_eq!(version(&a, &reversed).unwrap(), v);
        let changes: [(&str, &[(&str, &str)]); 4] = [
            (
                "edit",
                &[
                    ("index.html", "<p>b</p>"),
                    ("web/main.js", "1;"),
                    ("pkg/x.wasm", "\0asm"),
                ],
            ),
            (
                "add",
                &[
                    ("index.html", "<p>a</p>"),
                    ("web/main.js", "1;"),
                    ("pkg/x.wasm", "\0asm"),
                    ("docs/index.html", ""),
                ],
            ),
            (
                "rename",
                &[
                    ("index.html", "<p>a</p>"),
                    ("web/main2.js", "1;"),
                    ("pkg/x.wasm", "\0asm"),
                ],
            ),
            // The same bytes in all, one moved from a file to the one before.
            (
                "shift",
                &[
                    ("index.html", "<p>a</p>1"),
                    ("web/main.js", ";"),
                    ("pkg/x.wasm", "\0asm"),
                ],
            ),
        ];
        for (name, files) in changes {
            let (dir, listed) = site(name, files);
            assert_ne!(version(&dir, &listed).unwrap(), v, "{name}");
            std::fs::remove_dir_all(dir).ok();
        }
        for d in [a, same] {
            std::fs::remove_dir_all(d).ok();
        }
    }

    #[test]
    fn the_seal_names_the_version_and_every_file_but_itself() {
        let (dir, files) = site(
            "seal",
            &[("index.html", "<p>a</p>"), ("web/a \"b\".js", "1;")],
        );
        let v = seal(&dir, &files, "self.addEventListener('fetch', () => {});\n").unwrap();
        let worker = std::fs::read_to_string(dir.join(WORKER)).unwrap();
        let build_line = worker.lines().nth(1).unwrap();
        assert_eq!(
            build_line,
            format!("const BUILD = {{ version: \"{v}\", files: [\"index.html\", \"web/a \\\"b\\\".js\"] }};")
        );
        assert!(worker.ends_with("self.addEventListener('fetch', () => {});\n"));
        assert_eq!(
            std::fs::read_to_string(dir.join(VERSION_FILE)).unwrap(),
            format!("{{\"version\":\"{v}\"}}\n")
        );
        // Sealing again, with the worker and version file now among the
        // files, gives the same version: they are not part of it.
        let mut all = files.clone();
        all.extend([WORKER.to_string(), VERSION_FILE.to_string()]);
        assert_eq!(seal(&dir, &all, "").unwrap(), v);
        std::fs::remove_dir_all(dir).ok();
    }
}
