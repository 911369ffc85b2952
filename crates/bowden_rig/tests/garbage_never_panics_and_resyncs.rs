//! Whatever bytes arrive, in whatever pieces, the decoders (and the session
//! and the virtual rig behind them) never panic, account for what they skip,
//! and decode the valid stream that follows.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use bowden_core::Scenario;
use bowden_rig::slcan::{
    AdapterEvent, HostCommand, SlcanAdapterDecoder, SlcanHostDecoder, MAX_LINE,
};
use bowden_rig::usbcana::{UsbCanADecoder, UsbCanAMessage};
use bowden_rig::{
    AdapterKind, HostAdapter, LinkEvent, RigConfig, RigSession, VirtualRig, VirtualRigConfig,
};
use common::arb;
use proptest::prelude::*;

fn garbage_bytes<T, E>(events: &[Result<T, bowden_rig::Garbage<E>>]) -> usize {
    events
        .iter()
        .filter_map(|e| e.as_ref().err())
        .map(|g| g.bytes)
        .sum()
}

proptest! {
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..3000), sizes in arb::chunks()) {
        let mut host = SlcanHostDecoder::new();
        let out = arb::feed(&bytes, &sizes, |b| host.decode(b));
        prop_assert!(garbage_bytes(&out) <= bytes.len());

        let mut adapter = SlcanAdapterDecoder::new();
        let out = arb::feed(&bytes, &sizes, |b| adapter.decode(b));
        prop_assert!(garbage_bytes(&out) <= bytes.len());

        let mut usb = UsbCanADecoder::new();
        let out = arb::feed(&bytes, &sizes, |b| usb.decode(b));
        prop_assert!(garbage_bytes(&out) <= bytes.len());

        for kind in [AdapterKind::Slcan, AdapterKind::UsbCanA] {
            let mut link = HostAdapter::new(kind);
            arb::feed(&bytes, &sizes, |b| link.decode(b));

            // A running session and a virtual rig swallow it too.
            let scenario = Scenario::default();
            let mut session = RigSession::new(&scenario, RigConfig { adapter: kind, ..RigConfig::default() }).unwrap();
            session.connect(0.0).unwrap();
            session.arm(0.0).unwrap();
            arb::feed(&bytes, &sizes, |b| { session.receive(b, 0.0); Vec::<()>::new() });
            session.tick(0.005);
            let mut rig = VirtualRig::new(&scenario, VirtualRigConfig { adapter: kind, ..VirtualRigConfig::default() });
            arb::feed(&bytes, &sizes, |b| { rig.receive(b, 0.001); Vec::<()>::new() });
        }
    }

    #[test]
    fn slcan_resyncs_at_the_next_cr(
        garbage in proptest::collection::vec(any::<u8>(), 0..300),
        commands in proptest::collection::vec(arb::host_command(), 1..10),
        events in proptest::collection::vec(arb::adapter_event(), 1..10),
        sizes in arb::chunks(),
    ) {
        let mut stream = garbage.clone();
        stream.push(b'\r');
        stream.extend(commands.iter().flat_map(HostCommand::encode));
        let mut d = SlcanHostDecoder::new();
        let out = arb::feed(&stream, &sizes, |b| d.decode(b));
        let tail: Vec<_> = commands.iter().copied().map(Ok).collect();
        prop_assert!(out.ends_with(&tail), "{:?}", out);

        let mut stream = garbage;
        stream.push(b'\r');
        stream.extend(events.iter().flat_map(AdapterEvent::encode));
        let mut d = SlcanAdapterDecoder::new();
        let out = arb::feed(&stream, &sizes, |b| d.decode(b));
        let tail: Vec<_> = events.iter().copied().map(Ok).collect();
        prop_assert!(out.ends_with(&tail), "{:?}", out);
    }

    #[test]
    fn slcan_truncated_lines_cost_only_themselves(
        command in arb::host_command(),
        cut in 0..30usize,
        commands in proptest::collection::vec(arb::host_command(), 1..10),
    ) {
        let whole = command.encode();
        let truncated = &whole[..cut.min(whole.len() - 1)];
        let mut stream = truncated.to_vec();
        // The line is cut, and the next begins on a fresh CR.
        stream.push(b'\r');
        stream.extend(commands.iter().flat_map(HostCommand::encode));
        let mut d = SlcanHostDecoder::new();
        let out = d.decode(&stream);
        let tail: Vec<_> = commands.iter().copied().map(Ok).collect();
        prop_assert!(out.ends_with(&tail));
        prop_assert!(out.len() <= tail.len() + 1);
    }

    #[test]
    fn usbcana_garbage_without_a_start_byte_costs_nothing(
        garbage in proptest::collection::vec(any::<u8>().prop_filter("no start byte", |b| *b != 0xAA), 1..300),
        messages in proptest::collection::vec(arb::usbcana_message(), 1..10),
        sizes in arb::chunks(),
    ) {
        let mut stream = garbage.clone();
        stream.extend(messages.iter().flat_map(UsbCanAMessage::encode));
        let mut d = UsbCanADecoder::new();
        let out = arb::feed(&stream, &sizes, |b| d.decode(b));
        prop_assert_eq!(garbage_bytes(&out), garbage.len());
        let tail: Vec<_> = messages.into_iter().map(Ok).collect();
        prop_assert_eq!(&out[1..], &tail[..]);
    }

    #[test]
    fn usbcana_recovers_after_any_garbage_or_a_truncated_packet(
        garbage in proptest::collection::vec(any::<u8>(), 0..300),
        truncated in arb::usbcana_message(),
        cut in 1..19usize,
        frames in proptest::collection::vec(arb::lk_frame(), 3..8),
        sizes in arb::chunks(),
    ) {
        let mut stream = garbage;
        let t = truncated.encode();
        stream.extend(&t[..cut.min(t.len() - 1)]);
        stream.extend(frames.iter().flat_map(|f| UsbCanAMessage::Frame(*f).encode()));
        let mut d = UsbCanADecoder::new();
        let out = arb::feed(&stream, &sizes, |b| d.decode(b));
        // A false start can swallow at most 20 bytes, less than two 13-byte
        // frames: everything after the first two comes through.
        let tail: Vec<_> = frames[2..].iter().map(|f| Ok(UsbCanAMessage::Frame(*f))).collect();
        prop_assert!(out.ends_with(&tail), "{:?}", out);
    }
}

