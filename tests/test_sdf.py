import numpy as np
import pytest
from pydrake.geometry import SceneGraph
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from models.kinematics import foot_positions
from models.morphology import JOINT_NAMES, LEG_NAMES
from models.reference_robots import REFERENCE_ROBOTS, reference_robot
from models.sdf import morphology_to_sdf

_KEEP_ALIVE = []  # the plant holds a raw pointer to its SceneGraph


def _plant(m):
    plant = MultibodyPlant(0.005)
    scene_graph = SceneGraph()
    _KEEP_ALIVE.append(scene_graph)
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    (instance,) = Parser(plant).AddModelsFromString(morphology_to_sdf(m), "sdf")
    plant.Finalize()
    return plant, instance


@pytest.mark.parametrize("name", list(REFERENCE_ROBOTS))
def test_parses_with_drake_mass(name):
    m = reference_robot(name)
    plant, instance = _plant(m)
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context, [instance]) == pytest.approx(m.total_mass, rel=1e-9)
    assert plant.num_positions(instance) == 19 and plant.num_velocities(instance) == 18


def test_actuators_carry_gains_limits_in_joint_order():
    m = reference_robot("laikago")
    plant, instance = _plant(m)
    actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices(instance)]
    assert [a.name() for a in actuators] == list(JOINT_NAMES)
    for i, a in enumerate(actuators):
        assert a.has_controller()
        assert a.get_controller_gains().p == pytest.approx(m.kp[i])
        assert a.get_controller_gains().d == pytest.approx(m.kd[i])
        assert a.effort_limit() == pytest.approx(m.torque_limit[i])
        joint = a.joint()
        assert joint.position_lower_limits()[0] == pytest.approx(m.joint_lower[i])
        assert joint.position_upper_limits()[0] == pytest.approx(m.joint_upper[i])
        assert joint.position_start() == 7 + i  # plant positions follow JOINT_NAMES


@pytest.mark.parametrize("name", ["a1", "anymal_c"])
def test_drake_kinematics_match_numpy(name):
    m = reference_robot(name)
    plant, instance = _plant(m)
    context = plant.CreateDefaultContext()
    q = np.concatenate([[1, 0, 0, 0, 0, 0, 0], m.nominal_q])
    plant.SetPositions(context, instance, q)
    feet = foot_positions(m)
    for i, leg in enumerate(LEG_NAMES):
        shank = plant.GetFrameByName(f"{leg}_shank", instance)
        p = plant.CalcPointsPositions(context, shank, m.foot_sphere_center(leg), plant.world_frame())
        np.testing.assert_allclose(p.ravel(), feet[i], atol=1e-9)
