"""The drivers of a SUMO run: car-following model and vType parameters.

Every vehicle of a run (missions and background) uses SUMO's
`DEFAULT_VEHTYPE`. Without options (`Driver()`) it stays SUMO's default
passenger type (Krauss, sigma 0.5, tau 1 s, accel 2.6 m/s2, decel 4.5 m/s2)
and the run is exactly the default one. With options, an additional file
redefines `DEFAULT_VEHTYPE` with the given attributes (the others keep their
defaults), so routes, insertion and the random draws of the demand are
unchanged and only the driving differs.

A user's vehicle type (`--vtype FILE`, `UserVType`) is the type of the
mission vehicles; the driver values override its attributes.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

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

    def attributes(self) -> dict[str, str]:
        """The vType attributes of the given values: carFollowModel, then DRIVER_PARAMS."""
        attrs = {"carFollowModel": self.model} if self.model else {}
        attrs.update({k: repr(self.params[k]) for k in DRIVER_PARAMS if k in self.params})
        return attrs

    def vtype_element(self) -> str:
        """The vType element redefining VTYPE_ID with the given values."""
        attrs = " ".join(f'{k}="{v}"' for k, v in self.attributes().items())
        return f'<vType id="{VTYPE_ID}" vClass="passenger" {attrs}/>'

    def vtype_xml(self) -> str:
        """An additional file redefining VTYPE_ID with the given values."""
        return f"<additional>\n    {self.vtype_element()}\n</additional>\n"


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


@dataclass
class UserVType:
    """The one vType element of a user's file (`--vtype FILE`)."""
    element: ET.Element
    source: Path

    @property
    def vtype_id(self) -> str:
        """The type's id."""
        return self.element.get("id")

    def xml(self, driver: Driver) -> str:
        """The element with the driver's values set on it (they override the file's)."""
        elem = ET.fromstring(ET.tostring(self.element))
        elem.tail = None
        for key, value in driver.attributes().items():
            elem.set(key, value)
        return ET.tostring(elem, encoding="unicode").strip()

    def describe(self) -> str:
        """`<id> (<file name>)` for the cycle files' `# vtype:` line."""
        return f"{self.vtype_id} ({self.source.name})"


def read_vtype_file(path) -> UserVType:
    """The single vType element of `path`; ValueError names the file and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"vType file {path} not found")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"vType file {path}: {exc} (not well-formed XML)") from None
    found = list(root.iter("vType"))
    if len(found) != 1:
        ids = ", ".join(repr(v.get("id")) for v in found)
        listed = f" ({ids})" if ids else ""
        raise ValueError(f"vType file {path} has {len(found)} <vType> elements{listed}; "
                         f"--vtype FILE takes a file with exactly one")
    ident = found[0].get("id")
    if not ident:
        raise ValueError(f"vType file {path}: the <vType> has no id")
    if ident == VTYPE_ID:
        raise ValueError(f"vType file {path}: id {VTYPE_ID} is SUMO's default type, which the "
                         f"car-following options redefine; give the missions' type its own id")
    return UserVType(found[0], path)


def additional_xml(driver: Driver, user: UserVType | None) -> str | None:
    """The additional file of the run's vehicle types; None when SUMO's defaults are used."""
    elements = [] if driver.is_default() else [driver.vtype_element()]
    if user is not None:
        elements.append(user.xml(driver))
    if not elements:
        return None
    return "<additional>\n" + "".join(f"    {e}\n" for e in elements) + "</additional>\n"


def vtype_arg(text: str | None) -> tuple[str | None, str | None]:
    """`--vtype`: (file, None) for an existing file or a name ending in .xml, else (None, id)."""
    if text is None:
        return None, None
    if Path(text).is_file() or text.endswith(".xml"):
        return text, None
    return None, text
