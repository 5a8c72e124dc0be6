//! The four vehicles: parameters, architectures and their control candidates.

pub mod architecture;
pub mod candidates;
pub mod convention;
pub mod limits;
pub mod params;
pub mod spec;

pub use crate::components::Road;
pub use architecture::Arch;
pub use convention::Convention;
pub use params::VehicleParams;
pub use spec::{Masses, ParamsError, VehicleSpec};
