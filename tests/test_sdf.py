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


def _geometry(plant, instance, body_name, inspector):
    (gid,) = [g for g in plant.GetCollisionGeometriesForBody(plant.GetBodyByName(body_name, instance))
              if not inspector.GetName(g).endswith("_foot_collision")]
    return gid


def test_base_never_collides_with_thighs_but_every_other_pair_still_does():
    m = reference_robot("a1")
    plant, instance = _plant(m)
    inspector = _KEEP_ALIVE[-1].model_inspector()
    base = _geometry(plant, instance, "base", inspector)
    thighs = [_geometry(plant, instance, f"{leg}_thigh", inspector) for leg in LEG_NAMES]
    shanks = [_geometry(plant, instance, f"{leg}_shank", inspector) for leg in LEG_NAMES]
    assert all(inspector.CollisionFiltered(base, t) for t in thighs)
    assert not any(inspector.CollisionFiltered(base, s) for s in shanks)
    assert not inspector.CollisionFiltered(thighs[0], thighs[1])  # LF against RF: legs crossing
    assert not inspector.CollisionFiltered(shanks[0], shanks[2])  # LF against LH


def test_sampled_thigh_inside_the_trunk_is_not_a_self_collision():
    """A wide trunk with a short HFE offset (within the sampling ranges) puts the thigh capsule
    against the base box (already at the nominal pose; HAA swung in presses it deeper); only the
    filter keeps that from being a contact."""
    from pydrake.geometry import CollisionFilterDeclaration, GeometrySet
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    from models.sampling import identity_factors, morphology_from_factors

    factors = identity_factors()
    factors[0], factors[4] = 1.15, 0.8  # hip_position (and trunk width) up, HFE offset down
    m = morphology_from_factors(reference_robot("a1"), factors)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    (instance,) = Parser(plant).AddModelsFromString(morphology_to_sdf(m), "sdf")
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    q = np.concatenate([[1, 0, 0, 0, 0, 0, 1.0], m.nominal_q])
    q[7 + 3] += 0.3  # RF HAA: the thigh swings in towards the trunk
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q)
    sg_context = scene_graph.GetMyMutableContextFromRoot(context)
    query = lambda: scene_graph.get_query_output_port().Eval(sg_context).ComputePointPairPenetration()
    assert query() == []
    inspector = scene_graph.model_inspector()
    base = _geometry(plant, instance, "base", inspector)
    rf_thigh = _geometry(plant, instance, "RF_thigh", inspector)
    scene_graph.collision_filter_manager(sg_context).Apply(
        CollisionFilterDeclaration().AllowBetween(GeometrySet(base), GeometrySet(rf_thigh)))
    assert {frozenset((p.id_A, p.id_B)) for p in query()} == {frozenset((base, rf_thigh))}
