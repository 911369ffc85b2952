//! The session against the emulated gs_usb device: the set-up's control
//! transfers, then host frames both ways. A step to 60°, and every way the
//! device can fail ends with motor off.

mod common;

use bowden_core::Scenario;
use bowden_rig::gsusb::{BtConst, GsUsbError, Request, HOST_FRAME_LEN};
use bowden_rig::lk::{LkCommand, MotorId};
use bowden_rig::{
    AdapterKind, Bitrate, LinkFault, RigConfig, SessionState, StopReason, VirtualRig,
    VirtualRigConfig,
};
use common::{configure_gsusb as configure, Bench};

fn bench(rig: VirtualRigConfig) -> Bench {
    let scenario = Scenario::default();
    Bench::new(
        &scenario,
        RigConfig {
            adapter: AdapterKind::GsUsb,
            ..RigConfig::default()
        },
        VirtualRigConfig {
            adapter: AdapterKind::GsUsb,
            ..rig
        },
    )
}

fn motor_off_bulk() -> Vec<u8> {
    LkCommand::MotorOff
        .to_frame(MotorId::default())
        .data()
        .to_vec()
}

/// The CAN payloads of the host frames the session wrote from byte `from` on.
fn payloads_since(b: &Bench, from: usize) -> Vec<Vec<u8>> {
    b.written[from..]
        .chunks_exact(HOST_FRAME_LEN)
        .map(|hf| hf[12..20].to_vec())
        .collect()
}

#[test]
fn configures_then_steps_to_60_degrees_over_host_frames() {
    let mut b = bench(VirtualRigConfig::default());
    // Bench::new ran the set-up; a second one starts the channel again.
    let setup = configure(&mut b.rig, 0.0).unwrap();
    assert!(setup.is_started());
    assert_eq!(setup.bit_timing().unwrap().bitrate_bps, 1_000_000);
    assert!(b.rig.is_adapter_open());
    b.start();
    while b.session.state() == SessionState::Running {
        b.step();
    }
    assert_eq!(b.session.stop_reason(), Some(StopReason::Completed));
    let r = b.session.recording();
    let last = r.len() - 1;
    let error_deg = (r.theta_rad[last] - r.ref_rad[last]).to_degrees();
    assert!(error_deg.abs() < 2.0, "{error_deg}°");
    assert!((b.rig.angle_rad().to_degrees() - 60.0).abs() < 2.0);
    // Every write was whole host frames, and no echo was taken for a reply.
    assert_eq!(b.written.len() % HOST_FRAME_LEN, 0);
    let s = b.session.stats();
    assert_eq!((s.garbage_bytes, s.adapter_errors), (0, 0));
    assert!(s.replies > 500, "{s:?}");
    assert!(payloads_since(&b, 0).contains(&motor_off_bulk()));
    assert!(!b.rig.is_motor_on());
}

#[test]
fn the_same_run_as_through_slcan_bit_for_bit() {
    let scenario = Scenario::default();
    let mut slcan = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    let mut gs = bench(VirtualRigConfig::default());
    for b in [&mut slcan, &mut gs] {
        b.start();
        while b.session.state() == SessionState::Running {
            b.step();
        }
    }
    assert_eq!(
        slcan.session.recording().theta_rad,
        gs.session.recording().theta_rad
    );
}

#[test]
fn a_wrong_bus_bitrate_gives_ack_errors_and_a_stop_with_motor_off() {
    let mut b = bench(VirtualRigConfig {
        bus_bitrate: Bitrate::Kbps500,
        ..VirtualRigConfig::default()
    });
    b.session.connect(0.0).unwrap();
    b.session.arm(0.0).unwrap();
    b.pump();
    for _ in 0..10 {
        if b.session.state() == SessionState::Idle {
            break;
        }
        b.step();
    }
    assert_eq!(b.session.state(), SessionState::Idle);
    let Some(StopReason::BusError(e)) = b.session.stop_reason() else {
        panic!("{:?}", b.session.stop_reason());
    };
    assert!(e.to_string().contains("no acknowledgement"), "{e}");
    assert!(b
        .session
        .stop_reason()
        .unwrap()
        .to_string()
        .contains("the bitrate"));
    assert!(payloads_since(&b, 0).contains(&motor_off_bulk()));
}

