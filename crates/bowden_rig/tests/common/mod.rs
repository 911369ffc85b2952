//! A session and a virtual rig wired back to back, and helpers shared by
//! the integration tests.
#![allow(dead_code)]

use bowden_core::Scenario;
use bowden_rig::lk::{LkCommand, LkReply, MotorId, ReplyIdBase, State1, State2};
use bowden_rig::{
    AdapterKind, CanFrame, HostAdapter, RigConfig, RigSession, SessionState, VirtualRig,
    VirtualRigConfig,
};

/// Session ↔ rig, with the time advanced by the caller, and every byte the
/// session wrote kept for inspection.
pub struct Bench {
    pub session: RigSession,
    pub rig: VirtualRig,
    pub now: f64,
    pub h: f64,
    pub written: Vec<u8>,
}

/// Runs the gs_usb set-up against the emulated device's control endpoint,
/// as the page's worker does over WebUSB.
pub fn configure_gsusb(
    rig: &mut VirtualRig,
    now: f64,
) -> Result<bowden_rig::gsusb::GsUsbSetup, bowden_rig::gsusb::GsUsbError> {
    use bowden_rig::gsusb::{ControlOutcome, GsUsbInterface, GsUsbSetup};
    let iface = GsUsbInterface {
        number: 0,
        endpoint_in: 1,
        endpoint_out: 2,
    };
    let mut setup = GsUsbSetup::new(iface, bowden_rig::Bitrate::Mbps1);
    let mut transfer = Some(setup.first());
    while let Some(t) = transfer {
        let answer = rig.control(t.direction, t.request as u8, &t.data, t.length.into(), now);
        let outcome = match &answer {
            Ok(bytes) => ControlOutcome::Done(bytes),
            Err(_) => ControlOutcome::Failed("stall"),
        };
        transfer = setup.next(outcome)?;
    }
    Ok(setup)
}

impl Bench {
    /// A session and a rig; a gs_usb rig is set up first (its control
    /// requests come before any bulk transfer).
    pub fn new(scenario: &Scenario, config: RigConfig, rig: VirtualRigConfig) -> Self {
        let mut rig = VirtualRig::new(scenario, rig);
        if rig.config().adapter == AdapterKind::GsUsb {
            configure_gsusb(&mut rig, 0.0).unwrap();
        }
        Self {
            session: RigSession::new(scenario, config).unwrap(),
            rig,
            now: 0.0,
            h: scenario.h_secs(),
            written: Vec::new(),
        }
    }

    /// Both ends on the same adapter kind, with default settings otherwise.
    pub fn with_adapter(scenario: &Scenario, adapter: AdapterKind) -> Self {
        Self::new(
            scenario,
            RigConfig {
                adapter,
                ..RigConfig::default()
            },
            VirtualRigConfig {
                adapter,
                ..VirtualRigConfig::default()
            },
        )
    }

    /// Moves bytes both ways until neither side has anything to say.
    pub fn pump(&mut self) {
        loop {
            let mut quiet = true;
            if let Some(bytes) = self.session.poll_output() {
                self.written.extend_from_slice(&bytes);
                self.rig.receive(&bytes, self.now);
                quiet = false;
            }
            if let Some(bytes) = self.rig.poll_output() {
                self.session.receive(&bytes, self.now);
                quiet = false;
            }
            if quiet {
                break;
            }
        }
    }

    /// One period: time moves on by h, the session ticks, bytes move.
    pub fn step(&mut self) {
        self.now += self.h;
        self.session.tick(self.now);
        self.pump();
    }

    /// Connect, arm and wait until Armed: through the input-timeout
    /// pre-flight (a pause of 100 ms) when the config asks for it.
    pub fn arm(&mut self) {
        self.session.connect(self.now).unwrap();
        self.session.arm(self.now).unwrap();
        self.pump();
        for _ in 0..100 {
            if self.session.state() != SessionState::Arming {
                break;
            }
            self.step();
        }
        assert_eq!(
            self.session.state(),
            SessionState::Armed,
            "{:?}",
            self.session.stop_reason()
        );
    }

    /// Connect, arm and start; `written` then holds the run's bytes only.
    pub fn start(&mut self) {
        self.arm();
        self.take_written();
        self.session.start(self.now).unwrap();
        self.pump();
        assert_eq!(self.session.state(), SessionState::Running);
    }

    /// Takes what the session wrote so far.
    pub fn take_written(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.written)
    }
}

pub fn motor() -> MotorId {
    MotorId::new(1).unwrap()
}

/// The bytes of `command` to motor 1 through `adapter`.
pub fn command_bytes(adapter: AdapterKind, command: LkCommand) -> Vec<u8> {
    HostAdapter::new(adapter).frame_bytes(&command.to_frame(motor()))
}

