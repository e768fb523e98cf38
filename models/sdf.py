"""SDFormat generation: a Morphology becomes a model string for Drake's Parser.

Bodies: ``base`` (floating), and per leg ``{leg}_hip``, ``{leg}_thigh``,
``{leg}_shank``; joints ``{leg}_{HAA,HFE,KFE}`` with actuators of the same
name, PD gains (``drake:controller_gains``) and effort limits, so the plant
runs the joint PD implicitly at the physics rate. Collision geometry: the
base box, thigh and shank capsules and the foot sphere ``{leg}_foot``
(collision names end in ``_collision``; only ``*_foot_collision`` may touch
the ground). Inertias are those of the simplified solids.

Collision filtering: besides Drake's default (a body against its parent and
children), the base never collides with the thighs. The thigh capsule starts
at the HFE joint, which on the real robots sits outside the trunk behind the
hip drive; the base box and the sampled link offsets (hip position and base
width scaled together, HFE offset scaled apart) put that joint inside or
against the box for about one sampled robot in six once HAA moves, a contact
no real robot has. It used to end training episodes one step after reset.
Every other pair (base-shank, leg-leg) stays a real self-collision.
"""

from __future__ import annotations

import math

import numpy as np

from models.morphology import JOINT_TYPES, LEG_NAMES, Morphology

_AXES = {"HAA": "1 0 0", "HFE": "0 1 0", "KFE": "0 1 0"}
_COLORS = {"base": "0.15 0.35 0.6 1", "thigh": "0.8 0.5 0.1 1", "shank": "0.3 0.3 0.3 1",
           "foot": "0.1 0.1 0.1 1", "hip": "0.5 0.5 0.55 1"}


def _v(x) -> str:
    return " ".join(f"{float(a):.9g}" for a in x)


def _rpy_z_to(d: np.ndarray) -> tuple[float, float, float]:
    """Roll-pitch-yaw of a frame whose z axis points along `d` (for capsules)."""
    d = d / np.linalg.norm(d)
    roll = math.asin(max(-1.0, min(1.0, -d[1])))
    pitch = math.atan2(d[0], d[2])
    return roll, pitch, 0.0


def rod_inertia(mass: float, vec: np.ndarray, radius: float) -> np.ndarray:
    """Inertia (3x3, about its COM) of a solid cylinder of `radius` along `vec`."""
    length = float(np.linalg.norm(vec))
    d = vec / length if length > 1e-9 else np.array([0.0, 0.0, 1.0])
    i_axial = 0.5 * mass * radius**2
    i_perp = mass * (3 * radius**2 + length**2) / 12.0
    return i_perp * (np.eye(3) - np.outer(d, d)) + i_axial * np.outer(d, d)


def box_inertia(mass: float, size) -> np.ndarray:
    x, y, z = size
    return np.diag([mass * (y * y + z * z), mass * (x * x + z * z), mass * (x * x + y * y)]) / 12.0


def _inertial(mass: float, com, inertia: np.ndarray) -> str:
    i = inertia
    return (
        f"<inertial><pose>{_v(com)} 0 0 0</pose><mass>{mass:.9g}</mass><inertia>"
        f"<ixx>{i[0,0]:.9g}</ixx><ixy>{i[0,1]:.9g}</ixy><ixz>{i[0,2]:.9g}</ixz>"
        f"<iyy>{i[1,1]:.9g}</iyy><iyz>{i[1,2]:.9g}</iyz><izz>{i[2,2]:.9g}</izz>"
        "</inertia></inertial>"
    )


def _capsule(name: str, start: np.ndarray, end: np.ndarray, radius: float, color: str) -> str:
    mid = (start + end) / 2
    length = float(np.linalg.norm(end - start))
    rpy = _rpy_z_to(end - start)
    shape = f"<geometry><capsule><radius>{radius:.9g}</radius><length>{length:.9g}</length></capsule></geometry>"
    pose = f"<pose>{_v(mid)} {_v(rpy)}</pose>"
    return (
        f"<collision name='{name}_collision'>{pose}{shape}</collision>"
        f"<visual name='{name}_visual'>{pose}{shape}<material><diffuse>{color}</diffuse></material></visual>"
    )