#[test]
fn an_overflow_while_running_is_a_fault_with_motor_off() {
    let mut b = bench(VirtualRigConfig::default());
    b.start();
    for _ in 0..50 {
        b.step();
    }
    let k = b.written.len();
    b.rig.overflow();
    for _ in 0..10 {
        b.step();
    }
    assert_eq!(b.session.state(), SessionState::Idle);
    assert!(
        matches!(b.session.stop_reason(), Some(StopReason::BusError(e)) if e.to_string().contains("frames were lost"))
    );
    let after = payloads_since(&b, k);
    let off = after.iter().position(|p| *p == motor_off_bulk()).unwrap();
    assert!(
        after[off..].iter().all(|p| p[0] != 0xA1),
        "no torque after motor off"
    );
}

#[test]
fn a_stall_the_host_reports_stops_with_motor_off() {
    let mut b = bench(VirtualRigConfig::default());
    b.start();
    for _ in 0..20 {
        b.step();
    }
    let k = b.written.len();
    let fault = LinkFault::Stalled {
        endpoint: 1,
        inbound: true,
    };
    b.session.link_fault(fault, b.now);
    assert_eq!(b.session.state(), SessionState::Stopping);
    // The motor echoes motor off at once.
    b.pump();
    assert_eq!(b.session.state(), SessionState::Idle);
    assert_eq!(b.session.stop_reason(), Some(StopReason::LinkFault(fault)));
    assert_eq!(
        b.session.stop_reason().unwrap().to_string(),
        "the USB link to the adapter failed: endpoint 1 IN stalled (the halt was cleared)"
    );
    assert!(b.session.stop_reason().unwrap().is_fault());
    assert_eq!(payloads_since(&b, k)[0], motor_off_bulk());
}

#[test]
fn a_device_that_refuses_a_request_never_starts() {
    for request in [
        Request::HostFormat,
        Request::BtConst,
        Request::Bittiming,
        Request::Mode,
    ] {
        let mut rig = VirtualRig::new(
            &Scenario::default(),
            VirtualRigConfig {
                adapter: AdapterKind::GsUsb,
                ..VirtualRigConfig::default()
            },
        );
        rig.refuse_control(request);
        let err = configure(&mut rig, 0.0).unwrap_err();
        assert_eq!(
            err.to_string().split(" (").next().unwrap(),
            format!("the adapter refused the gs_usb request {}", request.name())
        );
        assert!(!rig.is_adapter_open());
    }
}

#[test]
fn a_device_whose_clock_cannot_make_1_mbit_is_refused_at_set_up() {
    let mut rig = VirtualRig::new(
        &Scenario::default(),
        VirtualRigConfig {
            adapter: AdapterKind::GsUsb,
            gsusb_bt_const: BtConst {
                fclk_can: 1_000_000,
                ..BtConst::CANDLELIGHT
            },
            ..VirtualRigConfig::default()
        },
    );
    let err = configure(&mut rig, 0.0).unwrap_err();
    assert!(
        matches!(err, GsUsbError::BitrateUnreachable { .. }),
        "{err}"
    );
    assert!(!rig.is_adapter_open());
}

#[test]
fn a_serial_rig_stalls_every_control_request() {
    let mut rig = VirtualRig::new(&Scenario::default(), VirtualRigConfig::default());
    assert!(configure(&mut rig, 0.0).is_err());
}

#[test]
fn an_adapter_that_stops_echoing_stops_the_run_after_ten_frames_with_only_motor_off_after() {
    let mut b = bench(VirtualRigConfig::default());
    b.start();
    for _ in 0..20 {
        b.step();
    }
    assert_eq!(
        b.session.tx_in_flight(),
        0,
        "a healthy bus echoes every frame"
    );
    // From here the adapter's echoes are lost (the motor's replies still
    // come): frames pile up in it unechoed.
    let from = b.written.len();
    for _ in 0..12 {
        b.now += b.h;
        b.session.tick(b.now);
        while let Some(bytes) = b.session.poll_output() {
            b.written.extend_from_slice(&bytes);
            b.rig.receive(&bytes, b.now);
        }
        if let Some(back) = b.rig.poll_output() {
            let replies: Vec<u8> = back
                .chunks_exact(HOST_FRAME_LEN)
                .filter(|hf| hf[..4] == [0xFF; 4])
                .flatten()
                .copied()
                .collect();
            b.session.receive(&replies, b.now);
        }
        if b.session.state() != SessionState::Running {
            break;
        }
    }
    assert_eq!(
        b.session.stop_reason(),
        Some(StopReason::LinkFault(LinkFault::Backlog { frames: 10 }))
    );
    let sent = payloads_since(&b, from);
    let first_off = sent
        .iter()
        .position(|p| *p == motor_off_bulk())
        .expect("motor off went out");
    assert!(first_off <= 10, "{first_off} frames before motor off");
    assert!(
        sent[first_off..].iter().all(|p| *p == motor_off_bulk()),
        "only motor off after the fault"
    );
}
