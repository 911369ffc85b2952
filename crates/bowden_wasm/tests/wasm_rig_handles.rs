//! The worker's handles under Node: a `Rig` and a `VirtualRig` wired back to
//! back, as the page's virtual-rig mode runs them, step to 60°.
#![cfg(target_arch = "wasm32")]

use bowden_rig::session::CSV_HEADER;
use bowden_wasm::{Recording, Rig, VirtualRig};
use wasm_bindgen::{JsError, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn pump(rig: &mut Rig, device: &mut VirtualRig, t: f64) {
    device.advance(t);
    if let Some(bytes) = device.take_output() {
        rig.receive(&bytes, t);
    }
    rig.tick(t);
    if let Some(bytes) = rig.take_output() {
        device.receive(&bytes, t);
    }
    // A fresh read is answered within the write, as the worker sees it
    // (unless the motor has stopped replying): the period's command goes
    // out at once.
    if rig.awaiting_read() {
        if let Some(bytes) = device.take_output() {
            rig.receive(&bytes, t);
        }
        if let Some(bytes) = rig.take_output() {
            device.receive(&bytes, t);
        }
    }
}

#[wasm_bindgen_test]
fn rig_and_virtual_rig_step_to_sixty_degrees_in_wasm() {
    for adapter in ["slcan", "usbcana"] {
        let mut rig = Rig::new("v=1", adapter, 1).unwrap();
        let mut device = VirtualRig::new("v=1", adapter, 1).unwrap();
        let mut t = 0.0;
        rig.connect(t).unwrap();
        for _ in 0..10 {
            t += 0.005;
            pump(&mut rig, &mut device, t);
        }
        rig.arm(t).unwrap();
        // Through the input-timeout pre-flight: 3 periods of zero torque,
        // a 100 ms pause, the flag read and cleared.
        for _ in 0..40 {
            t += 0.005;
            pump(&mut rig, &mut device, t);
        }
        assert_eq!(rig.state(), "armed", "{adapter}");
        assert!(!rig.is_running(), "{adapter}: armed is not running");
        rig.start(t).unwrap();
        assert!(rig.is_running(), "{adapter}: running once started");
        for _ in 0..700 {
            t += 0.005;
            pump(&mut rig, &mut device, t);
        }
        assert_eq!(rig.state(), "idle", "{adapter}");
        assert!(
            !rig.is_running(),
            "{adapter}: not running once the run is over"
        );
        assert!(!device.is_motor_on(), "{adapter}: motor off at the end");
        assert!(!rig.stop_is_fault(), "{adapter}: finishing is not a fault");
        let theta = rig.column("theta_rad", 0).unwrap();
        let last = theta.get_index(theta.length() - 1).to_degrees();
        assert!((last - 60.0).abs() < 2.0, "{adapter}: {last}°");
        // The CSV reads back to the same samples.
        let back = Recording::from_csv(&rig.csv()).unwrap();
        assert_eq!(back.len(), rig.len());
        // Flat rows, as the page stores them, make the same recording
        // without a CSV.
        let columns = bowden_wasm::recording_columns();
        let cols: Vec<Vec<f64>> = columns
            .iter()
            .map(|c| rig.column(c, 0).unwrap().to_vec())
            .collect();
        let rows: Vec<f64> = (0..rig.len())
            .flat_map(|i| cols.iter().map(move |c| c[i]))
            .collect();
        let shown = Recording::from_rows(&rows).unwrap();
        assert_eq!(shown.len(), rig.len(), "{adapter}");
        for c in &columns {
            assert_eq!(
                shown.column(c).unwrap().to_vec(),
                rig.column(c, 0).unwrap().to_vec(),
                "{adapter}: {c}"
            );
        }
        assert_eq!(
            bowden_wasm::recording_csv(&rows, "fresh").unwrap(),
            rig.csv()
        );
        assert!(message(bowden_wasm::recording_csv(&rows, "late"))
            .starts_with("angle read `late` is not one; allowed: fresh, reply"));
    }
}

#[wasm_bindgen_test]
fn a_motor_that_stops_replying_ends_the_run_on_a_fault() {
    let mut rig = Rig::new("v=1", "slcan", 1).unwrap();
    let mut device = VirtualRig::new("v=1", "slcan", 1).unwrap();
    let mut t = 0.0;
    rig.connect(t).unwrap();
    rig.arm(t).unwrap();
    for _ in 0..40 {
        t += 0.005;
        pump(&mut rig, &mut device, t);
    }
    rig.start(t).unwrap();
    device.drop_replies(50);
    for _ in 0..60 {
        t += 0.005;
        pump(&mut rig, &mut device, t);
    }
    assert_eq!(rig.state(), "idle");
    assert!(rig.stop_reason().unwrap_or_default().contains("watchdog"));
    assert!(rig.stop_is_fault());
}

/// The message of a handle's error, as the page shows it.
fn message<T>(result: Result<T, JsError>) -> String {
    let Err(err) = result else {
        panic!("expected an error");
    };
    js_sys::Error::from(JsValue::from(err)).message().into()
}

#[wasm_bindgen_test]
fn a_bad_adapter_motor_id_link_or_csv_is_an_error_that_names_it() {
    assert_eq!(
        message(Rig::new("v=1", "gs_usb", 1)),
        "`adapter`: `gs_usb` is not an option; allowed: slcan, usbcana, gsusb"
    );
    assert_eq!(
        message(VirtualRig::new("v=1", "slcan", 33)),
        "`motor_id`: 33 is out of range; allowed: whole numbers 1 to 32"
    );
    // The page's settings object is read by the rig table, by its keys.
    let settings = js_sys::Object::new();
    js_sys::Reflect::set(&settings, &"adapter".into(), &"usbcana".into()).unwrap();
    js_sys::Reflect::set(&settings, &"torque_limit_nm".into(), &JsValue::from(3.0)).unwrap();
    assert_eq!(
        message(Rig::with_options("v=1", settings.clone().into())),
        "`torque_limit_nm`: 3 is out of range; allowed: 0.01 to 2.5 N·m"
    );
    js_sys::Reflect::set(&settings, &"torque_limit_nm".into(), &"0.5".into()).unwrap();
    js_sys::Reflect::set(
        &settings,
        &"skip_input_timeout_check".into(),
        &JsValue::TRUE,
    )
    .unwrap();
    assert!(Rig::with_options("v=1", settings.into()).is_ok());
    assert_eq!(
        message(VirtualRig::new("v=1&phi_deg=9999", "slcan", 1)),
        "`phi_deg`: 9999 is out of range; allowed: 0 to 720 deg"
    );
    assert_eq!(
        message(Recording::from_csv("not,a,recording\n1,2,3\n")),
        format!("not a Bowden Lab rig recording: the first line that is not a `#` comment must be `{CSV_HEADER}`")
    );
    assert_eq!(
        message(Recording::from_csv(&format!("{CSV_HEADER}\n1,2,3\n"))),
        "line 2: expected 10 finite numbers separated by commas"
    );
    assert_eq!(
        message(Recording::from_rows(&[0.0; 11])),
        "11 values is not a whole number of 10-column rows"
    );
}

#[wasm_bindgen_test]
fn the_gs_usb_setup_configures_the_virtual_candlelight_and_the_rig_steps_to_sixty_degrees() {
    use bowden_wasm::GsUsbSetup;
    let mut rig = Rig::new("v=1", "gsusb", 1).unwrap();
    let mut device = VirtualRig::new("v=1", "gsusb", 1).unwrap();
    let interfaces = js_sys::JSON::parse(
        r#"[{"number":0,"class":255,"endpoints":[{"number":1,"direction":"in","type":"bulk"},{"number":2,"direction":"out","type":"bulk"}]}]"#,
    )
    .unwrap();
    let mut setup: GsUsbSetup = rig.gs_usb_setup(interfaces).unwrap();
    assert_eq!((setup.endpoint_in(), setup.endpoint_out()), (1, 2));
    let field = |t: &JsValue, k: &str| js_sys::Reflect::get(t, &k.into()).unwrap();
    let mut t = setup.first().unwrap();
    let mut requests = vec![];
    while !t.is_undefined() {
        let request = field(&t, "request").as_f64().unwrap() as u8;
        requests.push(request);
        let data: Vec<u8> = serde_wasm_bindgen::from_value(field(&t, "data")).unwrap();
        let length = field(&t, "length").as_f64().unwrap() as usize;
        let direction = field(&t, "direction").as_string().unwrap();
        let reply = device
            .control(&direction, request, &data, length, 0.0)
            .unwrap();
        t = setup.next("ok", Some(reply)).unwrap();
    }
    // HOST_FORMAT, DEVICE_CONFIG, BT_CONST, BITTIMING, MODE.
    assert_eq!(requests, [0, 5, 4, 1, 2]);
    assert!(setup
        .summary()
        .starts_with("1000000 bit/s, sample point 87.5 %"));
    assert_eq!(rig.out_transfer_len(), Some(20));
    let mut t = 0.0;
    rig.connect(t).unwrap();
    rig.arm(t).unwrap();
    for _ in 0..60 {
        t += 0.005;
        pump(&mut rig, &mut device, t);
    }
    assert_eq!(rig.state(), "armed");
    rig.start(t).unwrap();
    while rig.state() == "running" {
        t += 0.005;
        pump(&mut rig, &mut device, t);
    }
    assert_eq!(
        rig.stop_reason().as_deref(),
        Some("the experiment finished")
    );
    assert!(
        (device.angle_deg() - 60.0).abs() < 2.0,
        "{}",
        device.angle_deg()
    );
    // A claim refused by the OS names the Linux driver.
    assert!(GsUsbSetup::claim_refused("Unable to claim interface.").contains("gs_usb driver"));
}
