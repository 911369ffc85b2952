//! The worker's handles under Node: a `Rig` and a `VirtualRig` wired back to
//! back, as the page's virtual-rig mode runs them, step to 60°.
#![cfg(target_arch = "wasm32")]

use bowden_wasm::{Recording, Rig, VirtualRig};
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
        for _ in 0..20 {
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
    }
}

#[wasm_bindgen_test]
fn a_motor_that_stops_replying_ends_the_run_on_a_fault() {
    let mut rig = Rig::new("v=1", "slcan", 1).unwrap();
    let mut device = VirtualRig::new("v=1", "slcan", 1).unwrap();
    let mut t = 0.0;
    rig.connect(t).unwrap();
    rig.arm(t).unwrap();
    for _ in 0..20 {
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

#[wasm_bindgen_test]
fn a_bad_adapter_or_motor_id_is_an_error_not_a_panic() {
    assert!(Rig::new("v=1", "gs_usb", 1).is_err());
    assert!(Rig::new("v=1", "slcan", 33).is_err());
    assert!(VirtualRig::new("v=1&phi_deg=9999", "slcan", 1).is_err());
    assert!(Recording::from_csv("not,a,recording\n1,2,3\n").is_err());
}
