//! SLCAN: whatever a host or an adapter encodes decodes back to the same
//! value, in any chunking; and the byte forms match the protocol text.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use bowden_rig::slcan::{
    AdapterEvent, HostCommand, SlcanAdapterDecoder, SlcanBitrate, SlcanError, SlcanHostDecoder,
    SlcanStatus,
};
use bowden_rig::{Bitrate, CanFrame, ExtendedId, StandardId};
use common::arb;
use proptest::prelude::*;

fn std_frame(id: u16, data: &[u8]) -> CanFrame {
    CanFrame::new(StandardId::new(id).unwrap(), data).unwrap()
}

proptest! {
    #[test]
    fn host_commands_round_trip_in_any_chunking(
        commands in proptest::collection::vec(arb::host_command(), 0..20),
        sizes in arb::chunks(),
    ) {
        let bytes: Vec<u8> = commands.iter().flat_map(HostCommand::encode).collect();
        let mut d = SlcanHostDecoder::new();
        let decoded = arb::feed(&bytes, &sizes, |b| d.decode(b));
        let expected: Vec<_> = commands.into_iter().map(Ok).collect();
        prop_assert_eq!(decoded, expected);
    }

    #[test]
    fn adapter_events_round_trip_in_any_chunking(
        events in proptest::collection::vec(arb::adapter_event(), 0..20),
        sizes in arb::chunks(),
    ) {
        let bytes: Vec<u8> = events.iter().flat_map(AdapterEvent::encode).collect();
        let mut d = SlcanAdapterDecoder::new();
        let decoded = arb::feed(&bytes, &sizes, |b| d.decode(b));
        let expected: Vec<_> = events.into_iter().map(Ok).collect();
        prop_assert_eq!(decoded, expected);
    }

    #[test]
    fn lowercase_hex_reads_the_same(frame in arb::frame()) {
        let upper = HostCommand::Transmit(frame).encode();
        // Only the hex digits change case; the command letter must not.
        let (kind, rest) = upper.split_first().unwrap();
        let mut lower = vec![*kind];
        lower.extend(rest.iter().map(u8::to_ascii_lowercase));
        let mut d = SlcanHostDecoder::new();
        prop_assert_eq!(d.decode(&lower), vec![Ok(HostCommand::Transmit(frame))]);
    }
}

#[test]
fn encodes_the_documented_lines() {
    let torque = std_frame(0x141, &[0xA1, 0, 0, 0, 0x32, 0, 0, 0]);
    let cases: &[(HostCommand, &[u8])] = &[
        (HostCommand::Transmit(torque), b"t1418A100000032000000\r"),
        (
            HostCommand::Bitrate(SlcanBitrate::new(Bitrate::Mbps1).unwrap()),
            b"S8\r",
        ),
        (
            HostCommand::Bitrate(SlcanBitrate::new(Bitrate::Kbps10).unwrap()),
            b"S0\r",
        ),
        (HostCommand::Open, b"O\r"),
        (HostCommand::ListenOnly, b"L\r"),
        (HostCommand::Close, b"C\r"),
        (HostCommand::Version, b"V\r"),
        (HostCommand::Status, b"F\r"),
        (HostCommand::Timestamps(true), b"Z1\r"),
        (HostCommand::Empty, b"\r"),
        (
            HostCommand::Transmit(
                CanFrame::new_remote(StandardId::new(0x7FF).unwrap(), 2).unwrap(),
            ),
            b"r7FF2\r",
        ),
        (
            HostCommand::Transmit(
                CanFrame::new(ExtendedId::new(0x1ABC_DEF0).unwrap(), &[0xFF]).unwrap(),
            ),
            b"T1ABCDEF01FF\r",
        ),
        (
            HostCommand::Transmit(CanFrame::new_remote(ExtendedId::new(5).unwrap(), 8).unwrap()),
            b"R000000058\r",
        ),
    ];
    for (command, bytes) in cases {
        assert_eq!(command.encode(), *bytes, "{command:?}");
    }
}

