//! Powertrain components and the road load: plain serde parameter structs
//! with small, pure methods (MODEL.md §2–6).

pub mod battery;
mod checks;
pub mod driveline;
pub mod engine;
mod engine_checks;
pub mod engine_spec;
pub mod machine;
pub mod road;

pub use battery::Battery;
pub use driveline::Driveline;
pub use engine::Engine;
pub use engine_spec::EngineSpec;
pub use machine::{Machine, MachineSpec};
pub use road::Road;

/// A component parameter outside its physical range.
#[derive(Debug, thiserror::Error)]
#[error("parameter {key} = {value} is invalid: expected {expected}")]
pub struct ParamError {
    /// Dotted TOML key, e.g. `engine.speed_min_radps`.
    pub key: String,
    /// The offending value.
    pub value: String,
    /// The accepted range, stated for the user.
    pub expected: String,
}

/// Checks `lo < value ≤ hi` style ranges and names the key when it fails.
pub(crate) fn check_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ParamError {
            key: key.to_string(),
            value: crate::numfmt::Num(value).to_string(),
            expected: format!(
                "a finite number in [{}, {}]",
                crate::numfmt::Num(lo),
                crate::numfmt::Num(hi)
            ),
        })
    }
}
