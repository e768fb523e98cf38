import numpy as np
import pytest

from models.reference_robots import REFERENCE_ROBOTS, TRAINING_ROBOTS, reference_robot

SHEET_KEYS = {"a1": "unitree_a1", "aliengo": "unitree_aliengo", "laikago": "unitree_laikago",
              "anymal_b": "anybotics_anymal_b", "anymal_c": "anybotics_anymal_c"}


def test_roles():
    assert set(TRAINING_ROBOTS) == {"a1", "aliengo", "anymal_b", "anymal_c"}
    assert REFERENCE_ROBOTS["laikago"].role == "test"


def test_unknown_robot_lists_known_names():
    with pytest.raises(KeyError, match="known robots: a1, aliengo, anymal_b, anymal_c, laikago"):
        reference_robot("spot")


@pytest.mark.parametrize("name", list(REFERENCE_ROBOTS))
def test_values_against_sheet(name, robots_sheet):
    sheet = robots_sheet[SHEET_KEYS[name]]
    m = reference_robot(name)
    assert m.total_mass == pytest.approx(sheet["total_mass_kg"], rel=0.03)
    first = next(iter(sheet["haa_joint_origin_in_base_m"]))
    np.testing.assert_allclose(m.hip_position, sheet["haa_joint_origin_in_base_m"][first], atol=1e-4)
    np.testing.assert_allclose(m.hfe_offset, sheet["hfe_offset_from_haa_m"][first], atol=1e-4)
    np.testing.assert_allclose(m.kfe_offset, sheet["kfe_offset_from_hfe_m"][first], atol=1e-4)
    np.testing.assert_allclose(m.foot_offset, sheet["foot_offset_from_kfe_m"][first], atol=1e-4)
    assert m.foot_radius == pytest.approx(sheet["foot_collision_radius_m"])
    limits = sheet["joint_limits_first_leg"]
    for k, joint in enumerate(("HAA", "HFE", "KFE")):
        assert m.torque_limit[k] == pytest.approx(limits[joint]["effort_Nm"], rel=1e-3)
        if limits[joint].get("lower_rad") is not None and limits[joint].get("urdf_joint_type") != "continuous":
            assert m.joint_lower[k] == pytest.approx(limits[joint]["lower_rad"], abs=1e-3)
            assert m.joint_upper[k] == pytest.approx(limits[joint]["upper_rad"], abs=1e-3)
    q_sheet = sheet["fk_nominal"]["q_rad"]
    lf = [v for k, v in q_sheet.items() if k.startswith(("FL", "LF"))]
    np.testing.assert_allclose(m.nominal_q[:3], lf, atol=1e-9)
