//! # bowden_core
//!
//! The simulation core of Bowden Lab: the Bowden-cable actuator of the paper
//! *Design and Experimental Validation of a Controller for Bowden-Cable
//! Actuators Subject to Friction Variation*, its controllers, observers and
//! performance metrics.
//!
//! ## Conventions
//! - **SI inside.** Angles are radians, times seconds, torques N·m. Degrees
//!   appear only at the edges (parameter keys, tables, plots), and those names
//!   say `_deg`.
//! - **Time is an argument.** Nothing here reads a clock, spawns a thread or
//!   does I/O. A run is a pure function of its [`Scenario`], so it can be
//!   replayed bit for bit.
//! - **All transcendental math goes through [`libm`]**, never through the
//!   platform's `f64` methods, so the native CLI and the wasm page produce
//!   identical bits. [`Trajectory::digest`] pins that in a golden test.
//! - Equation numbers such as `(13)` refer to the paper's text.
//!
//! ```
//! use bowden_core::{run, Scenario};
//!
//! let trajectory = run(&Scenario::default());
//! let last = trajectory.len() - 1;
//! // The twisting controller brings the secondary joint to the 60° step.
//! let error_deg = bowden_core::math::rad_to_deg(trajectory.theta_s_rad[last] - trajectory.ref_rad[last]);
//! assert!(error_deg.abs() < 0.5);
//! ```
#![no_std]
#![warn(missing_docs)]
// No unwrap on anything a user can send; tests may.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

extern crate alloc;
// wasm32's std is always there, and on stable Rust only its `f64` methods
// reach wasm's own `f64.sqrt` and `f64.floor` ([`math::sqrt`]); libm's are
// software ones there. Nothing else of std is used.
#[cfg(target_arch = "wasm32")]
extern crate std;

pub mod budget;
pub mod calibrate;
pub mod control_loop;
pub mod controller;
pub mod digest;
pub mod encoder;
pub mod experiment;
pub mod export;
pub mod figures;
pub mod gain_check;
pub mod ident;
pub mod identify;
pub mod lessons;
pub mod link;
pub mod math;
pub mod metrics;
pub mod observer;
pub mod params;
pub mod plant;
pub mod scenario;
pub mod sim;
pub mod table1;
mod text;
pub mod trajectory;
pub mod tune;

pub use metrics::Metrics;
pub use params::{ParamKind, ParamSpec, PARAMS};
pub use scenario::{
    ControllerKind, ExperimentKind, GainUnits, Lambda0Source, LoadCompensation, ModelKind,
    ObserverInput, ObserverKind, ParamError, PidUnits, PidVelocity, Scenario,
};
pub use sim::run;
pub use trajectory::Trajectory;