def _leg_links(m: Morphology, leg: str) -> str:
    o = m.leg_offsets(leg)
    coms = m.link_coms(leg)
    p_hip = o["hip"]
    p_thigh = p_hip + o["hfe"]
    p_shank = p_thigh + o["kfe"]
    hip_r = 1.2 * m.thigh_radius
    parts = []
    # Hip: the HAA drive and the link out to HFE. No collision: its neighbours are the
    # base and thigh, which it always touches.
    hip_vec = o["hfe"] if np.linalg.norm(o["hfe"]) > 1e-6 else np.array([0, 0.01, 0])
    hip_vis = (
        f"<visual name='{leg}_hip_visual'><pose>0 0 0 0 {math.pi/2:.9g} 0</pose><geometry><cylinder>"
        f"<radius>{hip_r:.9g}</radius><length>{2*hip_r:.9g}</length></cylinder></geometry>"
        f"<material><diffuse>{_COLORS['hip']}</diffuse></material></visual>"
    )
    parts.append(
        f"<link name='{leg}_hip'><pose>{_v(p_hip)} 0 0 0</pose>"
        f"{_inertial(m.hip_mass, coms['hip'], rod_inertia(m.hip_mass, hip_vec, hip_r))}{hip_vis}</link>"
    )
    thigh = _capsule(f"{leg}_thigh", np.zeros(3), o["kfe"], m.thigh_radius, _COLORS["thigh"])
    parts.append(
        f"<link name='{leg}_thigh'><pose>{_v(p_thigh)} 0 0 0</pose>"
        f"{_inertial(m.thigh_mass, coms['thigh'], rod_inertia(m.thigh_mass, o['kfe'], m.thigh_radius))}"
        f"{thigh}</link>"
    )
    # The shank capsule stops short of the foot so that only the sphere touches the ground.
    foot_c = m.foot_sphere_center(leg)
    d = foot_c / np.linalg.norm(foot_c)
    shank_end = foot_c - d * min(2.0 * m.foot_radius, 0.5 * np.linalg.norm(foot_c))
    shank = _capsule(f"{leg}_shank", np.zeros(3), shank_end, m.shank_radius, _COLORS["shank"])
    sphere = f"<geometry><sphere><radius>{m.foot_radius:.9g}</radius></sphere></geometry>"
    foot = (
        f"<collision name='{leg}_foot_collision'><pose>{_v(foot_c)} 0 0 0</pose>{sphere}</collision>"
        f"<visual name='{leg}_foot_visual'><pose>{_v(foot_c)} 0 0 0</pose>{sphere}"
        f"<material><diffuse>{_COLORS['foot']}</diffuse></material></visual>"
    )
    parts.append(
        f"<link name='{leg}_shank'><pose>{_v(p_shank)} 0 0 0</pose>"
        f"{_inertial(m.shank_mass, coms['shank'], rod_inertia(m.shank_mass, o['foot'], m.shank_radius))}"
        f"{shank}{foot}</link>"
    )
    return "".join(parts)


def _leg_joints(m: Morphology, leg: str, leg_index: int, pd_in_plant: bool) -> str:
    parents = {"HAA": "base", "HFE": f"{leg}_hip", "KFE": f"{leg}_thigh"}
    children = {"HAA": f"{leg}_hip", "HFE": f"{leg}_thigh", "KFE": f"{leg}_shank"}
    out = []
    for k, jt in enumerate(JOINT_TYPES):
        i = 3 * leg_index + k
        out.append(
            f"<joint name='{leg}_{jt}' type='revolute'><parent>{parents[jt]}</parent>"
            f"<child>{children[jt]}</child><axis><xyz>{_AXES[jt]}</xyz><limit>"
            f"<lower>{m.joint_lower[i]:.9g}</lower><upper>{m.joint_upper[i]:.9g}</upper>"
            f"<effort>{m.torque_limit[i]:.9g}</effort><velocity>{m.velocity_limit[i]:.9g}</velocity>"
            f"</limit></axis>"
            + (f"<drake:controller_gains p='{m.kp[i]:.9g}' d='{m.kd[i]:.9g}'/>" if pd_in_plant else "")
            + "</joint>"
        )
    return "".join(out)


def morphology_to_sdf(m: Morphology, pd_in_plant: bool = True) -> str:
    """The SDFormat (1.9) string of `m`; its model is named `m.name`.

    With `pd_in_plant` False the actuators carry no PD gains: the plant is torque
    controlled (for the JointPdController / ActuatorNetwork LeafSystems).
    """
    base_inertia = (
        box_inertia(m.base_mass, m.base_size) if m.base_inertia is None else np.diag(m.base_inertia)
    )
    box = f"<geometry><box><size>{_v(m.base_size)}</size></box></geometry>"
    base = (
        f"<link name='base'>{_inertial(m.base_mass, m.base_com, base_inertia)}"
        f"<collision name='base_collision'>{box}</collision>"
        f"<visual name='base_visual'>{box}<material><diffuse>{_COLORS['base']}</diffuse></material></visual>"
        "</link>"
    )
    legs = "".join(_leg_links(m, leg) for leg in LEG_NAMES)
    joints = "".join(_leg_joints(m, leg, i, pd_in_plant) for i, leg in enumerate(LEG_NAMES))
    return (
        "<?xml version='1.0'?><sdf version='1.9' xmlns:drake='http://drake.mit.edu'>"
        f"<model name='{m.name}'>{base}{legs}{joints}{_collision_filters()}</model></sdf>"
    )


def _collision_filters() -> str:
    """Base against thighs excluded (see the module docstring); thighs still collide with each other."""
    thighs = "".join(f"<drake:member>{leg}_thigh</drake:member>" for leg in LEG_NAMES)
    return (
        "<drake:collision_filter_group name='trunk'><drake:member>base</drake:member>"
        "<drake:ignored_collision_filter_group>thighs</drake:ignored_collision_filter_group>"
        "</drake:collision_filter_group>"
        f"<drake:collision_filter_group name='thighs'>{thighs}</drake:collision_filter_group>"
    )
