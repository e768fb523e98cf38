"""The morphology of a 12-DoF quadruped: what a robot is made of.

A :class:`Morphology` describes one robot with the simplified geometry the
paper trains on: a box base, one rigid body per leg segment (hip, thigh,
shank) and a sphere foot on the shank. Geometry is given for the left-front
(LF) leg only; the other legs mirror it (right legs flip y, hind legs flip x),
which is how the paper's descriptor `o_m` (one leg's offsets) can describe a
whole robot. Joint-space quantities (limits, gains, nominal pose) are full
12-vectors in :data:`JOINT_NAMES` order so asymmetric robots are expressible.

Frames: the base frame B has x forward, y left, z up; every link frame is
parallel to B at q = 0 and sits at the joint that moves it. Units are SI.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

LEG_NAMES = ("LF", "RF", "LH", "RH")
JOINT_TYPES = ("HAA", "HFE", "KFE")
JOINT_NAMES = tuple(f"{leg}_{j}" for leg in LEG_NAMES for j in JOINT_TYPES)
NUM_JOINTS = 12

# (x sign, y sign) that maps the LF offsets onto each leg.
LEG_MIRROR = {"LF": (1.0, 1.0), "RF": (1.0, -1.0), "LH": (-1.0, 1.0), "RH": (-1.0, -1.0)}


class MorphologyError(ValueError):
    """A morphology field is missing or outside its allowed range."""


@dataclass(kw_only=True)
class Morphology:
    """A 12-DoF quadruped (legs LF, RF, LH, RH; joints HAA, HFE, KFE)."""

    name: str = "custom"
    """Model-instance name in the plant; letters, digits and '_' only."""

    # --- base -------------------------------------------------------------
    base_size: list[float] = field(default_factory=lambda: [0.4, 0.2, 0.1])
    """Collision/visual box of the base [x, y, z] in m, centred on the base frame."""
    base_mass: float = 5.0
    """Mass of the base body in kg (everything rigidly fixed to the trunk)."""
    base_com: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Base centre of mass in the base frame, m."""
    base_inertia: list[float] | None = None
    """Principal moments [Ixx, Iyy, Izz] about the base COM in kg m^2; None: solid box of base_size."""

    # --- LF leg kinematics (others mirror) ----------------------------------
    hip_position: list[float] = field(default_factory=lambda: [0.2, 0.05, 0.0])
    """LF HAA joint position in the base frame, m (descriptor c_q1)."""
    hfe_offset: list[float] = field(default_factory=lambda: [0.0, 0.08, 0.0])
    """LF HFE joint position relative to HAA, m (descriptor c_q2)."""
    kfe_offset: list[float] = field(default_factory=lambda: [0.0, 0.0, -0.2])
    """LF KFE joint position relative to HFE, m (descriptor c_q3)."""
    foot_offset: list[float] = field(default_factory=lambda: [0.0, 0.0, -0.2])
    """LF foot frame relative to KFE, m (its z is the descriptor's c_f,z)."""
    foot_contact_lift: float = 0.0
    """How far the foot sphere centre sits up the shank (shank z) from the foot frame, m."""
    foot_radius: float = 0.02
    """Foot collision sphere radius, m."""

    # --- leg dynamics ---------------------------------------------------------
    hip_mass: float = 0.7
    """Body moved by HAA (hip link and what is fixed to it), kg."""
    thigh_mass: float = 1.0
    """Body moved by HFE, kg."""
    shank_mass: float = 0.2
    """Body moved by KFE including the foot, kg."""
    hip_com: list[float] | None = None
    """LF hip COM in the hip frame, m; None: midpoint of hfe_offset."""
    thigh_com: list[float] | None = None
    """LF thigh COM in the thigh frame, m; None: midpoint of kfe_offset."""
    shank_com: list[float] | None = None
    """LF shank COM in the shank frame, m; None: midpoint of foot_offset."""
    thigh_radius: float = 0.02
    """Thigh capsule radius, m (collision and inertia)."""
    shank_radius: float = 0.012
    """Shank capsule radius, m (collision and inertia)."""

    # --- joints (12-vectors in JOINT_NAMES order) -----------------------------
    joint_lower: list[float] = field(default_factory=lambda: [-0.8, -1.0, -2.7] * 4)
    """Joint position lower limits, rad."""
    joint_upper: list[float] = field(default_factory=lambda: [0.8, 4.2, -0.9] * 4)
    """Joint position upper limits, rad."""
    velocity_limit: list[float] = field(default_factory=lambda: [30.0] * 12)
    """Joint velocity limits, rad/s (> 0)."""
    torque_limit: list[float] = field(default_factory=lambda: [20.0, 55.0, 55.0] * 4)
    """Actuator torque limits tau_max, N m (> 0); PD torques are clipped to +-tau_max."""
    kp: list[float] = field(default_factory=lambda: [20.0] * 12)
    """Joint PD stiffness K_p, N m/rad (> 0)."""
    kd: list[float] = field(default_factory=lambda: [0.5] * 12)
    """Joint PD damping K_d, N m s/rad (>= 0)."""
    nominal_q: list[float] = field(default_factory=lambda: [0.0, 0.8, -1.5] * 4)
    """Nominal joint configuration q^n, rad."""

    # ------------------------------------------------------------------------
    def __post_init__(self):
        validate(self)

    # Per-leg geometry ------------------------------------------------------
    def leg_offsets(self, leg: str) -> dict[str, np.ndarray]:
        """Offsets of `leg` (hip position, hfe, kfe, foot) mirrored from LF."""
        sx, sy = LEG_MIRROR[leg]
        m = np.array([sx, sy, 1.0])
        return {
            "hip": m * np.asarray(self.hip_position, float),
            "hfe": m * np.asarray(self.hfe_offset, float),
            "kfe": m * np.asarray(self.kfe_offset, float),
            "foot": m * np.asarray(self.foot_offset, float),
        }

    def link_coms(self, leg: str) -> dict[str, np.ndarray]:
        """COM of hip, thigh and shank of `leg`, each in its own link frame."""
        sx, sy = LEG_MIRROR[leg]
        m = np.array([sx, sy, 1.0])
        o = self.leg_offsets("LF")
        lf = {
            "hip": o["hfe"] / 2 if self.hip_com is None else np.asarray(self.hip_com, float),
            "thigh": o["kfe"] / 2 if self.thigh_com is None else np.asarray(self.thigh_com, float),
            "shank": o["foot"] / 2 if self.shank_com is None else np.asarray(self.shank_com, float),
        }
        return {k: m * v for k, v in lf.items()}

    def foot_sphere_center(self, leg: str) -> np.ndarray:
        """Foot sphere centre of `leg` in its shank frame."""
        return self.leg_offsets(leg)["foot"] + np.array([0.0, 0.0, self.foot_contact_lift])

    @property
    def total_mass(self) -> float:
        return float(self.base_mass + 4 * (self.hip_mass + self.thigh_mass + self.shank_mass))

    # YAML --------------------------------------------------------------------
    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> Morphology:
        if not isinstance(data, dict):
            raise MorphologyError(f"morphology: expected a mapping of fields, got {type(data).__name__}")
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise MorphologyError(f"morphology: unknown field(s) {unknown}; known fields: {sorted(known)}")
        missing = sorted(
            f.name
            for f in dataclasses.fields(cls)
            if f.name not in data and f.name != "name" and not _optional(f)
        )
        if missing:
            raise MorphologyError(f"morphology: missing field(s) {missing}")
        return cls(**data)

    def save_yaml(self, path: str | Path) -> None:
        """Write the morphology as YAML atomically (a temp file, then rename)."""
        path = Path(path)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(yaml.safe_dump(self.to_dict(), sort_keys=False))
        tmp.replace(path)

    @classmethod
    def load_yaml(cls, path: str | Path) -> Morphology:
        with open(path) as f:
            data = yaml.safe_load(f)
        return cls.from_dict(data)


