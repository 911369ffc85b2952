//! The gs_usb codec against the byte layouts of the Linux driver,
//! drivers/net/can/usb/gs_usb.c: each vector is written field by field from
//! the struct it names (all `__le32` little-endian, `u8` as they stand).

use bowden_rig::gsusb::{
    BtConst, CanError, ControlOutcome, ControlTransfer, DeviceBittiming, DeviceConfig, DeviceMode,
    Direction, GsUsbError, GsUsbEvent, GsUsbHost, GsUsbInterface, GsUsbSetup, HostConfig,
    HostFrame, Request, FLAG_OVERFLOW, MAX_TX_IN_FLIGHT,
};
use bowden_rig::{AdapterKind, Bitrate, CanFrame, ExtendedId, HostAdapter, LinkEvent, StandardId};

fn frame(id: u16, data: &[u8]) -> CanFrame {
    CanFrame::new(StandardId::new(id).unwrap(), data).unwrap()
}

#[test]
fn gs_host_config_is_the_byte_order_0x0000beef() {
    // struct gs_host_config { __le32 byte_order; } = 0x0000beef
    assert_eq!(HostConfig::default().encode(), [0xEF, 0xBE, 0x00, 0x00]);
    assert_eq!(
        HostConfig::decode(&[0xEF, 0xBE, 0, 0]).unwrap(),
        HostConfig::default()
    );
}

#[test]
fn gs_device_config_has_three_reserved_bytes_then_icount_and_two_versions() {
    // struct gs_device_config { u8 reserved1, reserved2, reserved3; u8 icount;
    //                           __le32 sw_version; __le32 hw_version; }
    let bytes = [0, 0, 0, 1, 0x02, 0, 0, 0, 0x01, 0, 0, 0];
    let c = DeviceConfig::decode(&bytes).unwrap();
    assert_eq!((c.icount, c.sw_version, c.hw_version), (1, 2, 1));
    assert_eq!(c.encode(), bytes);
    let short = DeviceConfig::decode(&bytes[..11]).unwrap_err();
    assert_eq!(
        short,
        GsUsbError::ShortReply {
            request: Request::DeviceConfig,
            expected: 12,
            got: 11
        }
    );
}

#[test]
fn gs_device_bt_const_is_ten_le32_in_the_kernels_order() {
    // struct gs_device_bt_const { feature, fclk_can, tseg1_min, tseg1_max,
    //   tseg2_min, tseg2_max, sjw_max, brp_min, brp_max, brp_inc } (__le32 each)
    let mut bytes = Vec::new();
    for w in [0x13u32, 48_000_000, 1, 16, 1, 8, 4, 1, 1024, 1] {
        bytes.extend_from_slice(&w.to_le_bytes());
    }
    assert_eq!(&bytes[4..8], [0x00, 0x6C, 0xDC, 0x02]); // 48 000 000
    let c = BtConst::decode(&bytes).unwrap();
    assert_eq!(
        c,
        BtConst {
            feature: 0x13,
            ..BtConst::CANDLELIGHT
        }
    );
    assert_eq!(c.encode().as_slice(), bytes.as_slice());
    assert!(BtConst::decode(&bytes[..39]).is_err());
}

