"""The paper's reference quadrupeds, from the sourced sheet `shared/reference/robots.md`.

Masses are the *merged moving bodies* of the sheet (each link lumped with the
links fixed to it, as Isaac Gym and RaiSim see them), so base + 4 (hip +
thigh + shank) is the published total. Offsets, foot radii, limits, gains and
nominal angles are the sheet's values for the first leg; base boxes are the
simplified collision boxes of the URDFs (the paper trains on simplified
models). Training references: A1, Aliengo, ANYmal B, ANYmal C. Laikago is the
unseen test robot.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from models.morphology import Morphology


def _legs(front: list[float], hind: list[float] | None = None, mirror_haa: bool = True) -> list[float]:
    """12-vector LF, RF, LH, RH from the left legs' HAA/HFE/KFE; right legs flip the HAA sign."""
    hind = front if hind is None else hind
    s = -1.0 if mirror_haa else 1.0
    return [*front, s * front[0], *front[1:], *hind, s * hind[0], *hind[1:]]


def _haa_limits(lower_left: float, upper_left: float, hfe: tuple, kfe: tuple):
    """(lower, upper) 12-vectors; a right leg's HAA range is the mirror of the left one."""
    lower = [lower_left, *hfe[:1], kfe[0], -upper_left, hfe[0], kfe[0]] * 2
    upper = [upper_left, hfe[1], kfe[1], -lower_left, hfe[1], kfe[1]] * 2
    return lower, upper


def a1() -> Morphology:
    # legged_gym a1.urdf (= unitree_ros a1.urdf @5346d551); pose and gains from a1_config.py.
    lower, upper = _haa_limits(-0.802851, 0.802851, (-1.047198, 4.18879), (-2.696534, -0.916298))
    return Morphology(
        name="a1",
        base_size=[0.267, 0.194, 0.114],
        base_mass=4.714, base_com=[0.012728, 0.002186, 0.000515],
        hip_position=[0.183, 0.047, 0.0], hfe_offset=[0.0, 0.08505, 0.0],
        kfe_offset=[0.0, 0.0, -0.2], foot_offset=[0.0, 0.0, -0.2],
        foot_radius=0.02,
        hip_mass=0.696, thigh_mass=1.013, shank_mass=0.226,
        thigh_radius=0.02, shank_radius=0.012,
        joint_lower=lower, joint_upper=upper,
        velocity_limit=[52.4, 28.6, 28.6] * 4, torque_limit=[20.0, 55.0, 55.0] * 4,
        kp=[20.0] * 12, kd=[0.5] * 12,
        nominal_q=_legs([0.1, 0.8, -1.5], [0.1, 1.0, -1.5]),
    )


def aliengo() -> Morphology:
    # unitree_ros aliengo.urdf; the URDF thigh joint is continuous, so the thigh range is the
    # SDK's hardware range (aliengo_const.h). Pose and gains: legged_gym PR #65 (weakly sourced).
    lower, upper = _haa_limits(-1.2217, 1.2217, (-0.524, 3.927), (-2.775, -0.646))
    return Morphology(
        name="aliengo",
        base_size=[0.647, 0.15, 0.112],
        base_mass=12.229, base_com=[0.00839, 0.003655, 0.00026],
        hip_position=[0.2407, 0.051, 0.0], hfe_offset=[0.0, 0.0868, 0.0],
        kfe_offset=[0.0, 0.0, -0.25], foot_offset=[0.0, 0.0, -0.25],
        foot_radius=0.0265,
        hip_mass=2.139, thigh_mass=0.771, shank_mass=0.267,
        thigh_radius=0.025, shank_radius=0.015,
        joint_lower=lower, joint_upper=upper,
        velocity_limit=[20.0, 20.0, 15.89] * 4, torque_limit=[35.278, 35.278, 44.4] * 4,
        kp=[60.0] * 12, kd=[0.5] * 12,
        nominal_q=_legs([0.0, 0.8, -1.25], [0.0, 1.2, -1.25]),
    )


def laikago() -> Morphology:
    # unitree_ros laikago.urdf; HAA limits are asymmetric left/right (mirrored here);
    # pose and per-joint gains from unitree_controller body.cpp ("only for reference").
    lower, upper = _haa_limits(-0.873, 1.047, (-0.524, 3.927), (-2.775, -0.611))
    return Morphology(
        name="laikago",
        base_size=[0.5617, 0.172, 0.1],
        base_mass=13.733, base_com=[0.002284, -0.000041, 0.025165],
        hip_position=[0.21935, 0.0875, 0.0], hfe_offset=[0.0, 0.037, 0.0],
        kfe_offset=[0.0, 0.0, -0.25], foot_offset=[0.0, 0.0, -0.25],
        foot_radius=0.0265,
        hip_mass=1.096, thigh_mass=1.528, shank_mass=0.301,
        thigh_radius=0.025, shank_radius=0.015,
        joint_lower=lower, joint_upper=upper,
        velocity_limit=[52.4, 28.6, 28.6] * 4, torque_limit=[20.0, 55.0, 55.0] * 4,
        kp=[70.0, 180.0, 300.0] * 4, kd=[3.0, 8.0, 15.0] * 4,
        nominal_q=_legs([0.0, 0.67, -1.3]),
    )


