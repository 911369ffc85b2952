//! USB-CAN-A: every packet encodes and decodes back to itself in any
//! chunking, and the bytes match python-can 4.6.1's `seeedstudio` interface.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use bowden_rig::usbcana::{
    checksum, encode_frame, Mode, Settings, UsbCanADecoder, UsbCanAError, UsbCanAMessage,
};
use bowden_rig::{Bitrate, CanFrame, ExtendedId, StandardId};
use common::arb;
use proptest::prelude::*;

proptest! {
    #[test]
    fn packets_round_trip_in_any_chunking(
        messages in proptest::collection::vec(arb::usbcana_message(), 0..20),
        sizes in arb::chunks(),
    ) {
        let bytes: Vec<u8> = messages.iter().flat_map(UsbCanAMessage::encode).collect();
        let mut d = UsbCanADecoder::new();
        let decoded = arb::feed(&bytes, &sizes, |b| d.decode(b));
        let expected: Vec<_> = messages.into_iter().map(Ok).collect();
        prop_assert_eq!(decoded, expected);
    }
}

/// python-can's `SeeedBus.init_frame`, byte for byte: AA 55 12, speed,
/// frame type, filter×4, mask×4, mode, 01, 00×4, sum(bytes[2:]) & 0xFF.
fn python_can_init_frame(speed: u8, frame_type: u8, mode: u8) -> Vec<u8> {
    let mut m = vec![0xAA, 0x55, 0x12, speed, frame_type];
    m.extend([0; 4]);
    m.extend([0; 4]);
    m.push(mode);
    m.push(0x01);
    m.extend([0; 4]);
    let crc = m[2..].iter().map(|&b| u32::from(b)).sum::<u32>() & 0xFF;
    m.push(crc as u8);
    m
}

#[test]
fn settings_match_python_can() {
    for bitrate in Bitrate::ALL {
        for (mode, code) in [
            (Mode::Normal, 0),
            (Mode::Loopback, 1),
            (Mode::Silent, 2),
            (Mode::LoopbackSilent, 3),
        ] {
            let s = Settings {
                mode,
                ..Settings::new(bitrate)
            };
            let bytes = s.encode();
            assert_eq!(
                bytes.to_vec(),
                python_can_init_frame(bitrate.usbcana_code(), 1, code)
            );
            assert_eq!(checksum(&bytes), bytes[19]);
        }
    }
    // 1 Mbit/s, standard, normal: the session's open sequence.
    assert_eq!(
        Settings::new(Bitrate::Mbps1).encode(),
        [0xAA, 0x55, 0x12, 0x01, 0x01, 0, 0, 0, 0, 0, 0, 0, 0, 0x00, 0x01, 0, 0, 0, 0, 0x15]
    );
}

#[test]
fn data_frames_match_python_can() {
    // python-can `send`: AA, 0xC0 + (ext << 5) + (rtr << 4) + dlc, id LE, data, 55.
    let std = CanFrame::new(
        StandardId::new(0x141).unwrap(),
        &[0xA1, 0, 0, 0, 0x32, 0, 0, 0],
    )
    .unwrap();
    assert_eq!(
        encode_frame(&std),
        [0xAA, 0xC8, 0x41, 0x01, 0xA1, 0, 0, 0, 0x32, 0, 0, 0, 0x55]
    );
    let ext = CanFrame::new(ExtendedId::new(0x1234_5678).unwrap(), &[1, 2]).unwrap();
    assert_eq!(
        encode_frame(&ext),
        [0xAA, 0xE2, 0x78, 0x56, 0x34, 0x12, 1, 2, 0x55]
    );
    let rtr = CanFrame::new_remote(StandardId::new(0x7FF).unwrap(), 3).unwrap();
    assert_eq!(encode_frame(&rtr), [0xAA, 0xD3, 0xFF, 0x07, 0x55]);
}

#[test]
fn status_request_matches_python_can() {
    // python-can `status_frame`: AA 55 04, then 16 zeros, then the checksum 04.
    let mut expected = vec![0xAA, 0x55, 0x04];
    expected.extend([0; 16]);
    expected.push(0x04);
    let request = UsbCanAMessage::Status {
        rx_errors: 0,
        tx_errors: 0,
    };
    assert_eq!(request.encode(), expected);
}

