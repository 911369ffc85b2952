//! # bowden_rig
//!
//! The hardware link of Bowden Lab: what travels between the page (or the
//! CLI) and the LK MG4005 motor, and the 200 Hz loop that drives it with the
//! very [`ControlLoop`](bowden_core::control_loop::ControlLoop) the simulator
//! runs.
//!
//! ```text
//! bytes <-> adapter codec (slcan | usbcana | gsusb) <-> CanFrame <-> lk <-> RigSession
//!                                                                   (safety, Recording)
//! VirtualRig = emulated adapter + emulated LK motor + bowden_core plant
//! ```
//!
//! ## Conventions
//! - **Time is an argument.** Every call that needs the time takes
//!   `now_secs: f64`, from whatever clock the caller owns (the page's
//!   `performance.now()`, a test's counter). Nothing here reads a clock,
//!   sleeps, spawns a thread or does I/O, so a session can be replayed.
//! - **SI inside.** Angles are radians, speeds rad/s, torques N·m, currents
//!   A, at the **output** shaft after the gearbox. The LK protocol counts on
//!   the **rotor** side (angles, speeds and encoder counts before the 10:1
//!   gearbox); [`lk::MotorModel`] converts through the gear ratio at the
//!   edge, and names that stay rotor-side say so (`speed_dps`, `encoder`).
//! - **Bytes in, never a panic.** Decoders accept bytes in any chunking,
//!   report what they skip as [`Garbage`], resynchronise, and keep their
//!   buffers bounded. No indexing of user data can go out of bounds.
//! - All transcendental math goes through [`libm`], so the wasm page and the
//!   native CLI produce identical bits.
//!
//! ```
//! use bowden_core::Scenario;
//! use bowden_rig::{AdapterKind, RigConfig, RigSession, SessionState, VirtualRig, VirtualRigConfig};
//!
//! let scenario = Scenario::default();
//! let mut session = RigSession::new(&scenario, RigConfig::default()).unwrap();
//! let mut rig = VirtualRig::new(&scenario, VirtualRigConfig::default());
//! let h = scenario.h_secs();
//! // Wire them back to back: bytes of one are fed to the other.
//! let mut pump = |session: &mut RigSession, rig: &mut VirtualRig, now: f64| {
//!     while let Some(bytes) = session.poll_output() {
//!         rig.receive(&bytes, now);
//!     }
//!     if let Some(bytes) = rig.poll_output() {
//!         session.receive(&bytes, now);
//!     }
//! };
//! session.connect(0.0);
//! session.arm(0.0).unwrap();
//! pump(&mut session, &mut rig, 0.0);
//! // Arming first proves the motor's own input-signal timeout: zero torque
//! // for three periods, no command for 100 ms, then its flag is read.
//! let mut now = 0.0;
//! while session.state() == SessionState::Arming {
//!     now += h;
//!     session.tick(now);
//!     pump(&mut session, &mut rig, now);
//! }
//! assert_eq!(session.state(), SessionState::Armed);
//! assert!((0.1..0.15).contains(&now));
//! let t0 = now;
//! session.start(t0).unwrap();
//! for k in 1..=200 {
//!     let now = t0 + k as f64 * h;
//!     session.tick(now);
//!     pump(&mut session, &mut rig, now);
//! }
//! assert_eq!(session.state(), SessionState::Running);
//! assert_eq!(session.recording().len(), 201); // t = 0 and 200 periods
//! ```
#![no_std]
#![warn(missing_docs)]
// No unwrap on anything a user can send; tests may.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

extern crate alloc;

pub mod adapter;
pub mod adapters;
pub mod bitrate;
pub mod error;
pub mod frame;
pub mod gsusb;
mod hex;
pub mod lk;
pub mod pacing;
pub mod params;
pub mod secondary_encoder;
pub mod session;
pub mod slcan;
pub mod usbcana;
pub mod virtual_rig;

pub use adapter::{AdapterKind, HostAdapter, LinkEvent};
pub use adapters::{Adapter, AdapterLink, SerialSettings, ADAPTERS};
pub use bitrate::Bitrate;
pub use error::{ErrorKind, Garbage};
pub use frame::{CanFrame, ExtendedId, Id, StandardId};
pub use lk::{EncoderUnwrapper, LkCommand, LkReply, MotorId, MotorModel};
pub use pacing::{Due, Pacing, PacingStats};
pub use params::{RigParam, RigParamKind, RigParamSpec, RIG_PARAMS};
pub use session::{
    Actions, AngleRead, ConfigError, Counts, Feedback, FeedbackSource, InputTimeoutCheck,
    JogReport, LinkFault, LinkStats, OptionsError, Recording, RigConfig, RigOptions, RigParamError,
    RigSample, RigSession, RigValue, SessionError, SessionState, Snapshot, StopKind, StopReason,
};
pub use virtual_rig::{VirtualRig, VirtualRigConfig};
