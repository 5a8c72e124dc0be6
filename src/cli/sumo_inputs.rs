//! Command-line definitions of a user's own SUMO inputs: `cycles generate
//! --routes/--sumocfg/--vehicle-ids/--vtype` and `network build`.

use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;

/// A user's demand and vehicle type for `cycles generate` (flattened into it).
#[derive(Args, Debug)]
#[cfg_attr(not(feature = "sumo"), allow(dead_code))]
pub struct OwnSumoArgs {
    /// SUMO route file (routes, trips, flows) on --network, repeatable: its
    /// vehicles are the whole demand (no background traffic is added) and
    /// their traces the missions (all of them unless --vehicle-ids or --vtype
    /// ID pick some).
    #[arg(
        long,
        value_name = "FILE.rou.xml",
        group = "own_demand",
        conflicts_with_all = ["demand", "from", "via", "to"]
    )]
    pub routes: Vec<PathBuf>,
    /// SUMO configuration: network, route and additional files (and begin,
    /// end) are taken from it, as for --routes.
    #[arg(
        long,
        value_name = "FILE.sumocfg",
        group = "own_demand",
        conflicts_with_all = ["network", "routes", "demand", "from", "via", "to"]
    )]
    pub sumocfg: Option<PathBuf>,
    /// Vehicle, trip or flow ids (comma-separated) whose traces become
    /// missions; a flow's id picks all its vehicles. Default: every vehicle.
    #[arg(long, value_name = "ID,ID...", requires = "own_demand")]
    pub vehicle_ids: Option<String>,
    /// The missions' vehicle type: a file with one <vType> (the missions
    /// drive with it; the car-following options override its values), or the
    /// id of a vType of the route files (its vehicles are the missions).
    #[arg(long, value_name = "FILE|ID")]
    pub vtype: Option<String>,
}

/// `h2hev network ...`
#[derive(Subcommand, Debug)]
pub enum NetworkCommand {
    /// Build a SUMO network with elevation from an OSM extract and DEM tiles
    /// (netconvert; tunnels and bridges interpolated, heights smoothed and
    /// grade-limited as for the committed networks; needs the `sumo` feature).
    #[command(after_help = super::examples::NETWORK_BUILD)]
    Build(NetworkBuildArgs),
}

/// netconvert type map of `network build --type-map`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(feature = "sumo"), allow(dead_code))]
pub enum TypeMapArg {
    /// SUMO's default OSM type map (OSM maxspeed tags override it).
    Default,
    /// With German urban speeds: 50 km/h on main roads without maxspeed.
    Urban,
}

/// `h2hev network build`
#[derive(Args, Debug)]
#[cfg_attr(not(feature = "sumo"), allow(dead_code))]
pub struct NetworkBuildArgs {
    /// OSM XML extract (.osm or .osm.gz).
    #[arg(long, value_name = "FILE.osm[.gz]")]
    pub osm: PathBuf,
    /// DEM files covering the extract's roads: SRTM3 tiles (NyyExxx.hgt,
    /// NyyExxx.hgt.zip) or GeoTIFFs in WGS 84 (EPSG:4326).
    #[arg(long, value_name = "TILE", num_args = 1.., required = true)]
    pub dem: Vec<PathBuf>,
    /// Output folder: <name>.net.xml.gz, grades.md and PROVENANCE.md.
    #[arg(long)]
    pub out: PathBuf,
    /// Network name (default: the name of the --out folder, so that
    /// `--out sumo-networks/NAME` gives `cycles generate --network NAME`).
    #[arg(long)]
    pub name: Option<String>,
    /// σ of the Gaussian smoothing of the heights along the roads, m.
    #[arg(long, default_value_t = 40.0)]
    pub smooth_sigma_m: f64,
    /// Grade limit along the roads, %.
    #[arg(long, default_value_t = 14.0)]
    pub max_grade_pct: f64,
    /// Speeds of the road classes without an OSM maxspeed tag.
    #[arg(long, value_enum, default_value = "default")]
    pub type_map: TypeMapArg,
    /// Replace the outputs in --out.
    #[arg(long)]
    pub force: bool,
}
