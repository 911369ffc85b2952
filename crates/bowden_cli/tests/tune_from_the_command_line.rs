//! `bowden tune`: the JSON's shape and its link, the same bits for the same
//! seed, and bad input that exits 2 with one line naming what is wrong.

use std::process::{Command, Output};

fn bowden(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bowden"))
        .args(args)
        .output()
        .expect("the bowden binary runs")
}

#[test]
fn a_tune_prints_a_link_of_gains_that_pass_the_gain_check_and_a_report_per_bend() {
    let args = [
        "tune", "--phi", "0:360:4", "--seed", "3", "--format", "json",
    ];
    let out = bowden(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["gain_check_ok"], true);
    assert_eq!(v["never_worse"], true);
    assert_eq!(v["gain_units"], "rad");
    for key in ["l1", "l2", "alpha", "k1", "k2", "k3", "k4", "eps"] {
        assert!(v["params"][key].is_f64(), "{key}: {}", v["params"]);
    }
    let per_phi = v["per_phi"].as_array().unwrap();
    let phis = |bend: bool| -> Vec<f64> {
        per_phi
            .iter()
            .filter(|p| p["held_out_bend"] == bend)
            .map(|p| p["phi_deg"].as_f64().unwrap())
            .collect()
    };
    // The grid points, then the held-out bends between them.
    assert_eq!(phis(false), [0.0, 120.0, 240.0, 360.0]);
    assert_eq!(phis(true), [60.0, 180.0, 300.0]);
    assert_eq!(per_phi.len(), 7);
    for p in per_phi {
        let (before, after) = (&p["before"], &p["after"]);
        let itae = |m: &serde_json::Value| m["itae_deg_s"].as_f64().unwrap();
        assert!(itae(after) <= itae(before), "{p}");
        assert!(before["joule_ma2s"].is_f64() && after["overshoot_deg"].is_f64());
        assert_eq!(p["never_worse"], true, "{p}");
        // Training scores where the search ran, none at a held-out bend.
        let trained = p["held_out_bend"] == false;
        assert_eq!(p["train_score"].is_f64(), trained, "{p}");
        assert_eq!(p["train_mean"].is_f64(), trained, "{p}");
    }
    // The training seeds' mean beside their worst, to compare with the
    // held-out means.
    let score = |key: &str| v[key].as_f64().unwrap();
    assert!(score("train_mean_score") <= score("train_score"), "{v}");
    assert!(score("held_out_score") <= 1.0 && score("held_out_bends_score") <= 1.0);

    // The link is a v=2 link of the tuned gains, and `bowden run` agrees
    // that they pass the gain check at 360°, where λ0 is largest.
    let link = v["link"].as_str().unwrap();
    assert!(
        link.starts_with("v=3&") && link.contains("gain_units=rad"),
        "{link}"
    );
    assert!(
        link.contains(&format!("l1={}", v["params"]["l1"])),
        "{link}"
    );
    let run = bowden(&["run", "--link", &format!("{link}&phi_deg=360")]);
    let r: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let conditions = r["gain_check"]["conditions"].as_array().unwrap();
    assert!(
        conditions.iter().all(|c| c["holds"] == true),
        "{conditions:?}"
    );

    // The same seed, the same bytes.
    assert_eq!(bowden(&args).stdout, out.stdout);
}

#[test]
fn bad_tune_input_exits_2_with_one_line_naming_what_is_allowed() {
    for (args, needle) in [
        (&["--phi", "90:90:0"][..], "`90:90:0` is an empty range (N = 0)"),
        (&["--phi", "360:0:4"][..], "`360:0:4` is an empty range (LO > HI)"),
        (&["--phi", "0:360:four"][..], "`0:360:four` is not a range; allowed: LO:HI or LO:HI:N"),
        (&["--phi", "0:1000:4"][..], "reaches outside the range of `phi_deg`; allowed: LO and HI from 0 to 720"),
        (&["--mu", "0.1:1.5"][..], "--mu: `0.1:1.5` reaches outside the range of `mu`; allowed: LO and HI from 0 to 1"),
        (&["--mu", "0.2:0.1"][..], "--mu: `0.2:0.1` is an empty range (LO > HI)"),
        (&["--objective", "ise"][..], "--objective: `ise` is not an option; allowed: itae, itae+joule"),
        (&["--over", "best"][..], "--over: `best` is not an option; allowed: worst, mean"),
        (&["--units", "grad"][..], "--units: `grad` is not an option; allowed: rad, deg"),
        (&["--seed", "-1"][..], "--seed: `-1` is not a whole number; allowed: 0 to 4294967295"),
        (&["--link", "v=2&obs=diff"][..], "has no gains k1–k4 to tune"),
        (&["--link", "v=2&dur_s=60&plant_dt_ms=0.01"][..], "`tune` would take the work of"),
        (
            &["--link", "v=2&im_kgm2=0.000001&is_kgm2=0.0001&coulomb0_nm=0.5", "--phi", "0:90:2"][..],
            "no gains within the parameter table pass the gain check in rad units over this range: `l1` = 5909 is outside the table's 0 to 1000",
        ),
    ] {
        let mut all = vec!["tune"];
        all.extend_from_slice(args);
        let out = bowden(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn a_search_that_finds_nothing_better_exits_1_and_says_where() {
    // Generation 0 alone: the paper's gains moved onto the bounds and seven
    // random starts, none 5 % better at both bends (seed 1), on the
    // version-2 defaults.
    let out = bowden(&[
        "tune",
        "--link",
        "v=2",
        "--phi",
        "0:360:2",
        "--generations",
        "0",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no candidate of 8 scored at most 0.95 of the base at every point; the best scored 1.044 at φ = 0°"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn a_tune_from_a_link_keeps_its_scenario_and_beats_its_own_gains() {
    // A loaded arm and Fig. 11's gains, over two bends.
    let base = "v=2&load_kg=0.25&l1=6&k1=600";
    let out = bowden(&[
        "tune", "--link", base, "--phi", "90:180:2", "--format", "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let link = v["link"].as_str().unwrap();
    assert!(link.contains("load_kg=0.25"), "{link}");
    for p in v["per_phi"].as_array().unwrap() {
        assert_eq!(p["never_worse"], true, "{p}");
        assert!(p["score"].as_f64().unwrap() <= 1.0);
    }
    // "before" is the link's own gains (Fig. 11's, loaded) on the held-out
    // seeds: the mean of what `bowden run` gives on each.
    let seeds = v["held_out_seeds"].as_array().unwrap();
    let itae: Vec<f64> = seeds
        .iter()
        .map(|seed| {
            let link = format!("{base}&phi_deg=90&seed={seed}");
            let out = bowden(&["run", "--link", &link]);
            let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            r["metrics"]["itae_deg_s"].as_f64().unwrap()
        })
        .collect();
    let mean = itae.iter().sum::<f64>() / itae.len() as f64;
    assert_eq!(v["per_phi"][0]["before"]["itae_deg_s"].as_f64(), Some(mean));
    assert_eq!(v["gain_check_ok"], true);
}
