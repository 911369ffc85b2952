//! The lessons: at least six, each 3–5 steps that change one setting at a
//! time, and every number in their text filled from a run, a setting or
//! the paper's tables, never typed in.

use bowden_core::lessons::{changes, presets, render_step, LessonError, LESSONS};
use bowden_core::link;

#[test]
fn there_are_six_lessons_of_three_to_five_steps_covering_the_papers_points() {
    assert!(LESSONS.len() >= 6, "{} lessons", LESSONS.len());
    for id in [
        "capstan",
        "linearisation",
        "headline",
        "observer",
        "gains",
        "fig11",
        "rig",
    ] {
        assert!(LESSONS.iter().any(|l| l.id == id), "no lesson {id}");
    }
    for l in LESSONS {
        assert!(
            (3..=5).contains(&l.steps.len()),
            "{}: {} steps",
            l.id,
            l.steps.len()
        );
        assert!(!l.question.is_empty());
    }
}

#[test]
fn each_step_changes_exactly_one_setting_of_the_step_before() {
    for l in LESSONS {
        for pair in l.steps.windows(2) {
            let a = link::decode(pair[0].link).unwrap();
            let b = link::decode(pair[1].link).unwrap();
            let changed = changes(&a, &b);
            assert_eq!(
                changed.len(),
                1,
                "{} `{}` → `{}`: {changed:?}",
                l.id,
                pair[0].link,
                pair[1].link
            );
        }
    }
}

/// The notice and question templates with every placeholder and every
/// reference to an equation, a figure, a theorem or a step taken out.
fn typed_text(template: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in template.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    let mut text = out;
    for n in 1..=30 {
        text = text.replace(&format!("({n})"), "");
        text = text.replace(&format!("Fig. {n}"), "");
        text = text.replace(&format!("step {n}"), "");
        text = text.replace(&format!("Step {n}"), "");
        text = text.replace(&format!("Theorem {n}"), "");
    }
    // Definitions and the paper's claims in words, not results.
    // Symbols with an index: λ0, k2, ….
    for symbol in ["λ0", "λ1", "λ2", "k1", "k2", "k3", "k4"] {
        text = text.replace(symbol, "");
    }
    for allowed in ["Theorems 1 and 2", "90 %", "over 54 %"] {
        text = text.replace(allowed, "");
    }
    text
}

#[test]
fn no_result_is_typed_into_a_lesson() {
    for l in LESSONS {
        for (i, s) in l.steps.iter().enumerate() {
            let typed = typed_text(s.notice);
            assert!(
                !typed.chars().any(|c| c.is_ascii_digit()),
                "{} step {}: a typed number in `{typed}`",
                l.id,
                i + 1
            );
        }
        let typed = typed_text(l.question);
        assert!(
            !typed.chars().any(|c| c.is_ascii_digit()),
            "{} question: a typed number in `{typed}`",
            l.id
        );
    }
}

#[test]
fn every_step_renders_with_its_numbers_filled_from_its_own_run() {
    for l in LESSONS {
        for step in 1..=l.steps.len() {
            let r = render_step(l.id, step).unwrap_or_else(|e| panic!("{} {step}: {e}", l.id));
            for text in [&r.notice, &r.question] {
                assert!(!text.contains('{') && !text.contains('}'), "{text}");
            }
            assert_eq!(
                r.link,
                link::encode(&link::decode(l.steps[step - 1].link).unwrap())
            );
            assert_eq!(r.change.is_empty(), step == 1);
        }
    }
    // The headline's first step quotes the twisting cell's own error.
    let r = render_step("headline", 1).unwrap();
    let s = link::decode("v=3").unwrap();
    let traj = bowden_core::run(&s);
    let m = bowden_core::metrics::Metrics::of(&traj, &s);
    let sse = bowden_core::lessons::sig3(m.sse_deg.unwrap());
    assert!(
        r.notice.contains(&format!("steady-state error {sse}°")),
        "{}",
        r.notice
    );
}

#[test]
fn a_ratio_is_the_ratio_of_the_two_runs() {
    // Capstan step 4 quotes e^(μφ) and the friction at rest against step 1.
    let r = render_step("capstan", 4).unwrap();
    let s1 = link::decode("v=3&ctrl=pid").unwrap();
    let s4 = link::decode("v=3&ctrl=pid&phi_deg=360").unwrap();
    let p1 = bowden_core::plant::PlantParams::from_scenario(&s1);
    let p4 = bowden_core::plant::PlantParams::from_scenario(&s4);
    // The capstan law: e^{μφ} at μ = 0.1, φ = 2π.
    let gain = (0.1f64 * 2.0 * std::f64::consts::PI).exp();
    assert!(
        r.notice
            .contains(&format!("e^(μφ) = {}", bowden_core::lessons::sig3(gain))),
        "{}",
        r.notice
    );
    let ratio = bowden_core::lessons::sig3(p4.static_coulomb_nm() / p1.static_coulomb_nm());
    assert!(
        r.notice.contains(&format!("{ratio}×")),
        "{ratio} in {}",
        r.notice
    );
}

#[test]
fn a_missing_lesson_or_step_is_refused_with_what_exists() {
    let e = render_step("nope", 1).unwrap_err();
    assert!(
        e.to_string().contains("capstan, linearisation, headline"),
        "{e}"
    );
    let e = render_step("headline", 9).unwrap_err();
    assert!(matches!(
        e,
        LessonError::NoSuchStep {
            steps: 4,
            step: 9,
            ..
        }
    ));
    assert_eq!(e.to_string(), "lesson `headline` has steps 1 to 4, not 9");
    assert!(render_step("headline", 0).is_err());
}

#[test]
fn the_presets_open_each_table_i_cell_and_each_figure() {
    let p = presets();
    let cells: Vec<_> = p.iter().filter(|p| p.group == "Table I").collect();
    assert_eq!(cells.len(), 12);
    let digests: std::collections::BTreeSet<u64> = cells
        .iter()
        .map(|c| bowden_core::run(&link::decode(&c.link).unwrap()).digest())
        .collect();
    assert_eq!(digests.len(), 12, "each cell is its own run");
    // The PID cell at 360° is Table I's own scenario.
    let base = bowden_core::Scenario::default();
    let want = link::encode(&bowden_core::table1::scenario(
        &base,
        bowden_core::scenario::ControllerKind::Pid,
        360.0,
    ));
    assert!(cells
        .iter()
        .any(|c| c.link == want && c.label == "pid, φ = 360°"));
    for fig in ["Fig. 2", "Fig. 3", "Fig. 4", "Fig. 6", "Fig. 11"] {
        assert!(
            p.iter()
                .any(|x| x.group == "Figures" && x.label.starts_with(fig)),
            "no {fig}"
        );
    }
}
