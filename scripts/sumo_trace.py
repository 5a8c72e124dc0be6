"""The 1 Hz traces of mission vehicles in a running SUMO, and the hard-braking rule.

Used by scripts/sumo_bridge.py (the built-in demand) and scripts/sumo_own.py
(a user's route files).
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass, field

# Highest |acceleration| of a kept mission, m/s²: the cycle reader's limit
# (MAX_ACCEL_MPS2 in src/cycle/validate.rs). SUMO's emergency braking (to
# avoid a collision) exceeds it; such missions are dropped.
MAX_ACCEL_MPS2 = 6.0


@dataclass
class Trace:
    """1 Hz samples of one mission vehicle."""
    depart_s: float
    time_s: array = field(default_factory=lambda: array("d"))
    speed_mps: array = field(default_factory=lambda: array("d"))
    x_m: array = field(default_factory=lambda: array("d"))
    y_m: array = field(default_factory=lambda: array("d"))
    altitude_m: array = field(default_factory=lambda: array("d"))
    slope_deg: array = field(default_factory=lambda: array("d"))
    distance_m: array = field(default_factory=lambda: array("d"))
    lane_pos_m: float = 0.0

    def sample(self, sumo, vid: str, now: float) -> None:
        """Append the vehicle's current state."""
        x, y, z = sumo.vehicle.getPosition3D(vid)
        self.time_s.append(now - self.depart_s)
        self.speed_mps.append(sumo.vehicle.getSpeed(vid))
        self.x_m.append(x)
        self.y_m.append(y)
        self.altitude_m.append(z)
        self.slope_deg.append(sumo.vehicle.getSlope(vid))
        self.distance_m.append(sumo.vehicle.getDistance(vid))
        self.lane_pos_m = sumo.vehicle.getLanePosition(vid)

    def close_at_standstill(self, arrival_pos: float) -> None:
        """After arrival: add a final 0-speed sample when the last one still moves.

        SUMO removes a vehicle braking for arrivalSpeed=0 as it reaches the
        arrival position, typically below 1 m/s; the remaining metres are added.
        """
        if self.speed_mps[-1] <= 0.0:
            return
        rest = max(0.0, arrival_pos - self.lane_pos_m)
        for arr, val in ((self.time_s, self.time_s[-1] + 1.0), (self.speed_mps, 0.0),
                         (self.x_m, self.x_m[-1]), (self.y_m, self.y_m[-1]),
                         (self.altitude_m, self.altitude_m[-1]), (self.slope_deg, self.slope_deg[-1]),
                         (self.distance_m, self.distance_m[-1] + rest)):
            arr.append(val)


def peak_acceleration(trace: Trace) -> float:
    """Largest |Δv/Δt| between consecutive samples, on the speeds as written (4 decimals)."""
    speeds = [float(f"{v:.4f}") for v in trace.speed_mps]
    return max((abs(v1 - v0) / (t1 - t0) for v0, v1, t0, t1 in
                zip(speeds, speeds[1:], trace.time_s, trace.time_s[1:])), default=0.0)


def mission_record(vehicle_id: str, edges: list[str], trace: Trace) -> dict:
    """The returned record of one completed mission."""
    return {"vehicle_id": vehicle_id, "route": " ".join(edges), "depart_s": trace.depart_s,
            "time_s": trace.time_s, "speed_mps": trace.speed_mps, "x_m": trace.x_m,
            "y_m": trace.y_m, "altitude_m": trace.altitude_m, "slope_deg": trace.slope_deg,
            "distance_m": trace.distance_m}
