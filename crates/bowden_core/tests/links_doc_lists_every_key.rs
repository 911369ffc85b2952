//! `docs/LINKS.md` lists every link key with its unit, default and range, as
//! generated from `PARAMS`, so the doc cannot drift from the table.
//!
//! To regenerate the table after changing `PARAMS`, rewrite it in place:
//!
//! ```sh
//! BLESS=1 cargo test -p bowden_core --test links_doc_lists_every_key
//! ```
//!
//! With `CI` set, `BLESS` is refused: CI checks the doc and never rewrites it.
#![cfg(not(target_arch = "wasm32"))]

use std::ffi::OsStr;

use bowden_core::params::{V1_DEFAULTS, V2_DEFAULTS};
use bowden_core::{link, ParamKind, ParamSpec, PARAMS};

const BEGIN: &str = "<!-- keys: generated from PARAMS, do not edit by hand -->";
const END: &str = "<!-- end of keys -->";

fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The Markdown table of every key, in canonical order.
fn key_table() -> String {
    let mut out =
        String::from("| key | what | unit | default | allowed |\n|---|---|---|---|---|\n");
    for p in PARAMS {
        let (default, allowed) = match p.kind {
            ParamKind::Number {
                default,
                min,
                max,
                integer,
                ..
            } => {
                let whole = if integer { "whole numbers " } else { "" };
                (format!("{default}"), format!("{whole}{min} to {max}"))
            }
            ParamKind::Choice { options, default } => {
                let options: Vec<String> = options.iter().map(|o| format!("`{o}`")).collect();
                (format!("`{default}`"), options.join(", "))
            }
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {default} | {allowed} |\n",
            p.key,
            cell(p.label),
            cell(p.unit),
        ));
    }
    out
}

const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/LINKS.md");

fn doc() -> String {
    std::fs::read_to_string(PATH).expect("docs/LINKS.md exists")
}

/// The text of `doc` between the `begin` and `end` markers.
fn between<'a>(doc: &'a str, begin: &str, end: &str) -> &'a str {
    let Some((_, rest)) = doc.split_once(begin) else {
        panic!("docs/LINKS.md has no `{begin}` marker");
    };
    let Some((inside, _)) = rest.split_once(end) else {
        panic!("docs/LINKS.md has no `{end}` marker");
    };
    inside
}

/// Whether to rewrite the doc, from the `BLESS` and `CI` variables: an
/// error when both are set, so that a CI run can never bless and pass.
fn blessing(bless: Option<&OsStr>, ci: Option<&OsStr>) -> Result<bool, String> {
    match (bless, ci) {
        (None, _) => Ok(false),
        (Some(_), None) => Ok(true),
        (Some(_), Some(ci)) => Err(format!(
            "BLESS is refused with CI set (CI={}): CI checks docs/LINKS.md and never rewrites it",
            ci.to_string_lossy()
        )),
    }
}

#[test]
fn links_doc_lists_every_key() {
    let doc = doc();
    let table = between(&doc, BEGIN, END);
    let bless = blessing(
        std::env::var_os("BLESS").as_deref(),
        std::env::var_os("CI").as_deref(),
    );
    if bless.unwrap_or_else(|e| panic!("{e}")) {
        let blessed = doc.replacen(table, &format!("\n{}", key_table()), 1);
        std::fs::write(PATH, blessed).expect("docs/LINKS.md is writable");
        return;
    }
    assert_eq!(
        table.trim(),
        key_table().trim(),
        "docs/LINKS.md's key table is not the one PARAMS generates; regenerate it with \
         `BLESS=1 cargo test -p bowden_core --test links_doc_lists_every_key`"
    );
}

#[test]
fn bless_is_refused_when_ci_is_set() {
    let yes = Some(OsStr::new("1"));
    assert_eq!(blessing(None, None), Ok(false));
    assert_eq!(blessing(None, yes), Ok(false));
    assert_eq!(blessing(yes, None), Ok(true));
    let err = blessing(yes, Some(OsStr::new("true"))).unwrap_err();
    assert!(
        err.contains("BLESS is refused with CI set (CI=true)"),
        "{err}"
    );
}

#[test]
fn links_doc_examples_are_canonical() {
    let doc = doc();
    let examples = between(
        &doc,
        "<!-- examples: each line starting with v=3 is checked -->",
        "<!-- end of examples -->",
    );
    let links: Vec<&str> = examples.lines().filter(|l| l.starts_with("v=3")).collect();
    assert!(links.len() >= 3, "{links:?}");
    for example in links {
        let s = link::decode(example).unwrap_or_else(|e| panic!("{example}: {e}"));
        assert_eq!(link::encode(&s), example);
    }
}

#[test]
fn links_doc_error_table_matches_the_messages() {
    let doc = doc();
    let section = between(&doc, "## When a link is bad", "The two readers");
    let rows: Vec<(&str, &str)> = section
        .lines()
        .filter_map(|l| l.strip_prefix("| `")?.split_once("` | "))
        .collect();
    assert!(rows.len() >= 10, "{rows:?}");
    for (bad, shown) in rows {
        let message = link::decode(bad).err().map(|e| e.to_string());
        assert_eq!(shown.strip_suffix(" |"), message.as_deref(), "{bad}");
    }
}

/// The Markdown table of an old version's defaults that differ from today's.
fn old_table(version: &str, table: &[(&str, &str)]) -> String {
    let mut out = format!(
        "| key | v={version} default | v={} default |\n|---|---|---|\n",
        link::VERSION
    );
    for (key, text) in table {
        let now = match ParamSpec::find(key).map(|p| p.kind) {
            Some(ParamKind::Number { default, .. }) => format!("{default}"),
            Some(ParamKind::Choice { default, .. }) => format!("`{default}`"),
            None => "(unknown key)".into(),
        };
        let then = if text.parse::<f64>().is_ok() {
            (*text).to_string()
        } else {
            format!("`{text}`")
        };
        out.push_str(&format!("| `{key}` | {then} | {now} |\n"));
    }
    out
}

#[test]
fn links_doc_lists_the_old_versions_defaults() {
    let doc = doc();
    for (version, table, name) in [
        ("1", V1_DEFAULTS, "V1_DEFAULTS"),
        ("2", V2_DEFAULTS, "V2_DEFAULTS"),
    ] {
        let want = old_table(version, table);
        let got = between(
            &doc,
            &format!("<!-- v{version} defaults: generated from {name}, do not edit by hand -->"),
            &format!("<!-- end of v{version} defaults -->"),
        );
        assert_eq!(
            got.trim(),
            want.trim(),
            "docs/LINKS.md's version-{version} table is not the one {name} generates; paste this over it:\n{want}"
        );
    }
}
