"""The drivers of a SUMO run: car-following model and vType parameters.

Every vehicle of a run (missions and background) uses SUMO's
`DEFAULT_VEHTYPE`. Without options (`Driver()`) it stays SUMO's default
passenger type (Krauss, sigma 0.5, tau 1 s, accel 2.6 m/s2, decel 4.5 m/s2)
and the run is exactly the default one. With options, an additional file
redefines `DEFAULT_VEHTYPE` with the given attributes (the others keep their
defaults), so routes, insertion and the random draws of the demand are
unchanged and only the driving differs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

# Car-following models accepted for the drivers (`car_following`), by the names
# of the command line; the value is SUMO's carFollowModel.
CAR_FOLLOWING_MODELS = {"krauss": "Krauss", "eidm": "EIDM"}
# Driver parameters of the vType and their admissible ranges (lo exclusive
# unless 0 is listed as allowed; hi inclusive).
DRIVER_PARAMS = {  # name: (lowest, lowest allowed?, highest)
    "sigma": (0.0, True, 1.0),
    "tau": (0.0, False, 10.0),
    "accel": (0.0, False, 10.0),
    "decel": (0.0, False, 9.0),  # at most SUMO's emergencyDecel of passenger cars
}
# The vType every vehicle uses; with driver parameters an additional file
# redefines it, so routing and insertion are unchanged.
VTYPE_ID = "DEFAULT_VEHTYPE"


@dataclass
class Driver:
    """Car-following model and vType parameters of every vehicle; empty = SUMO's defaults."""
    model: str | None = None              # SUMO carFollowModel ("Krauss", "EIDM")
    params: dict[str, float] = field(default_factory=dict)

    def is_default(self) -> bool:
        """True when nothing is changed: the simulation is exactly the default one."""
        return self.model is None and not self.params

    def describe(self) -> str:
        """`carFollowModel=EIDM tau=1.2 ...` of the given values, in a fixed order."""
        parts = [f"carFollowModel={self.model}"] if self.model else []
        parts += [f"{k}={self.params[k]!r}" for k in DRIVER_PARAMS if k in self.params]
        return " ".join(parts)

    def vtype_xml(self) -> str:
        """An additional file redefining VTYPE_ID with the given values."""
        attrs = [f'carFollowModel="{self.model}"'] if self.model else []
        attrs += [f'{k}="{self.params[k]!r}"' for k in DRIVER_PARAMS if k in self.params]
        return (f'<additional>\n    <vType id="{VTYPE_ID}" vClass="passenger" '
                f'{" ".join(attrs)}/>\n</additional>\n')


def driver_of(car_following=None, sigma=None, tau=None, accel=None, decel=None) -> Driver:
    """Validate the driver options into a Driver; ValueError names the option and value."""
    model = None
    if car_following is not None:
        model = CAR_FOLLOWING_MODELS.get(str(car_following).lower())
        if model is None:
            raise ValueError(f"car_following {car_following!r} is not one of "
                             f"{sorted(CAR_FOLLOWING_MODELS)}")
    params = {}
    for name, value in (("sigma", sigma), ("tau", tau), ("accel", accel), ("decel", decel)):
        if value is None:
            continue
        lo, lo_ok, hi = DRIVER_PARAMS[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value > hi or value < lo or (value == lo and not lo_ok):
            bound = f"[{lo:g}, {hi:g}]" if lo_ok else f"({lo:g}, {hi:g}]"
            raise ValueError(f"{name} must be a number in {bound}, got {value!r}")
        params[name] = float(value)
    if model == "EIDM" and "sigma" in params:
        raise ValueError("sigma is Krauss's driver imperfection; EIDM does not use it "
                         "(leave --sigma out with --car-following eidm)")
    return Driver(model, params)
