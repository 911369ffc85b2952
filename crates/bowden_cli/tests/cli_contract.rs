//! The `bowden` command's contract: formats, the link round trip, and bad
//! input that exits with code 2 and one line naming the problem.

use std::process::{Command, Output};

fn bowden(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bowden"))
        .args(args)
        .output()
        .expect("the bowden binary runs")
}

fn stdout(args: &[&str]) -> String {
    let out = bowden(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout(args)).expect("valid JSON")
}

#[test]
fn bad_input_exits_2_with_one_line_that_names_the_problem() {
    for (args, needle) in [
        (
            &["run", "--set", "phi_deg=1000"][..],
            "`phi_deg`: 1000 is out of range; allowed: 0 to 720 deg",
        ),
        (
            &["run", "--set", "phi_dg=90"][..],
            "did you mean `phi_deg`?",
        ),
        (
            &["run", "--set", "mu=NaN"][..],
            "`mu`: `NaN` is not a finite number",
        ),
        (&["run", "--set", "ctrl"][..], "expected KEY=VALUE"),
        (
            &["run", "--link", "#v=4&phi_deg=90"][..],
            "this build reads v=1, v=2 and v=3",
        ),
        (
            &["table1", "--link", "v=1&ctrl=lqr"][..],
            "allowed: twisting, pid, adaptive",
        ),
        (
            &["table1", "--link", "v=2&dur_s=60&plant_dt_ms=0.01"][..],
            "`table1` would take the work of 8.62e7 plant sub-steps here (a control period counts as 12), over the 5e7 it may take",
        ),
        (
            &["figure", "fig6", "--link", "v=2&plant_dt_ms=0.01"][..],
            "costly: `plant_dt_ms` = 0.01 (default 0.1); allowed: `plant_dt_ms` ≥ 0.037",
        ),
        (
            &["calibrate", "--link", "v=2&dur_s=30"][..],
            "`calibrate` would take the work of",
        ),
        (
            &[
                "drive",
                "--port",
                "/dev/no-such-port",
                "--adapter",
                "slcan",
                "--out",
                "run.csv",
            ][..],
            "--port /dev/no-such-port:",
        ),
        (
            &[
                "drive",
                "--port",
                "/dev/no-such-port",
                "--adapter",
                "usbcana",
                "--out",
                "run.csv",
                "--link",
                "v=1&exp=sweep",
            ][..],
            "the rig session drives torque",
        ),
        (
            &[
                "drive",
                "--port",
                "/dev/no-such-port",
                "--adapter",
                "slcan",
                "--out",
                "run.csv",
                "--duration-s",
                "-1",
            ][..],
            "`dur_s`",
        ),
        (
            &[
                "drive",
                "--port",
                "ttyACM0",
                "--adapter",
                "gsusb",
                "--out",
                "run.csv",
            ][..],
            "with --adapter gsusb, the port is `usb` (the first device with its USB ids) or VID:PID in hex",
        ),
        (&["rig"][..], "--pty"),
    ] {
        let out = bowden(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn drive_through_a_candlelight_that_is_not_there_says_so_and_writes_nothing() {
    // No candleLight reaches this machine (nor, often, any USB at all):
    // the refusal names the ids it looked for, or why it could not look.
    let dir = std::env::temp_dir().join(format!("bowden-gsusb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    for port in ["usb", "1d50:606f"] {
        let out = bowden(&[
            "drive",
            "--adapter",
            "gsusb",
            "--port",
            port,
            "--out",
            csv.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{port}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(&format!("--port {port}: ")), "{err}");
        assert!(
            err.contains("no USB device with the id 1d50:606f")
                || err.contains("cannot list the USB devices"),
            "{err}"
        );
        assert!(!csv.exists(), "nothing was recorded");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_json_carries_link_digest_metrics_and_gain_check() {
    let v = json(&["run", "--set", "phi_deg=90", "--set", "ctrl=pid"]);
    assert_eq!(v["link"], "v=3&phi_deg=90&ctrl=pid");
    let digest = v["digest"].as_str().unwrap_or_default();
    assert!(
        digest.len() == 16 && digest.bytes().all(|b| b.is_ascii_hexdigit()),
        "digest {digest:?}"
    );
    // A step has every metric but the sine's two, each a finite number.
    let metrics = v["metrics"].as_object().expect("metrics is an object");
    let step = [
        "sse_deg",
        "overshoot_deg",
        "rise_time_s",
        "itae_deg_s",
        "joule_ma2s",
        "sigma_obs_deg_s",
        "sigma_bd_deg_s",
    ];
    let sine = ["mae_deg", "max_delay_s"];
    let mut keys: Vec<&str> = metrics.keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut expected: Vec<&str> = step.iter().chain(&sine).copied().collect();
    expected.sort_unstable();
    assert_eq!(keys, expected);
    for key in step {
        let value = metrics[key].as_f64();
        assert!(value.is_some_and(f64::is_finite), "{key}: {}", metrics[key]);
    }
    for key in sine {
        assert!(metrics[key].is_null(), "{key} of a step: {}", metrics[key]);
    }
    // Every condition names its equation and says whether it holds, in its
    // flag and in its detail alike.
    let check = &v["gain_check"];
    assert!(
        check["lambda0"]
            .as_f64()
            .is_some_and(|l| l.is_finite() && l > 0.0),
        "{}",
        check["lambda0"]
    );
    let conditions = check["conditions"].as_array().expect("conditions");
    assert!(conditions.len() >= 9, "{conditions:?}");
    for c in conditions {
        let equation = c["equation"].as_str().unwrap_or_default();
        assert!(equation.starts_with('(') && equation.ends_with(')'), "{c}");
        assert!(
            !c["inequality"].as_str().unwrap_or_default().is_empty(),
            "{c}"
        );
        let holds = c["holds"].as_bool().expect("holds is a bool");
        let verdict = if holds { " holds" } else { " fails" };
        assert!(
            c["detail"].as_str().unwrap_or_default().ends_with(verdict),
            "{c}"
        );
    }
}

#[test]
fn a_link_and_its_sets_give_the_same_run() {
    let by_set = json(&["run", "--set", "phi_deg=180", "--set", "mu=0.15"]);
    let link = format!(
        "http://127.0.0.1:8000/#{}",
        by_set["link"].as_str().unwrap_or_default()
    );
    let by_link = json(&["run", "--link", &link]);
    assert_eq!(by_set, by_link);
}

#[test]
fn csv_says_which_run_it_is_then_has_the_documented_columns_and_a_row_per_sample() {
    let text = stdout(&["run", "--format", "csv", "--set", "dur_s=1"]);
    let mut lines = text.lines();
    let first = lines.next().unwrap_or_default();
    let digest = json(&["run", "--set", "dur_s=1"])["digest"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert_eq!(
        first,
        format!("# bowden run --link 'v=3&dur_s=1' --format csv (digest {digest})")
    );
    assert_eq!(
        lines.next(),
        Some("t_s,ref_deg,theta_s_deg,theta_m_deg,vel_hat_deg_s,vel_bd_deg_s,tau_nm,current_a")
    );
    assert_eq!(lines.count(), 201);
    // The command it names prints the same bytes.
    assert_eq!(
        stdout(&["run", "--link", "v=3&dur_s=1", "--format", "csv"]),
        text
    );
}

#[test]
fn table1_has_twelve_cells_and_the_trends_each_failure_with_its_reason() {
    let v = json(&["table1", "--format", "json"]);
    assert_eq!(v["cells"].as_array().map(Vec::len), Some(12));
    let trends = v["trends"].as_array().expect("a list of trends");
    assert_eq!(trends.len(), 17);
    let md = stdout(&["table1"]);
    assert!(md.contains("| twisting |") && md.contains("| adaptive |"));
    for t in trends {
        let key = t["key"].as_str().unwrap_or_default();
        let holds = t["holds"].as_bool().expect("a verdict");
        let reason = t["reason"].as_str().unwrap_or_default();
        assert_eq!(holds, reason.is_empty(), "{key}: {reason}");
        if !holds {
            // The markdown gives each failure its anchor and its reason.
            assert!(md.contains(&format!("<a id=\"trend-{key}\"></a>")), "{key}");
            assert!(md.contains(reason), "{key}");
        }
    }
}

#[test]
fn every_figure_prints_a_csv_with_a_header() {
    for (name, header) in [
        (
            "fig2",
            "phi_deg,w_mu_0.05_rad_s2,w_mu_0.1_rad_s2,w_mu_0.15_rad_s2,w_mu_0.2_rad_s2",
        ),
        ("fig3", "curve,t_s,x1,x2"),
        ("fig4", "curve,t_s,e1,e2"),
        (
            "fig11",
            "t_s,ref_deg,theta_s_phi_90_load_0_deg,theta_s_phi_90_load_0.25_deg,\
             theta_s_phi_90_load_0.5_deg,theta_s_phi_180_load_0_deg,\
             theta_s_phi_180_load_0.25_deg,theta_s_phi_180_load_0.5_deg",
        ),
    ] {
        let text = stdout(&["figure", name]);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(header), "{name}");
        let columns = header.split(',').count();
        let mut rows = 0;
        for line in lines {
            let values: Vec<f64> = line
                .split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect();
            assert_eq!(values.len(), columns, "{name}: {line}");
            assert!(values.iter().all(|x| x.is_finite()), "{name}: {line}");
            rows += 1;
        }
        assert!(rows > 10, "{name}: {rows} rows");
    }
    let bad = bowden(&["figure", "fig99"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn reproduction_doc_is_what_the_cli_generates() {
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/REPRODUCTION.md"
    ))
    .expect("docs/REPRODUCTION.md exists");
    let generated = stdout(&["reproduce"]);
    assert!(
        committed == generated,
        "docs/REPRODUCTION.md is stale: run `cargo run --release -p bowden_cli -- reproduce > docs/REPRODUCTION.md`"
    );
}

#[test]
fn the_reproduction_report_has_one_anchor_for_each_trend_that_the_page_links_to() {
    // The page's ✗ links to `docs/REPRODUCTION.html#trend-<key>` for a
    // trend that fails at any settings, so each key must land somewhere,
    // once: on its reason where it fails at the defaults, else on its row.
    let report = stdout(&["reproduce"]);
    let v = json(&["table1", "--format", "json"]);
    let trends = v["trends"].as_array().expect("a list of trends");
    assert!(trends.len() > 10);
    for t in trends {
        let key = t["key"].as_str().unwrap_or_default();
        let anchor = format!("<a id=\"trend-{key}\"></a>");
        assert_eq!(report.matches(&anchor).count(), 1, "{key}");
        let line = report
            .lines()
            .find(|l| l.contains(&anchor))
            .unwrap_or_default();
        let claim = t["claim"].as_str().unwrap_or_default().replace('|', "\\|");
        assert!(line.contains(&claim), "{key}: {line}");
        if t["holds"].as_bool() == Some(false) {
            assert!(line.starts_with("- "), "{key}: not on its reason: {line}");
        } else {
            assert!(line.starts_with("| "), "{key}: not on its row: {line}");
        }
    }
}

#[test]
fn calibrating_the_version_1_model_prints_todays_defaults() {
    // docs/REPRODUCTION.md's command: the version-1 model with the chosen
    // readings and the paper's stated comparisons as rows, fitted, is
    // exactly the v=3 defaults.
    let v = json(&[
        "calibrate",
        "--trend-rows",
        "--link",
        "v=1&phi_ref_src=true&pid_units=lk&ad_lambda=55&obs_input=law&load_comp=none",
        "--format",
        "json",
    ]);
    assert_eq!(v["link"], "v=3", "{}", v["params"]);
    assert_eq!(v["params"].as_object().map(|p| p.len()), Some(13));
    for group in ["training", "held_out", "infeasible"] {
        let rows = v[group].as_array().expect("a list");
        assert!(!rows.is_empty(), "{group}");
        for row in rows {
            assert!(row["what"].is_string() && row["paper"].is_f64(), "{row}");
        }
    }
    assert!(v["trends"].as_array().is_some_and(|t| t.len() >= 10));
    assert!(v["cost"].as_f64().is_some_and(|c| c.is_finite() && c > 0.0));
    let digest = v["digest"].as_str().unwrap_or_default();
    assert!(digest.len() == 16 && digest.chars().all(|c| c.is_ascii_hexdigit()));
}

#[test]
fn calibrate_refuses_a_bad_fit_with_one_line_and_exit_code_2() {
    for (args, needle) in [
        (
            &["--fit", "nope"][..],
            "--fit: unknown key `nope`; allowed: numeric keys",
        ),
        (&["--fit", "obs"][..], "`obs` is a choice, not a number"),
        (&["--fit", "f0_n,f0_n"][..], "`f0_n` is listed twice"),
        (
            &["--bound", "f0_n=5:1"][..],
            "`f0_n`: the bounds 5:1 are inverted or empty; allowed: LO < HI",
        ),
        (
            &["--bound", "f0_n=0:100"][..],
            "`f0_n`: the bounds 0:100 are outside its range; allowed: within 0 to 50",
        ),
        (
            &["--bound", "stribeck_rad_s=0:0.1"][..],
            "`stribeck_rad_s`: the lower bound 0 is not positive",
        ),
        (&["--bound", "mu=0:1"][..], "`mu` is not fitted"),
        (&["--bound", "f0_n=a:1"][..], "`a` is not a finite number"),
        (&["--bound", "f0_n"][..], "expected KEY=LO:HI"),
    ] {
        let mut all = vec!["calibrate"];
        all.extend_from_slice(args);
        let out = bowden(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