/// The motor-off bytes, SLCAN: `t14188000000000000000\r`.
pub fn motor_off(adapter: AdapterKind) -> Vec<u8> {
    command_bytes(adapter, LkCommand::MotorOff)
}

/// How often `needle` occurs in `haystack`.
pub fn count(haystack: &[u8], needle: &[u8]) -> usize {
    haystack
        .windows(needle.len())
        .filter(|w| *w == needle)
        .count()
}

/// A reply frame from motor 1 on 0x181.
pub fn reply(r: LkReply) -> CanFrame {
    r.to_frame(motor(), ReplyIdBase::V236)
}

pub fn state2(encoder: u16, speed_dps: i16) -> LkReply {
    LkReply::State2(State2 {
        temperature_c: 30,
        iq_raw: 0,
        speed_dps,
        encoder,
    })
}

pub fn state1_ok() -> State1 {
    State1 {
        temperature_c: 30,
        voltage_10mv: 2400,
        current_10ma: 0,
        motor_state: bowden_rig::lk::MotorState::On,
        errors: bowden_rig::lk::ErrorFlags::NONE,
    }
}

pub mod arb;

/// What a host wrote, read back as the adapter would.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrote {
    Command(LkCommand),
    Close,
    Other,
}

pub fn wrote(adapter: AdapterKind, bytes: &[u8]) -> Vec<Wrote> {
    use bowden_rig::slcan::{HostCommand, SlcanHostDecoder};
    use bowden_rig::usbcana::{UsbCanADecoder, UsbCanAMessage};
    let command =
        |f: CanFrame| LkCommand::from_frame(&f).map_or(Wrote::Other, |(_, c)| Wrote::Command(c));
    match adapter {
        AdapterKind::Slcan => SlcanHostDecoder::new()
            .decode(bytes)
            .into_iter()
            .map(|c| match c.unwrap() {
                HostCommand::Transmit(f) => command(f),
                HostCommand::Close => Wrote::Close,
                _ => Wrote::Other,
            })
            .collect(),
        AdapterKind::UsbCanA => UsbCanADecoder::new()
            .decode(bytes)
            .into_iter()
            .map(|m| match m.unwrap() {
                UsbCanAMessage::Frame(f) => command(f),
                _ => Wrote::Other,
            })
            .collect(),
        AdapterKind::GsUsb => bytes
            .chunks(bowden_rig::gsusb::HOST_FRAME_LEN)
            .map(|hf| {
                bowden_rig::gsusb::HostFrame::decode(hf)
                    .and_then(|hf| hf.to_frame())
                    .map_or(Wrote::Other, command)
            })
            .collect(),
    }
}

/// The promise of every exit path: the bytes hold motor off, nothing but
/// motor off follows the first one (then, on SLCAN, the close), and the
/// session is Idle.
pub fn assert_exit(session: &RigSession, adapter: AdapterKind, bytes: &[u8]) {
    assert_eq!(session.state(), SessionState::Idle);
    let off = motor_off(adapter);
    // A gs_usb host frame carries its echo id: its commands are compared
    // decoded, below.
    assert!(
        adapter == AdapterKind::GsUsb || count(bytes, &off) >= 1,
        "no motor-off in {:?}",
        String::from_utf8_lossy(bytes)
    );
    let w = wrote(adapter, bytes);
    let first_off = w
        .iter()
        .position(|c| *c == Wrote::Command(LkCommand::MotorOff))
        .unwrap();
    let after = &w[first_off..];
    match adapter {
        AdapterKind::Slcan => {
            assert_eq!(after.last(), Some(&Wrote::Close));
            assert!(after[..after.len() - 1]
                .iter()
                .all(|c| *c == Wrote::Command(LkCommand::MotorOff)));
            assert!(bytes.ends_with(&[&off[..], b"C\r"].concat()));
        }
        AdapterKind::UsbCanA => {
            assert!(after
                .iter()
                .all(|c| *c == Wrote::Command(LkCommand::MotorOff)));
            assert!(bytes.ends_with(&off));
        }
        AdapterKind::GsUsb => {
            assert!(after
                .iter()
                .all(|c| *c == Wrote::Command(LkCommand::MotorOff)));
        }
    }
}

/// A session armed by hand: connected, run echoed, one state-2 reply at
/// encoder `encoder`.
pub fn armed(scenario: &Scenario, config: RigConfig, encoder: u16) -> RigSession {
    // The replies are fed by hand: no input-timeout pre-flight.
    let config = RigConfig {
        input_timeout_check: bowden_rig::InputTimeoutCheck::Skipped,
        ..config
    };
    let mut s = RigSession::new(scenario, config).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    s.receive_frame(&reply(LkReply::MotorRun), 0.0);
    s.receive_frame(&reply(state2(encoder, 0)), 0.0);
    assert_eq!(s.state(), SessionState::Armed);
    s.poll_output();
    s
}
