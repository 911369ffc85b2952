// The golden digests, shared by the native and the wasm tests. A change here
// is a change of the simulation's numbers: say why in the commit.

/// `Scenario::default()`.
pub const DEFAULT_SCENARIO: &str = "2fd00141641ac459";
