//! A user's own SUMO inputs: route files or a SUMO configuration instead of the
//! built-in demand, the vehicles picked as missions, and the missions' vehicle
//! type (`cycles generate --routes`, `--sumocfg`, `--vehicle-ids`, `--vtype`).
//!
//! The files themselves are read and checked by `scripts/sumo_routes.py`
//! before SUMO starts (missing or malformed files, edges not in the network,
//! undefined routes and types, departures out of order; every message names
//! the file and line); this module holds the typed request and the checks of
//! the options.

use std::path::{Path, PathBuf};

use super::Request;

/// The vehicle type of the missions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VehicleType {
    /// A file with exactly one `<vType>`: the mission vehicles drive with it
    /// (the car-following options override its attributes). With route files,
    /// the selected vehicles, trips and flows are given this type.
    File(PathBuf),
    /// The id of a `<vType>` of the route or additional files: the vehicles of
    /// this type are the missions.
    Id(String),
}

impl VehicleType {
    /// `--vtype TEXT`: a file when `TEXT` names an existing file or ends in
    /// `.xml`, else a vType id.
    pub fn from_arg(text: &str) -> VehicleType {
        if Path::new(text).is_file() || text.ends_with(".xml") {
            VehicleType::File(PathBuf::from(text))
        } else {
            VehicleType::Id(text.to_string())
        }
    }
}

/// Where a user's demand comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OwnSource {
    /// Route files (routes, trips, flows) on [`Request::network`].
    Routes(Vec<PathBuf>),
    /// A SUMO configuration: its `net-file`, `route-files` and
    /// `additional-files` (and begin/end) are used; [`Request::network`] is not.
    Config(PathBuf),
}

/// A user's demand and the vehicles of it whose traces become missions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OwnDemand {
    /// The files.
    pub source: OwnSource,
    /// Vehicle, trip or flow ids to record (a flow's id records all its
    /// vehicles); empty = every vehicle (of [`VehicleType::Id`] when given).
    pub vehicle_ids: Vec<String>,
}

/// Options of a user's demand that do not fit together.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OwnError {
    /// A vType id without route files to look it up in.
    #[error(
        "--vtype {id}: not a file, so a vType id of the route files, but no --routes or \
         --sumocfg is given; pass a file with one <vType> for the built-in demand"
    )]
    VTypeIdWithoutRoutes {
        /// The id given.
        id: String,
    },
    /// A vType id of the route files together with car-following options.
    #[error(
        "--vtype {id} picks the vehicles of that type of the route files, which keep their own \
         attributes; set the car-following values in its <vType> instead of the options"
    )]
    VTypeIdWithDriver {
        /// The id given.
        id: String,
    },
    /// An empty item in `--vehicle-ids`.
    #[error("--vehicle-ids `{text}`: empty id; separate ids with ',' as in `car0,flow1`")]
    EmptyVehicleId {
        /// The option's text.
        text: String,
    },
}

/// Splits `--vehicle-ids` at commas; an empty item is an error.
pub fn parse_vehicle_ids(text: &str) -> Result<Vec<String>, OwnError> {
    text.split(',')
        .map(|id| match id.trim() {
            "" => Err(OwnError::EmptyVehicleId {
                text: text.to_string(),
            }),
            id => Ok(id.to_string()),
        })
        .collect()
}

impl Request {
    /// Checks the own-demand options against each other and the driver.
    pub fn check_own(&self) -> Result<(), OwnError> {
        if let Some(VehicleType::Id(id)) = &self.vtype {
            if self.own.is_none() {
                return Err(OwnError::VTypeIdWithoutRoutes { id: id.clone() });
            }
            if !self.driver.is_default() {
                return Err(OwnError::VTypeIdWithDriver { id: id.clone() });
            }
        }
        Ok(())
    }

    /// The network argument of the bridge: none with a configuration.
    pub(super) fn network_arg(&self) -> Option<&str> {
        match &self.own {
            Some(OwnDemand {
                source: OwnSource::Config(_),
                ..
            }) => None,
            _ => Some(self.network.as_str()),
        }
    }
}

/// Keyword arguments of the bridge for the own demand and the vType:
/// `routes`, `sumocfg`, `vehicle_ids`, `vtype_file`, `vtype_id` (`None` = not given).
pub(super) fn own_kwargs(
    kwargs: &pyo3::Bound<'_, pyo3::types::PyDict>,
    r: &Request,
) -> pyo3::PyResult<()> {
    use pyo3::types::PyDictMethods;
    let text = |p: &PathBuf| p.to_string_lossy().into_owned();
    let (routes, sumocfg) = match r.own.as_ref().map(|o| &o.source) {
        Some(OwnSource::Routes(files)) => (Some(files.iter().map(text).collect::<Vec<_>>()), None),
        Some(OwnSource::Config(cfg)) => (None, Some(text(cfg))),
        None => (None, None),
    };
    kwargs.set_item("routes", routes)?;
    kwargs.set_item("sumocfg", sumocfg)?;
    kwargs.set_item(
        "vehicle_ids",
        r.own
            .as_ref()
            .filter(|o| !o.vehicle_ids.is_empty())
            .map(|o| o.vehicle_ids.clone()),
    )?;
    let (file, id) = match &r.vtype {
        Some(VehicleType::File(p)) => (Some(text(p)), None),
        Some(VehicleType::Id(id)) => (None, Some(id.clone())),
        None => (None, None),
    };
    kwargs.set_item("vtype_file", file)?;
    kwargs.set_item("vtype_id", id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sumo::{CarFollowing, Driver};

    #[test]
    fn vtype_argument_is_a_file_or_an_id() {
        assert_eq!(
            VehicleType::from_arg("my_car.add.xml"),
            VehicleType::File("my_car.add.xml".into())
        );
        let manifest = env!("CARGO_MANIFEST_DIR").to_string() + "/Cargo.toml";
        assert_eq!(
            VehicleType::from_arg(&manifest),
            VehicleType::File(manifest.clone().into())
        );
        assert_eq!(
            VehicleType::from_arg("myCar"),
            VehicleType::Id("myCar".into())
        );
    }

    #[test]
    fn vehicle_ids_split_at_commas_and_refuse_empty_items() {
        assert_eq!(parse_vehicle_ids("car0, f").unwrap(), ["car0", "f"]);
        let msg = parse_vehicle_ids("car0,,f").unwrap_err().to_string();
        assert!(msg.contains("car0,,f") && msg.contains("empty id"), "{msg}");
    }

    #[test]
    fn vtype_id_needs_routes_and_no_driver_options() {
        let mut r = Request::new("monaco", 1, 0);
        r.vtype = Some(VehicleType::Id("myCar".into()));
        assert!(matches!(
            r.check_own(),
            Err(OwnError::VTypeIdWithoutRoutes { .. })
        ));
        r.own = Some(OwnDemand {
            source: OwnSource::Routes(vec!["d.rou.xml".into()]),
            vehicle_ids: Vec::new(),
        });
        assert_eq!(r.check_own(), Ok(()));
        assert_eq!(r.network_arg(), Some("monaco"));
        r.driver = Driver {
            model: Some(CarFollowing::Eidm),
            ..Driver::default()
        };
        let msg = r.check_own().unwrap_err().to_string();
        assert!(msg.contains("--vtype myCar"), "{msg}");
        r.own = Some(OwnDemand {
            source: OwnSource::Config("d.sumocfg".into()),
            vehicle_ids: Vec::new(),
        });
        assert_eq!(r.network_arg(), None);
    }
}
