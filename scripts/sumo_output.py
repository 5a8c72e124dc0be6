"""The files of generated missions: one cycle CSV per mission and index.csv.

The formats are described in sumo-networks/README.md; src/cycle/generated.rs
writes the same bytes from Rust.
"""

from __future__ import annotations

import re
from pathlib import Path

SUMO_VERSION = "1.28.0"
# Speed below which a vehicle counts as standing (m/s).
STANDSTILL_MPS = 0.1

CSV_HEADER = "time_s,speed_mps,altitude_m,distance_m"
INDEX_HEADER = "mission_id,network,seed,duration_s,distance_m,elevation_gain_m,stops"


def mission_id(network: str, seed: int, vehicle_id: str) -> str:
    """Deterministic mission id: <network>-s<seed>-<vehicle id, sanitised>."""
    return f"{network}-s{seed}-{re.sub(r'[^A-Za-z0-9_.-]', '_', vehicle_id)}"


def cycle_text(network: str, seed: int, mission: dict, metadata=()) -> str:
    """The cycle CSV of one mission (comment header, column header, 1 Hz rows).

    `metadata`: further (key, value) comment lines after `# route`
    (`extra_metadata`: the terrain note, the driver).
    """
    lines = [f"# source: sumo {SUMO_VERSION} libsumo", f"# network: {network}", f"# seed: {seed}",
             f"# vehicle: {mission['vehicle_id']}", f"# route: {mission['route']}",
             *(f"# {k}: {v}" for k, v in metadata), CSV_HEADER]
    t0 = mission["time_s"][0]
    for t, v, z, d in zip(mission["time_s"], mission["speed_mps"], mission["altitude_m"],
                          mission["distance_m"]):
        lines.append(f"{t - t0:.0f},{v:.4f},{z:.3f},{d:.3f}")
    return "\n".join(lines) + "\n"


def write_cycle(out_dir: Path, network: str, seed: int, mission: dict, metadata=()) -> Path:
    """Write <out_dir>/<mission_id>.csv; return its path."""
    path = Path(out_dir) / f"{mission_id(network, seed, mission['vehicle_id'])}.csv"
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(cycle_text(network, seed, mission, metadata))
    return path


def count_stops(speed_mps) -> int:
    """Transitions from moving (>= 0.1 m/s) to standing (< 0.1 m/s)."""
    stops, moving = 0, False
    for v in speed_mps:
        if v >= STANDSTILL_MPS:
            moving = True
        elif moving:
            stops += 1
            moving = False
    return stops


def elevation_gain(altitude_m) -> float:
    """Sum of the positive altitude increments (m)."""
    return sum(max(0.0, b - a) for a, b in zip(altitude_m, altitude_m[1:]))


def index_row(network: str, seed: int, mission: dict) -> str:
    """One index.csv row for a mission."""
    duration = mission["time_s"][-1] - mission["time_s"][0]
    return (f"{mission_id(network, seed, mission['vehicle_id'])},{network},{seed},"
            f"{duration:.0f},{mission['distance_m'][-1]:.3f},"
            f"{elevation_gain(mission['altitude_m']):.3f},{count_stops(mission['speed_mps'])}")


def write_outputs(out_dir: Path, result: dict) -> list[Path]:
    """Write every mission's cycle CSV and index.csv (rows sorted by mission id)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    net, seed = result["network"], result["seed"]
    meta = result.get("metadata", [])
    paths = [write_cycle(out_dir, net, seed, m, meta) for m in result["missions"]]
    rows = sorted(index_row(net, seed, m) for m in result["missions"])
    with open(out_dir / "index.csv", "w", encoding="utf-8", newline="") as fh:
        fh.write("\n".join([INDEX_HEADER, *rows]) + "\n")
    return paths
