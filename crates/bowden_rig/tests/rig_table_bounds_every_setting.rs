//! The rig table (`RIG_PARAMS`) is the one source of the rig's defaults and
//! ranges: every default lies in its range, the default configuration is
//! the table's, and a value outside a range is refused with a message that
//! names the key, the value and the range.

use bowden_rig::params::{RigParamKind, TORQUE_LIMIT_NM};
use bowden_rig::{
    AdapterKind, FeedbackSource, InputTimeoutCheck, OptionsError, RigConfig, RigOptions,
    RigParamSpec, RigValue, ADAPTERS, RIG_PARAMS,
};

#[test]
fn every_default_lies_in_its_range() {
    for spec in RIG_PARAMS {
        match spec.kind {
            RigParamKind::Number {
                default,
                min,
                max,
                step,
                integer,
            } => {
                assert!(min < max, "{}", spec.key);
                assert!(
                    spec.allows(default),
                    "{}: {default} outside {min}..={max}",
                    spec.key
                );
                assert!(step > 0.0 && step <= max - min, "{}: step {step}", spec.key);
                assert!(!integer || default.fract() == 0.0, "{}", spec.key);
            }
            RigParamKind::Choice { options, default } => {
                assert!(options.iter().any(|o| o.name == default), "{}", spec.key);
            }
            RigParamKind::Switch => {}
        }
        // Its default text reads back as its default.
        assert_eq!(
            spec.parse(&spec.default_text()),
            Ok(spec.default_value()),
            "{}",
            spec.key
        );
        if let Some((key, value)) = spec.matters_when {
            let on =
                RigParamSpec::find(key).unwrap_or_else(|| panic!("{}: no row `{key}`", spec.key));
            assert!(
                on.parse(value).is_ok(),
                "{}: `{key}` has no value `{value}`",
                spec.key
            );
            let at = |k: &str| RIG_PARAMS.iter().position(|p| p.key == k);
            assert!(
                at(key) < at(spec.key),
                "{}: `{key}` must apply first",
                spec.key
            );
        }
        assert!(
            !spec.doc.is_empty() && !spec.label.is_empty(),
            "{}",
            spec.key
        );
    }
}

#[test]
fn the_adapter_choice_is_the_adapter_list() {
    let RigParamKind::Choice { options, default } = RIG_PARAMS[0].kind else {
        panic!("the first row is the adapter");
    };
    let names: Vec<&str> = options.iter().map(|o| o.name).collect();
    let listed: Vec<&str> = ADAPTERS.iter().map(|a| a.name).collect();
    assert_eq!(names, listed);
    assert_eq!(default, ADAPTERS[0].name);
    let mut o = RigOptions::default();
    o.set("adapter", "usbcana").unwrap();
    assert_eq!(o.adapter().serial.map(|s| s.baud_rate), Some(2_000_000));
    assert_eq!(
        o.apply(RigConfig::default()).unwrap().adapter,
        AdapterKind::UsbCanA
    );
}

#[test]
fn the_default_configuration_is_the_tables() {
    let c = RigConfig::default();
    assert_eq!(c.validate(), Ok(()));
    // Every row given its default explicitly changes nothing.
    let mut all = RigOptions::default();
    for spec in RIG_PARAMS {
        if spec.matters_when.is_none() {
            all.set(spec.key, &spec.default_text()).unwrap();
        }
    }
    assert_eq!(all.apply(RigConfig::default()), Ok(c));
    assert_eq!(c.torque_limit_nm, TORQUE_LIMIT_NM.default_number());
    assert_eq!(c.feedback, FeedbackSource::MotorEncoder);
    assert_eq!(c.input_timeout_check, InputTimeoutCheck::DEFAULT);
}

#[test]
fn a_value_outside_its_range_is_refused_with_the_key_the_value_and_the_range() {
    for spec in RIG_PARAMS {
        let RigParamKind::Number { min, max, .. } = spec.kind else {
            continue;
        };
        for bad in [min - 1.0, max + 1.0, max * 2.0] {
            let mut o = RigOptions::default();
            let text = format!("{bad}");
            let err = o.set(spec.key, &text).unwrap_err().to_string();
            assert_eq!(
                err,
                format!(
                    "`{}`: {bad} is out of range; allowed: {}",
                    spec.key,
                    spec.allowed()
                ),
            );
            assert!(err.contains(&format!("{min} to {max}")), "{err}");
            assert!(err.ends_with(spec.unit), "{err}");
            assert_eq!(o, RigOptions::default(), "a refused value changes nothing");
        }
    }
    let mut o = RigOptions::default();
    assert_eq!(
        o.set("torque_limit_nm", "3").unwrap_err().to_string(),
        "`torque_limit_nm`: 3 is out of range; allowed: 0.01 to 2.5 N·m"
    );
    assert_eq!(
        o.set("motor_id", "2.5").unwrap_err().to_string(),
        "`motor_id`: 2.5 is out of range; allowed: whole numbers 1 to 32"
    );
    assert_eq!(
        o.set("watchdog_ms", "soon").unwrap_err().to_string(),
        "`watchdog_ms`: `soon` is not a finite number; allowed: 1 to 1000 ms"
    );
    assert_eq!(
        o.set("adapter", "gs_usb").unwrap_err().to_string(),
        "`adapter`: `gs_usb` is not an option; allowed: slcan, usbcana, gsusb"
    );
    let unknown = o.set("torque_nm", "1").unwrap_err().to_string();
    assert!(
        unknown.starts_with("unknown rig setting `torque_nm`; allowed: adapter, motor_id,"),
        "{unknown}"
    );
}

#[test]
fn a_setting_given_where_it_has_no_effect_is_refused() {
    let mut o = RigOptions::default();
    o.set("skip_input_timeout_check", "true").unwrap();
    o.set("input_timeout_pause_ms", "200").unwrap();
    let err = o.apply(RigConfig::default()).unwrap_err();
    assert!(matches!(err, OptionsError::DoesNotMatter { .. }));
    assert_eq!(
        err.to_string(),
        "`input_timeout_pause_ms` was given, but it applies only when `skip_input_timeout_check` is false; allowed: one or the other"
    );
    let mut o = RigOptions::default();
    o.set("secondary_encoder_id", "0x301").unwrap();
    assert!(o.apply(RigConfig::default()).is_err());
    o.set("feedback", "secondary").unwrap();
    let c = o.apply(RigConfig::default()).unwrap();
    let FeedbackSource::SecondaryEncoder { id, counts_per_rev } = c.feedback else {
        panic!("{:?}", c.feedback);
    };
    assert_eq!((id.as_raw(), counts_per_rev), (0x301, 8192));
    assert_eq!(
        o.get(bowden_rig::RigParam::SecondaryEncoderId),
        Some(RigValue::Number(769.0))
    );
}

#[test]
fn the_hardware_guide_lists_every_rig_setting() {
    let guide = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/HARDWARE.md"
    ))
    .expect("docs/HARDWARE.md");
    for spec in RIG_PARAMS {
        assert!(
            guide.contains(&format!("| `{}` |", spec.key)),
            "docs/HARDWARE.md has no row for `{}`",
            spec.key
        );
    }
}
