//! Proptest strategies for frames and wire values.
#![cfg(not(target_arch = "wasm32"))]

use bowden_rig::slcan::{AdapterEvent, HostCommand, SlcanBitrate, SlcanStatus};
use bowden_rig::usbcana::{FrameType, Mode, Settings, UsbCanAMessage};
use bowden_rig::{Bitrate, CanFrame, ExtendedId, Id, StandardId};
use proptest::prelude::*;

pub fn id() -> impl Strategy<Value = Id> {
    prop_oneof![
        (0..=0x7FFu16).prop_map(|r| Id::from(StandardId::new(r).unwrap())),
        (0..=0x1FFF_FFFFu32).prop_map(|r| Id::from(ExtendedId::new(r).unwrap())),
    ]
}

pub fn frame() -> impl Strategy<Value = CanFrame> {
    (
        id(),
        any::<bool>(),
        proptest::collection::vec(any::<u8>(), 0..=8),
        0..=8usize,
    )
        .prop_map(|(id, remote, data, dlc)| {
            if remote {
                CanFrame::new_remote(id, dlc).unwrap()
            } else {
                CanFrame::new(id, &data).unwrap()
            }
        })
}

/// What the rig carries: standard data frames with eight bytes.
pub fn lk_frame() -> impl Strategy<Value = CanFrame> {
    (0..=0x7FFu16, any::<[u8; 8]>())
        .prop_map(|(id, data)| CanFrame::from_array(StandardId::new(id).unwrap(), data))
}

pub fn host_command() -> impl Strategy<Value = HostCommand> {
    prop_oneof![
        (0..=8u8).prop_map(|c| HostCommand::Bitrate(SlcanBitrate::from_code(c).unwrap())),
        Just(HostCommand::Open),
        Just(HostCommand::ListenOnly),
        Just(HostCommand::Close),
        frame().prop_map(HostCommand::Transmit),
        Just(HostCommand::Version),
        Just(HostCommand::Status),
        any::<bool>().prop_map(HostCommand::Timestamps),
        Just(HostCommand::Empty),
    ]
}

pub fn adapter_event() -> impl Strategy<Value = AdapterEvent> {
    prop_oneof![
        (frame(), proptest::option::of(any::<u16>())).prop_map(|(frame, timestamp_ms)| {
            AdapterEvent::Frame {
                frame,
                timestamp_ms,
            }
        }),
        Just(AdapterEvent::Ack),
        any::<bool>().prop_map(|extended| AdapterEvent::TransmitAck { extended }),
        Just(AdapterEvent::Error),
        (any::<u8>(), any::<u8>())
            .prop_map(|(hardware, software)| AdapterEvent::Version { hardware, software }),
        any::<u8>().prop_map(|s| AdapterEvent::Status(SlcanStatus(s))),
    ]
}

pub fn settings() -> impl Strategy<Value = Settings> {
    (
        proptest::sample::select(Bitrate::ALL.to_vec()),
        any::<bool>(),
        any::<[u8; 4]>(),
        any::<[u8; 4]>(),
        proptest::sample::select(vec![
            Mode::Normal,
            Mode::Loopback,
            Mode::Silent,
            Mode::LoopbackSilent,
        ]),
    )
        .prop_map(|(bitrate, ext, filter, mask, mode)| Settings {
            bitrate,
            frame_type: if ext {
                FrameType::Extended
            } else {
                FrameType::Standard
            },
            filter,
            mask,
            mode,
        })
}

pub fn usbcana_message() -> impl Strategy<Value = UsbCanAMessage> {
    prop_oneof![
        4 => frame().prop_map(UsbCanAMessage::Frame),
        1 => settings().prop_map(UsbCanAMessage::Settings),
        1 => (any::<u8>(), any::<u8>())
            .prop_map(|(rx_errors, tx_errors)| UsbCanAMessage::Status { rx_errors, tx_errors }),
    ]
}

/// Chunk sizes to cut a stream into.
pub fn chunks() -> impl Strategy<Value = Vec<usize>> {
    proptest::collection::vec(1..40usize, 1..30)
}

/// Feeds `bytes` to `decode` in pieces of the sizes in `sizes` (cycled).
pub fn feed<T>(bytes: &[u8], sizes: &[usize], mut decode: impl FnMut(&[u8]) -> Vec<T>) -> Vec<T> {
    let mut out = Vec::new();
    let mut rest = bytes;
    let mut i = 0;
    while !rest.is_empty() {
        let n = sizes
            .get(i % sizes.len().max(1))
            .copied()
            .unwrap_or(1)
            .min(rest.len());
        let (piece, tail) = rest.split_at(n);
        out.extend(decode(piece));
        rest = tail;
        i += 1;
    }
    out
}