#[test]
fn gs_device_bittiming_and_gs_device_mode_are_le32_fields() {
    // struct gs_device_bittiming { prop_seg, phase_seg1, phase_seg2, sjw, brp }
    let t = DeviceBittiming {
        prop_seg: 6,
        phase_seg1: 7,
        phase_seg2: 2,
        sjw: 1,
        brp: 3,
    };
    assert_eq!(
        t.encode(),
        [6, 0, 0, 0, 7, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 3, 0, 0, 0]
    );
    // struct gs_device_mode { __le32 mode; __le32 flags; }: GS_CAN_MODE_START = 1
    let start = DeviceMode { mode: 1, flags: 0 };
    assert_eq!(start.encode(), [1, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(DeviceMode::decode(&start.encode()).unwrap(), start);
}

#[test]
fn gs_host_frame_with_classic_can_is_twenty_bytes_and_flags_the_id() {
    // struct gs_host_frame { u32 echo_id; __le32 can_id; u8 can_dlc, channel,
    //   flags, reserved; struct classic_can { u8 data[8]; } }
    let mut host = GsUsbHost::new();
    let torque = frame(0x141, &[0xA1, 0, 0, 0, 0x32, 0, 0, 0]);
    assert_eq!(
        host.encode(&torque),
        [
            0, 0, 0, 0, // echo_id 0
            0x41, 0x01, 0, 0, // can_id 0x141
            8, 0, 0, 0, // can_dlc, channel, flags, reserved
            0xA1, 0, 0, 0, 0x32, 0, 0, 0, // classic_can.data
        ]
    );
    // CAN_EFF_FLAG 0x80000000 for an extended id, CAN_RTR_FLAG 0x40000000 for RTR.
    let ext = CanFrame::new(ExtendedId::new(0x1234_5678).unwrap(), &[1]).unwrap();
    let bytes = host.encode(&ext);
    assert_eq!(&bytes[..9], [1, 0, 0, 0, 0x78, 0x56, 0x34, 0x92, 1]);
    let rtr = CanFrame::new_remote(StandardId::new(0x7FF).unwrap(), 2).unwrap();
    let bytes = HostFrame::received(&rtr).encode();
    assert_eq!(
        &bytes[..9],
        [0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x07, 0, 0x40, 2]
    );
    assert_eq!(HostFrame::decode(&bytes).unwrap().to_frame().unwrap(), rtr);
    // classic_can_ts: the timestamp_us after the data, 24 bytes.
    let mut ts = HostFrame::received(&torque);
    ts.timestamp_us = Some(0x0102_0304);
    let bytes = ts.encode();
    assert_eq!(bytes.len(), 24);
    assert_eq!(&bytes[20..], [4, 3, 2, 1]);
    assert_eq!(HostFrame::decode(&bytes).unwrap(), ts);
}

#[test]
fn echo_ids_go_round_ten_and_each_echo_is_taken_once() {
    let mut host = GsUsbHost::new();
    let off = frame(0x141, &[0x80, 0, 0, 0, 0, 0, 0, 0]);
    let sent: Vec<Vec<u8>> = (0..12).map(|_| host.encode(&off)).collect();
    let ids: Vec<u8> = sent.iter().map(|b| b[0]).collect();
    assert_eq!(ids, [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 1]);
    assert_eq!(host.in_flight(), MAX_TX_IN_FLIGHT);
    assert_eq!(host.decode(&sent[3]), [GsUsbEvent::Echo { echo_id: 3 }]);
    // The same echo again, and one beyond the ten, are the kernel's
    // "Unexpected unused echo id" / "out of range echo id".
    let again = host.decode(&sent[3]);
    assert!(matches!(again[..], [GsUsbEvent::Garbage(g)] if g.bytes == 20));
    let mut bad = sent[0].clone();
    bad[0] = 10;
    assert!(matches!(host.decode(&bad)[..], [GsUsbEvent::Garbage(_)]));
}

#[test]
fn a_tx_echo_is_an_ack_to_the_session_never_a_motor_reply() {
    let mut adapter = HostAdapter::new(AdapterKind::GsUsb);
    let run = frame(0x141, &[0x88, 0, 0, 0, 0, 0, 0, 0]);
    let out = adapter.frame_bytes(&run);
    assert_eq!(adapter.out_transfer_len(), Some(20));
    assert_eq!(adapter.decode(&out), [LinkEvent::Ack]);
    let reply = HostFrame::received(&frame(0x181, &[0x88, 0, 0, 0, 0, 0, 0, 0])).encode();
    assert_eq!(
        adapter.decode(&reply),
        [LinkEvent::Frame(frame(0x181, &[0x88, 0, 0, 0, 0, 0, 0, 0]))]
    );
    assert!(adapter.open_bytes(Bitrate::Mbps1).is_empty());
    assert_eq!(adapter.open_replies(), 0);
}

#[test]
fn can_err_flag_frames_and_gs_can_flag_overflow_become_bus_errors() {
    let mut adapter = HostAdapter::new(AdapterKind::GsUsb);
    // can_id = CAN_ERR_FLAG (0x20000000) | CAN_ERR_ACK (0x20) | CAN_ERR_CNT (0x200),
    // can_dlc = CAN_ERR_DLC (8), data[6] = tx error counter.
    let bytes = [
        0xFF, 0xFF, 0xFF, 0xFF, 0x20, 0x02, 0x00, 0x20, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 24, 0,
    ];
    let [LinkEvent::BusError(e)] = adapter.decode(&bytes)[..] else {
        panic!("{:?}", adapter.decode(&bytes));
    };
    assert_eq!(e.class, CanError::ACK | CanError::CNT);
    assert_eq!(e.tx_errors, 24);
    assert!(e.is_fault());
    assert!(e
        .to_string()
        .starts_with("no acknowledgement (error counters: tx 24, rx 0)"));
    // GS_CAN_FLAG_OVERFLOW on a good frame: the frame, then the overflow as
    // the driver reports it (CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW).
    let mut hf = HostFrame::received(&frame(0x181, &[0x9C, 0, 0, 0, 0, 0, 0, 0]));
    hf.flags = FLAG_OVERFLOW;
    let events = adapter.decode(&hf.encode());
    assert!(matches!(events[0], LinkEvent::Frame(_)));
    assert_eq!(events[1], LinkEvent::BusError(CanError::RX_OVERFLOW));
    assert!(CanError::RX_OVERFLOW
        .to_string()
        .contains("frames were lost"));
}

#[test]
fn bytes_from_the_device_never_panic_and_short_tails_are_garbage() {
    let mut host = GsUsbHost::new();
    let mut seed = 0x1234_5678u32;
    for len in 0..200 {
        let bytes: Vec<u8> = (0..len)
            .map(|_| {
                seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                (seed >> 16) as u8
            })
            .collect();
        let events = host.decode(&bytes);
        let skipped: usize = events
            .iter()
            .map(|e| match e {
                GsUsbEvent::Garbage(g) => g.bytes,
                _ => 0,
            })
            .sum();
        assert!(skipped <= len);
        if len % 20 != 0 {
            assert!(matches!(events.last(), Some(GsUsbEvent::Garbage(g)) if g.bytes == len % 20));
        }
    }
}

fn interface() -> GsUsbInterface {
    GsUsbInterface {
        number: 0,
        endpoint_in: 1,
        endpoint_out: 2,
    }
}

#[test]
fn the_setup_sends_the_kernels_requests_with_its_values_and_indices() {
    let mut setup = GsUsbSetup::new(interface(), Bitrate::Mbps1);
    let first = setup.first();
    // gs_usb_probe: HOST_FORMAT, USB_DIR_OUT | USB_TYPE_VENDOR | USB_RECIP_INTERFACE,
    // value 1, index bInterfaceNumber.
    assert_eq!(
        (
            first.request_type(),
            first.request as u8,
            first.value,
            first.index
        ),
        (0x41, 0, 1, 0)
    );
    assert_eq!(first.data, [0xEF, 0xBE, 0, 0]);
    let dc = setup.next(ControlOutcome::Done(&[])).unwrap().unwrap();
    assert_eq!(
        (
            dc.request_type(),
            dc.request as u8,
            dc.value,
            dc.index,
            dc.length
        ),
        (0xC1, 5, 1, 0, 12)
    );
    let bt = setup
        .next(ControlOutcome::Done(&DeviceConfig::default().encode()))
        .unwrap()
        .unwrap();
    // gs_make_candev: BT_CONST, value = channel, index 0.
    assert_eq!(
        (bt.request as u8, bt.value, bt.index, bt.length),
        (4, 0, 0, 40)
    );
    let timing = setup
        .next(ControlOutcome::Done(&BtConst::CANDLELIGHT.encode()))
        .unwrap()
        .unwrap();
    assert_eq!(
        timing,
        ControlTransfer {
            direction: Direction::Out,
            request: Request::Bittiming,
            value: 0,
            index: 0,
            data: vec![6, 0, 0, 0, 7, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 3, 0, 0, 0],
            length: 0,
        }
    );
    let mode = setup.next(ControlOutcome::Done(&[])).unwrap().unwrap();
    assert_eq!(
        (mode.request as u8, mode.data.as_slice()),
        (2, &[1, 0, 0, 0, 0, 0, 0, 0][..])
    );
    assert!(!setup.is_started());
    assert_eq!(setup.next(ControlOutcome::Done(&[])).unwrap(), None);
    assert!(setup.is_started());
    // gs_can_close: MODE with GS_CAN_MODE_RESET.
    assert_eq!(setup.reset().data, [0, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(
        setup.next(ControlOutcome::Done(&[])),
        Err(GsUsbError::Finished)
    );
}

#[test]
fn a_device_that_refuses_or_answers_short_is_told_apart_in_words() {
    let mut setup = GsUsbSetup::new(interface(), Bitrate::Mbps1);
    let err = setup.next(ControlOutcome::Failed("stall")).unwrap_err();
    assert!(
        err.to_string()
            .contains("refused the gs_usb request HOST_FORMAT (stall)"),
        "{err}"
    );
    // Nothing after a failure.
    assert_eq!(
        setup.next(ControlOutcome::Done(&[])),
        Err(GsUsbError::Finished)
    );

    let mut setup = GsUsbSetup::new(interface(), Bitrate::Mbps1);
    setup.next(ControlOutcome::Done(&[])).unwrap();
    let err = setup.next(ControlOutcome::Done(&[1, 2, 3])).unwrap_err();
    assert!(
        err.to_string()
            .contains("DEVICE_CONFIG with 3 bytes where gs_usb has 12"),
        "{err}"
    );

    let mut setup = GsUsbSetup::new(interface(), Bitrate::Mbps1);
    setup.next(ControlOutcome::Done(&[])).unwrap();
    let many = DeviceConfig {
        icount: 5,
        ..DeviceConfig::default()
    };
    let err = setup
        .next(ControlOutcome::Done(&many.encode()))
        .unwrap_err();
    assert_eq!(err, GsUsbError::TooManyChannels { channels: 6 });
}

#[test]
fn a_clock_that_cannot_make_the_bitrate_is_refused_before_anything_starts() {
    let mut setup = GsUsbSetup::new(interface(), Bitrate::Mbps1);
    setup.next(ControlOutcome::Done(&[])).unwrap();
    setup
        .next(ControlOutcome::Done(&DeviceConfig::default().encode()))
        .unwrap();
    let slow = BtConst {
        fclk_can: 1_000_000,
        ..BtConst::CANDLELIGHT
    };
    let err = setup
        .next(ControlOutcome::Done(&slow.encode()))
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("1.000 MHz CAN clock cannot make 1 Mbit/s"),
        "{err}"
    );
    assert!(!setup.is_started());
    let zero = BtConst {
        brp_inc: 0,
        ..BtConst::CANDLELIGHT
    };
    let mut setup = GsUsbSetup::new(interface(), Bitrate::Mbps1);
    setup.next(ControlOutcome::Done(&[])).unwrap();
    setup
        .next(ControlOutcome::Done(&DeviceConfig::default().encode()))
        .unwrap();
    assert_eq!(
        setup.next(ControlOutcome::Done(&zero.encode())),
        Err(GsUsbError::BadLimits)
    );
}

#[test]
fn a_claim_the_os_refuses_names_the_linux_driver() {
    let err = GsUsbError::ClaimRefused {
        detail: "Unable to claim interface.".into(),
    };
    let text = err.to_string();
    assert!(text.contains("Unable to claim interface."), "{text}");
    assert!(
        text.contains("On Linux the kernel's gs_usb driver holds it: unbind it"),
        "{text}"
    );
}