#[test]
fn bad_packets_name_the_problem() {
    let mut bad_sum = Settings::new(Bitrate::Mbps1).encode();
    bad_sum[19] ^= 1;
    let mut bad_speed = Settings::new(Bitrate::Mbps1).encode();
    bad_speed[3] = 0x0D;
    bad_speed[19] = checksum(&bad_speed);
    let cases: &[(&[u8], UsbCanAError, &str)] = &[
        (
            &[0x00],
            UsbCanAError::Unsynced,
            "bytes before a start byte 0xAA",
        ),
        (
            &[0xAA, 0x12],
            UsbCanAError::BadType(0x12),
            "0x12 after 0xAA is not a packet type",
        ),
        (
            &[0xAA, 0xC9],
            UsbCanAError::BadDlc(9),
            "DLC 9 is more than 8",
        ),
        (
            &[0xAA, 0xC0, 0x41, 0x01, 0x56],
            UsbCanAError::BadTrailer(0x56),
            "a data frame ends with 0x56, not 0x55",
        ),
        (
            &[0xAA, 0xC0, 0x00, 0x08, 0x55],
            UsbCanAError::IdOutOfRange(0x800),
            "identifier 0x800 is out of range",
        ),
        (
            &bad_sum,
            UsbCanAError::BadChecksum {
                expected: 0x15,
                found: 0x14,
            },
            "checksum 0x14 should be 0x15",
        ),
        (
            &bad_speed,
            UsbCanAError::BadSettings(0x0D),
            "settings byte 0x0D is not a known code",
        ),
    ];
    for (bytes, error, message) in cases {
        let mut d = UsbCanADecoder::new();
        // A valid packet after the bad bytes reports them.
        let mut stream = bytes.to_vec();
        stream.extend(Settings::new(Bitrate::Kbps500).encode());
        let out = d.decode(&stream);
        let garbage = out[0].unwrap_err();
        assert_eq!(garbage.error, *error, "{bytes:02X?}");
        assert_eq!(garbage.error.to_string(), *message);
        assert_eq!(
            out.last(),
            Some(&Ok(UsbCanAMessage::Settings(Settings::new(
                Bitrate::Kbps500
            ))))
        );
    }
}

#[test]
fn a_frame_after_a_stray_fixed_start_decodes_when_its_last_byte_arrives() {
    // `AA 55` (and `AA 55 04`, a status packet's first three bytes) claim
    // 20 bytes; a whole data frame inside them is decoded at once, not when
    // five more bytes come.
    let frame = CanFrame::new(
        StandardId::new(0x141).unwrap(),
        &[0x9C, 1, 2, 3, 4, 5, 6, 7],
    )
    .unwrap();
    let packet = encode_frame(&frame);
    for stray in [
        &[0xAA, 0x55][..],
        &[0xAA, 0x55, 0x04],
        &[0x00, 0xAA, 0x55, 0x12, 0x0C],
    ] {
        let mut bytes = stray.to_vec();
        bytes.extend(&packet);
        // Whole, and byte by byte: the frame comes out with its last byte.
        let mut d = UsbCanADecoder::new();
        let events = d.decode(&bytes);
        assert_eq!(
            events.last(),
            Some(&Ok(UsbCanAMessage::Frame(frame))),
            "{stray:02X?}"
        );
        assert_eq!(events.len(), 2, "{events:?}");
        assert_eq!(events[0].as_ref().unwrap_err().bytes, stray.len());
        let mut d = UsbCanADecoder::new();
        for (i, b) in bytes.iter().enumerate() {
            let out = d.decode(&[*b]);
            let done = out.contains(&Ok(UsbCanAMessage::Frame(frame)));
            assert_eq!(
                done,
                i + 1 == bytes.len(),
                "{stray:02X?}: byte {i} of {}",
                bytes.len()
            );
        }
    }
}

#[test]
fn status_and_settings_packets_still_decode_after_the_frame_check() {
    let status = UsbCanAMessage::Status {
        rx_errors: 0xAA,
        tx_errors: 0xC8,
    };
    let settings = UsbCanAMessage::Settings(Settings::new(Bitrate::Mbps1));
    let mut bytes = status.encode();
    bytes.extend(settings.encode());
    let mut d = UsbCanADecoder::new();
    assert_eq!(d.decode(&bytes), vec![Ok(status), Ok(settings)]);
}
