//! Controllers. Each turns a measurement, a velocity estimate and a reference
//! into a command; none knows whether the measurement came from the plant
//! model or from a CAN frame.

mod twisting;

pub use twisting::{Twisting, TwistingGains};
