import dataclasses
import math

import numpy as np
import pytest

from models.descriptor import DESCRIPTOR_NAMES, DESCRIPTOR_SIZE, descriptor
from models.kinematics import foot_positions, nominal_standing_height
from models.morphology import JOINT_NAMES, Morphology, MorphologyError
from models.reference_robots import REFERENCE_ROBOTS, reference_robot


def test_joint_order():
    assert JOINT_NAMES[:3] == ("LF_HAA", "LF_HFE", "LF_KFE")
    assert JOINT_NAMES[-1] == "RH_KFE" and len(JOINT_NAMES) == 12


def test_yaml_round_trip(tmp_path):
    m = reference_robot("anymal_c")
    path = tmp_path / "anymal_c.yaml"
    m.save_yaml(path)
    assert Morphology.load_yaml(path) == m
    assert not (tmp_path / "anymal_c.yaml.tmp").exists()


@pytest.mark.parametrize(
    "field, value, fragment",
    [
        ("base_mass", -1.0, "base_mass: must be a finite number > 0"),
        ("thigh_mass", float("nan"), "thigh_mass"),
        ("foot_radius", 0.0, "foot_radius"),
        ("kp", [20.0] * 11, "kp: expected 12 numbers"),
        ("torque_limit", [20.0] * 11 + [0.0], "torque_limit: every entry must be > 0"),
        ("base_size", [0.3, 0.2, math.inf], "base_size"),
        ("nominal_q", [0.0, 0.8, -3.5] * 4, "nominal_q: LF_KFE"),
    ],
)
def test_bad_field_names_the_field(field, value, fragment):
    with pytest.raises(MorphologyError, match=fragment.replace("(", r"\(")):
        dataclasses.replace(reference_robot("a1"), **{field: value})


def test_yaml_missing_and_unknown_fields(tmp_path):
    data = reference_robot("a1").to_dict()
    del data["shank_mass"]
    with pytest.raises(MorphologyError, match=r"missing field\(s\) \['shank_mass'\]"):
        Morphology.from_dict(data)
    data = reference_robot("a1").to_dict() | {"wheel_radius": 0.1}
    with pytest.raises(MorphologyError, match="unknown field"):
        Morphology.from_dict(data)


def test_descriptor_by_hand_a1():
    """o_m of A1, written out from robots.md by hand."""
    expected = [
        0.012728, 0.002186, 0.000515,  # base COM
        4.714, 0.696, 1.013, 0.226,  # masses base, hip, thigh, shank (+foot)
        0.183, 0.047, 0.0,  # q1: HAA in base
        0.0, 0.08505, 0.0,  # q2: HFE from HAA
        0.0, 0.0, -0.2,  # q3: KFE from HFE
        -0.2,  # foot z from KFE
    ]
    o_m = descriptor(reference_robot("a1"))
    assert o_m.shape == (DESCRIPTOR_SIZE,) == (17,)
    assert len(DESCRIPTOR_NAMES) == 17
    np.testing.assert_allclose(o_m, expected)


# Foot (x, y) at the nominal pose and implied standing height, from robots.md.
# ANYmal's published xy is the FOOT frame; its contact sphere sits a little up the shank.
SHEET_FK = {
    "a1": ((0.1684, 0.1608), (-0.2554, 0.1599), 0.2980),
    "aliengo": ((0.1701, 0.1378), (-0.4612, 0.1378), 0.3963),
    "laikago": ((0.2114, 0.1245), (-0.2273, 0.1245), 0.4245),
    "anymal_b": (None, None, 0.4968),
    "anymal_c": (None, None, 0.5488),
}


@pytest.mark.parametrize("name", list(REFERENCE_ROBOTS))
def test_kinematics_against_sheet(name):
    front, hind, height = SHEET_FK[name]
    m = reference_robot(name)
    feet = foot_positions(m)
    if front is not None:
        np.testing.assert_allclose(feet[0, :2], front, atol=1e-4)
        np.testing.assert_allclose(feet[2, :2], hind, atol=1e-4)
    assert nominal_standing_height(m) == pytest.approx(height, abs=1e-4)
    # Mirror symmetry: right legs flip y.
    np.testing.assert_allclose(feet[1], feet[0] * [1, -1, 1], atol=1e-12)
