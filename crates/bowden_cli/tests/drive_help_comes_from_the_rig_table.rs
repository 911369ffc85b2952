//! `bowden drive --help` is made from the rig table: every row is a flag
//! whose help carries the row's doc, default and range, as the table has
//! them; no default is written by hand.

use std::process::Command;

use bowden_rig::{RigParamKind, ADAPTERS, RIG_PARAMS};

/// The help, one entry a flag: `(first line, the rest joined by spaces)`.
fn entries(help: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in help.lines() {
        let line = line.trim();
        if line.starts_with('-') {
            out.push((line.to_string(), String::new()));
        } else if let Some((_, text)) = out.last_mut() {
            if !line.is_empty() {
                text.push(' ');
                text.push_str(line);
            }
        }
    }
    out.into_iter()
        .map(|(first, text)| {
            let all = format!("{first}{text}");
            (first, all.split_whitespace().collect::<Vec<_>>().join(" "))
        })
        .collect()
}

#[test]
fn drive_help_shows_each_rig_setting_with_the_tables_default_and_range() {
    let out = Command::new(env!("CARGO_BIN_EXE_bowden"))
        .args(["drive", "--help"])
        .output()
        .expect("the bowden binary runs");
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).expect("utf-8 help");
    let entries = entries(&help);
    // The page's jog rows are not drive's: it runs experiments, not jogs.
    assert!(!help.contains("--jog"), "{help}");
    for spec in RIG_PARAMS.iter().filter(|s| s.group != "jog") {
        let flag = format!("--{}", spec.key.replace('_', "-"));
        let Some((_, text)) = entries
            .iter()
            .find(|(first, _)| first.split_whitespace().next() == Some(flag.as_str()))
        else {
            panic!("no {flag} in:\n{help}");
        };
        assert!(text.contains(spec.doc), "{flag}: {text}");
        match spec.kind {
            RigParamKind::Number { .. } | RigParamKind::Choice { .. } => {
                let shown = format!(
                    "[default: {}; allowed: {}]",
                    spec.default_text(),
                    spec.allowed()
                );
                assert!(text.contains(&shown), "{flag}: {text}");
            }
            RigParamKind::Switch => assert!(!text.contains("[default:"), "{flag}: {text}"),
        }
    }
    // The adapters' own lines are the serial defaults.
    let (_, stop_bits) = entries
        .iter()
        .find(|(first, _)| first.starts_with("--stop-bits"))
        .expect("--stop-bits");
    for a in ADAPTERS {
        let line = match a.serial {
            Some(serial) => serial.to_string(),
            None => "USB (not a serial port)".to_string(),
        };
        assert!(
            stop_bits.contains(&format!("{}: {}, {line}", a.name, a.label)),
            "{stop_bits}"
        );
    }
}