#[test]
fn an_endless_line_is_reported_in_bounded_pieces() {
    let mut d = SlcanAdapterDecoder::new();
    let mut reported = 0;
    for _ in 0..100 {
        for g in d.decode(&[b'x'; 1000]) {
            let g = g.unwrap_err();
            assert!(g.bytes <= 1024);
            reported += g.bytes;
        }
    }
    // Everything past the first line's worth is reported as it goes.
    assert!(reported >= 100 * 1000 - 1024 - MAX_LINE, "{reported}");
    let line = b"t18188800000000000000\r";
    let out = d.decode(&[&b"\r"[..], line].concat());
    assert!(matches!(out.last(), Some(Ok(AdapterEvent::Frame { .. }))));
}

#[test]
fn usbcana_noise_is_reported_in_bounded_pieces() {
    let mut d = UsbCanADecoder::new();
    let mut reported = 0;
    for _ in 0..100 {
        for g in d.decode(&[0x00; 1000]) {
            let g = g.unwrap_err();
            assert!(g.bytes <= 1024);
            reported += g.bytes;
        }
    }
    assert!(reported >= 100 * 1000 - 1024);
}

#[test]
fn a_bel_cuts_a_partial_line() {
    let mut link = HostAdapter::new(AdapterKind::Slcan);
    assert_eq!(
        link.decode(b"t14\x07\r"),
        [
            LinkEvent::Garbage { bytes: 3 },
            LinkEvent::Error,
            LinkEvent::Ack
        ]
    );
}