def _optional(f: dataclasses.Field) -> bool:
    return f.default is None


# ----------------------------------------------------------------------------
# Validation: every field is checked with a message naming it and its range.

_POSITIVE_SCALARS = (
    "base_mass", "hip_mass", "thigh_mass", "shank_mass",
    "foot_radius", "thigh_radius", "shank_radius",
)


def _as_vector(m: Morphology, name: str, n: int) -> np.ndarray:
    value = getattr(m, name)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise MorphologyError(f"{name}: expected {n} numbers, got {value!r}") from None
    if arr.shape != (n,):
        raise MorphologyError(f"{name}: expected {n} numbers, got {value!r}")
    if not np.all(np.isfinite(arr)):
        raise MorphologyError(f"{name}: every entry must be finite, got {value!r}")
    return arr


def validate(m: Morphology) -> None:
    """Raise :class:`MorphologyError` naming the first bad field and its allowed range."""
    if not isinstance(m.name, str) or not m.name or not all(c.isalnum() or c == "_" for c in m.name):
        raise MorphologyError(f"name: must be a non-empty string of letters, digits and '_', got {m.name!r}")
    for name in _POSITIVE_SCALARS:
        v = getattr(m, name)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or v <= 0:
            raise MorphologyError(f"{name}: must be a finite number > 0, got {v!r}")
    lift = m.foot_contact_lift
    if not isinstance(lift, (int, float)) or not math.isfinite(lift) or lift < 0:
        raise MorphologyError(f"foot_contact_lift: must be a finite number >= 0, got {lift!r}")
    size = _as_vector(m, "base_size", 3)
    if np.any(size <= 0):
        raise MorphologyError(f"base_size: every entry must be > 0 m, got {m.base_size!r}")
    _as_vector(m, "base_com", 3)
    if m.base_inertia is not None:
        inertia = _as_vector(m, "base_inertia", 3)
        a, b, c = inertia
        if np.any(inertia <= 0) or a + b < c or a + c < b or b + c < a:
            raise MorphologyError(
                f"base_inertia: principal moments must be > 0 and satisfy the triangle inequality, got {m.base_inertia!r}"
            )
    for name in ("hip_position", "hfe_offset", "kfe_offset", "foot_offset"):
        _as_vector(m, name, 3)
    for name in ("hip_com", "thigh_com", "shank_com"):
        if getattr(m, name) is not None:
            _as_vector(m, name, 3)
    if np.linalg.norm(m.kfe_offset) <= 0 or np.linalg.norm(m.foot_offset) <= 0:
        raise MorphologyError("kfe_offset/foot_offset: thigh and shank lengths must be > 0 m")
    lower = _as_vector(m, "joint_lower", NUM_JOINTS)
    upper = _as_vector(m, "joint_upper", NUM_JOINTS)
    bad = np.flatnonzero(lower >= upper)
    if bad.size:
        j = JOINT_NAMES[bad[0]]
        raise MorphologyError(f"joint_lower/joint_upper: {j} needs lower < upper, got [{lower[bad[0]]}, {upper[bad[0]]}]")
    for name in ("velocity_limit", "torque_limit", "kp"):
        arr = _as_vector(m, name, NUM_JOINTS)
        if np.any(arr <= 0):
            j = JOINT_NAMES[int(np.argmin(arr))]
            raise MorphologyError(f"{name}: every entry must be > 0, got {arr.min()} at {j}")
    kd = _as_vector(m, "kd", NUM_JOINTS)
    if np.any(kd < 0):
        raise MorphologyError(f"kd: every entry must be >= 0, got {kd.min()}")
    q = _as_vector(m, "nominal_q", NUM_JOINTS)
    outside = np.flatnonzero((q < lower) | (q > upper))
    if outside.size:
        i = outside[0]
        raise MorphologyError(
            f"nominal_q: {JOINT_NAMES[i]} = {q[i]} is outside its joint range [{lower[i]}, {upper[i]}]"
        )
