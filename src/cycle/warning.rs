//! Warnings of the cycle readers: what a file holds that h2hev does not read.
//!
//! A reader returns them next to the cycle ([`super::ReadCycle`]); the
//! binary prints each on standard error. Nothing a file holds is dropped
//! without one.

use std::fmt;

/// Something of a cycle file that is not read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReadWarning {
    /// A column of a CSV or timeline file that is not read.
    IgnoredColumn {
        /// File (or stream) name.
        source_name: String,
        /// The column's name (or its position when it has none).
        column: String,
        /// Why it is not read.
        reason: &'static str,
    },
    /// An attribute of the chosen vehicle of an FCD file that is not read.
    IgnoredAttribute {
        /// File (or stream) name.
        source_name: String,
        /// The attribute's name.
        attribute: String,
        /// Why it is not read.
        reason: &'static str,
    },
    /// Elements of an FCD file that are neither timesteps nor vehicles
    /// (persons, containers, ...), counted per name.
    IgnoredElements {
        /// File (or stream) name.
        source_name: String,
        /// The element name.
        element: String,
        /// How many there are.
        count: usize,
    },
    /// A unit the file does not state was taken from the format's definition.
    AssumedUnit {
        /// File (or stream) name.
        source_name: String,
        /// What was assumed, e.g. "the speeds are read in m/s".
        assumption: &'static str,
        /// How to state another unit.
        fix: &'static str,
    },
    /// A vehicle id was given for a file that is not an FCD export.
    UnusedVehicleId {
        /// File (or stream) name.
        source_name: String,
        /// The id given.
        vehicle_id: String,
    },
}

impl fmt::Display for ReadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadWarning::IgnoredColumn {
                source_name,
                column,
                reason,
            } => write!(f, "{source_name}: column `{column}` is ignored ({reason})"),
            ReadWarning::IgnoredAttribute {
                source_name,
                attribute,
                reason,
            } => write!(
                f,
                "{source_name}: vehicle attribute `{attribute}` is ignored ({reason})"
            ),
            ReadWarning::IgnoredElements {
                source_name,
                element,
                count,
            } => write!(
                f,
                "{source_name}: {count} <{element}> element(s) are ignored (only <vehicle> \
                 elements are read)"
            ),
            ReadWarning::AssumedUnit {
                source_name,
                assumption,
                fix,
            } => write!(f, "{source_name}: {assumption}; {fix}"),
            ReadWarning::UnusedVehicleId {
                source_name,
                vehicle_id,
            } => write!(
                f,
                "{source_name}: vehicle id `{vehicle_id}` is not used (the file is not a SUMO \
                 FCD export; it holds one vehicle)"
            ),
        }
    }
}