#[test]
fn python_can_open_sequence_decodes_cleanly() {
    // Captured from python-can 4.6.1 against a pty: C, S8, an empty data
    // bitrate, O twice.
    let mut d = SlcanHostDecoder::new();
    let s8 = SlcanBitrate::new(Bitrate::Mbps1).unwrap();
    assert_eq!(
        d.decode(b"C\rS8\r\rO\rO\rt1418A100000064000000\rC\r"),
        [
            Ok(HostCommand::Close),
            Ok(HostCommand::Bitrate(s8)),
            Ok(HostCommand::Empty),
            Ok(HostCommand::Open),
            Ok(HostCommand::Open),
            Ok(HostCommand::Transmit(std_frame(
                0x141,
                &[0xA1, 0, 0, 0, 0x64, 0, 0, 0]
            ))),
            Ok(HostCommand::Close),
        ]
    );
}

#[test]
fn adapter_replies_decode() {
    let mut d = SlcanAdapterDecoder::new();
    let frame = std_frame(0x181, &[0x88, 0, 0, 0, 0, 0, 0, 0]);
    let line = b"t18188800000000000000";
    let bytes = [
        &b"\rz\rZ\r\x07V1013\rF0A\r"[..],
        line,
        b"\r",
        line,
        b"EA5F\r",
    ]
    .concat();
    assert_eq!(
        d.decode(&bytes),
        [
            Ok(AdapterEvent::Ack),
            Ok(AdapterEvent::TransmitAck { extended: false }),
            Ok(AdapterEvent::TransmitAck { extended: true }),
            Ok(AdapterEvent::Error),
            Ok(AdapterEvent::Version {
                hardware: 0x10,
                software: 0x13
            }),
            Ok(AdapterEvent::Status(SlcanStatus(0x0A))),
            Ok(AdapterEvent::Frame {
                frame,
                timestamp_ms: None
            }),
            Ok(AdapterEvent::Frame {
                frame,
                timestamp_ms: Some(0xEA5F)
            }),
        ]
    );
}

#[test]
fn crlf_line_ends_are_accepted() {
    let mut d = SlcanHostDecoder::new();
    assert_eq!(
        d.decode(b"O\r\nC\r\n"),
        [Ok(HostCommand::Open), Ok(HostCommand::Close)]
    );
}

#[test]
fn bad_lines_name_the_problem() {
    let cases: &[(&[u8], SlcanError, &str)] = &[
        (
            b"S9\r",
            SlcanError::BadBitrate(b'9'),
            "S'9' is not a bitrate (S0–S8)",
        ),
        (
            b"Z2\r",
            SlcanError::BadTimestampMode(b'2'),
            "Z'2' is not a timestamp mode (Z0 or Z1)",
        ),
        (
            b"t8000\r",
            SlcanError::IdOutOfRange(0x800),
            "identifier 0x800 is out of range",
        ),
        (b"t1419\r", SlcanError::BadDlc(9), "DLC 9 is more than 8"),
        (
            b"t14G0\r",
            SlcanError::BadHex,
            "a character that should be a hex digit is not one",
        ),
        (
            b"t14182\r",
            SlcanError::BadLength {
                command: b't',
                len: 6,
            },
            "a 't' line cannot be 6 characters long",
        ),
        (
            b"OO\r",
            SlcanError::BadLength {
                command: b'O',
                len: 2,
            },
            "a 'O' line cannot be 2 characters long",
        ),
        (
            b"x\r",
            SlcanError::UnknownCommand(b'x'),
            "unknown command 'x'",
        ),
        // A host never sends timestamps.
        (
            b"t14100001\r",
            SlcanError::BadLength {
                command: b't',
                len: 9,
            },
            "a 't' line cannot be 9 characters long",
        ),
    ];
    for (bytes, error, message) in cases {
        let mut d = SlcanHostDecoder::new();
        let out = d.decode(bytes);
        let garbage = out[0].unwrap_err();
        assert_eq!(
            garbage.error,
            *error,
            "{:?}",
            String::from_utf8_lossy(bytes)
        );
        assert_eq!(garbage.bytes, bytes.len());
        assert_eq!(garbage.error.to_string(), *message);
    }
}