def anymal_b() -> Morphology:
    # legged_gym anymal_b.urdf; URDF position limits are +-9.42 rad (effectively none).
    # The foot sphere sits 0.02325 m up the shank from the FOOT frame. Velocity limits as
    # published: 15 rad/s on LF/LH/RH_HAA, 20 on RF_HAA and every HFE/KFE.
    return Morphology(
        name="anymal_b",
        base_size=[0.531, 0.27, 0.24],
        base_mass=16.794, base_com=[-0.001961, -0.001413, 0.050207],
        hip_position=[0.277, 0.116, 0.0], hfe_offset=[0.0635, 0.041, 0.0],
        kfe_offset=[0.0, 0.109, -0.25], foot_offset=[0.1, -0.02, -0.32125],
        foot_contact_lift=0.02325, foot_radius=0.031,
        hip_mass=1.425, thigh_mass=1.635, shank_mass=0.397,
        thigh_radius=0.03, shank_radius=0.02,
        joint_lower=[-9.42] * 12, joint_upper=[9.42] * 12,
        velocity_limit=[15.0, 20.0, 20.0, 20.0, 20.0, 20.0, 15.0, 20.0, 20.0, 15.0, 20.0, 20.0],
        torque_limit=[80.0] * 12,
        kp=[80.0] * 12, kd=[2.0] * 12,
        nominal_q=_legs([0.0, 0.4, -0.8], [0.0, -0.4, 0.8]),
    )


def anymal_c() -> Morphology:
    # legged_gym anymal_c.urdf (no position limits there; ranges from ANYbotics'
    # anymal_c_simple_description). The merged base includes the four 2.04 kg HAA drives.
    lower, upper = _haa_limits(-0.72, 0.49, (-9.4248, 9.4248), (-9.4248, 9.4248))
    return Morphology(
        name="anymal_c",
        base_size=[0.70, 0.24, 0.18],
        base_mass=26.373, base_com=[-0.017794, -0.000178, 0.008504],
        hip_position=[0.2999, 0.104, 0.0], hfe_offset=[0.0599, 0.08381, 0.0],
        kfe_offset=[0.0, 0.1003, -0.285], foot_offset=[0.08795, 0.01305, -0.33797],
        foot_contact_lift=0.0225, foot_radius=0.03,
        hip_mass=2.781, thigh_mass=3.071, shank_mass=0.588,
        thigh_radius=0.035, shank_radius=0.02,
        joint_lower=lower, joint_upper=upper,
        velocity_limit=[20.0] * 12, torque_limit=[80.0] * 12,
        kp=[80.0] * 12, kd=[2.0] * 12,
        nominal_q=_legs([0.0, 0.4, -0.8], [0.0, -0.4, 0.8]),
    )


@dataclass(frozen=True)
class ReferenceRobot:
    name: str
    role: str  # "train" or "test"
    display_name: str
    published_total_mass: float  # kg, sum of all URDF links (robots.md)
    build: callable


REFERENCE_ROBOTS: dict[str, ReferenceRobot] = {
    r.name: r
    for r in (
        ReferenceRobot("a1", "train", "Unitree A1", 12.454, a1),
        ReferenceRobot("aliengo", "train", "Unitree Aliengo", 24.937, aliengo),
        ReferenceRobot("anymal_b", "train", "ANYbotics ANYmal B", 30.621, anymal_b),
        ReferenceRobot("anymal_c", "train", "ANYbotics ANYmal C", 52.135, anymal_c),
        ReferenceRobot("laikago", "test", "Unitree Laikago", 25.433, laikago),
    )
}
TRAINING_ROBOTS = tuple(n for n, r in REFERENCE_ROBOTS.items() if r.role == "train")
DEFAULT_ROBOT = "a1"


def reference_robot(name: str) -> Morphology:
    """A fresh Morphology of a reference robot; unknown names list the known ones."""
    key = name.strip().lower().replace("-", "_")
    if key not in REFERENCE_ROBOTS:
        raise KeyError(f"unknown robot {name!r}; known robots: {', '.join(REFERENCE_ROBOTS)}")
    return REFERENCE_ROBOTS[key].build()


def is_morphology_file(robot: str) -> bool:
    """Whether `robot` names a morphology YAML file rather than a reference robot."""
    return str(robot).endswith((".yaml", ".yml"))


def robot_morphology(robot: str) -> Morphology:
    """A reference robot by name, or the Morphology saved in a YAML file (a name ending in .yaml or
    .yml, e.g. written by Morphology.save_yaml): what `ppal simulate --robot` and `ppal evaluate
    --robots` accept, so a user's own robot is simulated and evaluated like a reference."""
    if is_morphology_file(robot):
        if not Path(robot).is_file():
            raise ValueError(f"robot: no such morphology file {robot}")
        return Morphology.load_yaml(robot)
    return reference_robot(robot)
