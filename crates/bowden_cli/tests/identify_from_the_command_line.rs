//! `bowden identify`: recordings written by `bowden run --format csv`, read
//! back with their links, give the values they were made with; bad input
//! exits 2 with one line naming the file and the line or column.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bowden(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bowden"))
        .args(args)
        .output()
        .expect("the bowden binary runs")
}

/// A scratch file under the target directory.
fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("identify");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const TOLD: &str = "v=2&model=rigid&exp=ident&dur_s=17&jitter_ms=0";

#[test]
fn a_recording_without_its_link_line_is_identified_on_todays_defaults() {
    // A recording whose first line (`# bowden run --link '…'`) is gone, and
    // that is given no `#link`, is read on today's defaults, as the page
    // reads it: the same fit as with the empty link given explicitly, and
    // not the one on an older version's defaults.
    let out = bowden(&[
        "run",
        "--link",
        "v=3&model=rigid&exp=ident&dur_s=17&jitter_ms=0&phi_deg=90",
        "--format",
        "csv",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let body = text.split_once('\n').unwrap().1;
    assert!(!body.starts_with("# bowden run"), "{body:.80}");
    let path = scratch("unlinked.csv", body);
    let fit = |arg: String| {
        let out = bowden(&["identify", &arg, "--format", "json"]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let plain = fit(path.display().to_string());
    assert_eq!(plain, fit(format!("{}#", path.display())));
    assert_ne!(plain, fit(format!("{}#v=2", path.display())));
}

#[test]
fn recordings_at_two_bends_give_back_the_friction_they_were_made_with() {
    let mut args = vec!["identify".to_string(), "--format".into(), "json".into()];
    for phi in [90, 270] {
        let link = format!(
            "{TOLD}&phi_deg={phi}&mu=0.15&f0_n=8&visc0_nms_per_rad=0.01&visc1_nms_per_rad=0.02"
        );
        let out = bowden(&["run", "--link", &link, "--format", "csv"]);
        assert!(out.status.success());
        let path = scratch(
            &format!("run{phi}.csv"),
            &String::from_utf8(out.stdout).unwrap(),
        );
        args.push(format!("{}#{TOLD}&phi_deg={phi}", path.display()));
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = bowden(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (key, truth) in [
        ("mu", 0.15),
        ("f0_n", 8.0),
        ("visc0_nms_per_rad", 0.01),
        ("visc1_nms_per_rad", 0.02),
    ] {
        let got = v["params"][key].as_f64().unwrap();
        assert!((got - truth).abs() <= 0.1 * truth, "{key}: {got}");
        let ci = v["ci95"][key].as_array().unwrap();
        assert!(ci[0].as_f64().unwrap() <= got && got <= ci[1].as_f64().unwrap());
    }
    assert!(v["residual_rms_deg"].as_f64().unwrap() < 0.5, "{v}");
    // The link re-simulates the first recording with the identified values.
    let link = v["link"].as_str().unwrap();
    assert!(
        link.contains("phi_deg=90") && link.contains("exp=ident"),
        "{link}"
    );
    assert!(bowden(&["run", "--link", link]).status.success());
}

#[test]
fn bad_recordings_and_fits_exit_2_naming_the_problem() {
    let good = {
        let out = bowden(&[
            "run",
            "--link",
            &format!("{TOLD}&phi_deg=90"),
            "--format",
            "csv",
        ]);
        scratch("good.csv", &String::from_utf8(out.stdout).unwrap())
    };
    let no_tau = scratch("no_tau.csv", "t_s,theta_s_deg\n0,0\n");
    let rows: String = (0..60)
        .map(|i| format!("{},0,0\n", f64::from(i) * 0.005))
        .collect();
    let back = scratch(
        "back.csv",
        &format!("t_s,theta_s_deg,tau_nm\n{rows}0.1,0,0\n"),
    );
    let nan = scratch(
        "nan.csv",
        &format!("t_s,theta_s_deg,tau_nm\n{rows}9,0,NaN\n"),
    );
    let good = good.display().to_string();
    for (args, needle) in [
        (
            vec![no_tau.display().to_string()],
            "no column tau_cmd_nm or tau_nm".to_string(),
        ),
        (
            vec![back.display().to_string()],
            "line 62: t_s is not after the line before".into(),
        ),
        (
            vec![nan.display().to_string()],
            "line 62: `tau_nm` is not a finite number".into(),
        ),
        (
            vec![good.clone(), "--fit".into(), "mu,kp".into()],
            "cannot fit `kp`; allowed: mu".into(),
        ),
        (
            vec![good.clone(), "--fit".into(), "".into()],
            "--fit names no parameter".into(),
        ),
        (
            vec![format!("{good}#v=2&phi_deg=9000")],
            "`phi_deg`: 9000 is out of range".into(),
        ),
        (vec!["missing.csv".into()], "missing.csv:".into()),
    ] {
        let mut all = vec!["identify".to_string()];
        all.extend(args);
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        let out = bowden(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert!(err.contains(&needle), "{all:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}
