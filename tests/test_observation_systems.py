import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from diagrams.simulation import make_simulation_diagram
from diagrams.standing import standing_joint_targets
from models.descriptor import descriptor
from models.kinematics import foot_positions
from models.reference_robots import reference_robot
from systems.observation_history import ObservationHistory
from systems.privileged_observation import PrivilegedObservation
from systems.proprioception import RobotStateToProprioception, robot_state_to_proprioception
from systems.velocity_command_source import CommandRanges, VelocityCommandSource, draw_command, first_change_time

QN = np.asarray(reference_robot("a1").nominal_q)


def _proprio(k: float) -> np.ndarray:
    """A proprioceptive state whose joint positions encode `k`, base level."""
    return np.concatenate([[1, 0, 0, 0], [0.1, 0.2, 0.3], QN + k, np.full(12, 2 * k)])


def test_observation_layout_by_hand():
    system = ObservationHistory(QN)
    context = system.CreateDefaultContext()
    # Base rolled +90 deg about x: the world z axis is the base's -y... expressed in base: (0, 1, 0)? check by hand:
    # R_WB = Rx(90): e_z^W in base = R_WB^T e_z = (0, sin90, cos90) = (0, 1, 0).
    s = np.sqrt(0.5)
    proprio = np.concatenate([[s, s, 0, 0], [0.1, -0.2, 0.3], QN + 0.05, np.arange(12.0)])
    system.get_input_port(0).FixValue(context, proprio)
    system.get_input_port(1).FixValue(context, [0.5, -0.25, 1.0])
    system.get_input_port(2).FixValue(context, QN + 0.1)
    o = system.GetOutputPort("observation").Eval(context)
    assert o.shape == (45,)
    np.testing.assert_allclose(o[0:3], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(o[3:6], [0.1, -0.2, 0.3])
    np.testing.assert_allclose(o[6:18], np.full(12, 0.05), atol=1e-12)
    np.testing.assert_allclose(o[18:30], np.arange(12.0))
    np.testing.assert_allclose(o[30:42], QN + 0.1)
    np.testing.assert_allclose(o[42:45], [0.5, -0.25, 1.0])


def test_history_order_spacing_and_start():
    builder = DiagramBuilder()
    history = builder.AddSystem(ObservationHistory(QN, control_period=0.01))
    builder.ExportInput(history.get_input_port(0), "proprioception")
    builder.ExportInput(history.get_input_port(1), "velocity_command")
    builder.ExportInput(history.get_input_port(2), "previous_joint_position_command")
    builder.ExportOutput(history.GetOutputPort("observation_history"), "observation_history")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.get_input_port(1).FixValue(context, np.zeros(3))
    diagram.get_input_port(2).FixValue(context, QN)
    simulator = Simulator(diagram, context)
    # At the start every entry repeats the current observation (no zero padding).
    diagram.get_input_port(0).FixValue(context, _proprio(0.0))
    h = diagram.get_output_port(0).Eval(context).reshape(6, 45)
    assert h.shape == (6, 45) and np.allclose(h, h[0])
    # Tick k (time 0.01 k) sees joint offset k/100; the history must hold them newest first.
    for k in range(8):
        diagram.get_input_port(0).FixValue(context, _proprio(k / 100))
        simulator.AdvanceTo(0.01 * k + 0.005)  # the update at 0.01 k has consumed input k
    diagram.get_input_port(0).FixValue(context, _proprio(8 / 100))
    h = diagram.get_output_port(0).Eval(context).reshape(6, 45)
    np.testing.assert_allclose(h[:, 6], [0.08, 0.07, 0.06, 0.05, 0.04, 0.03], atol=1e-12)


def test_history_sizes():
    system = ObservationHistory(QN)
    assert system.GetOutputPort("observation_history").size() == 270
    with pytest.raises(ValueError, match="nominal_q"):
        ObservationHistory(QN[:11])


def test_command_ranges_turn_fraction_adds_turns_in_place_and_keeps_the_other_draws():
    """turn_fraction p: about p of the draws turn in place (linear part exactly zero, yaw over its whole
    range); every draw that is not such a turn is the draw without it, so the streams of runs and
    evaluations with p = 0 are unchanged."""
    plain, turns = CommandRanges(zero_fraction=0.1), CommandRanges(zero_fraction=0.1, turn_fraction=0.2)
    a = np.array([draw_command(plain, 3, k) for k in range(4000)])
    b = np.array([draw_command(turns, 3, k) for k in range(4000)])
    in_place = np.all(b[:, :2] == 0, axis=1) & (b[:, 2] != 0)
    assert abs(in_place.mean() - 0.2) < 0.03 and np.abs(b[in_place, 2]).max() > 1.4
    np.testing.assert_array_equal(a[~in_place], b[~in_place])
    np.testing.assert_array_equal(a[in_place, 2], b[in_place, 2])  # the same yaw rates, linear part zeroed
    for bad in (-0.1, 0.95):
        with pytest.raises(ValueError, match=r"turn_fraction: must be in \[0, 1 - zero_fraction\] = \[0, 0.9\]"):
            CommandRanges(zero_fraction=0.1, turn_fraction=bad)


def test_command_ranges_zero_fraction_and_resampling():
    ranges = CommandRanges(zero_fraction=0.2)
    draws = np.array([draw_command(ranges, 11, k) for k in range(4000)])
    zero = np.all(draws == 0, axis=1)
    assert abs(zero.mean() - 0.2) < 0.03
    moving = draws[~zero]
    assert np.all(np.abs(moving) <= [1.0, 0.75, 1.5])
    assert np.all(np.abs(moving).max(axis=0) > [0.95, 0.7, 1.4])  # the whole range is used
    sweep = np.array([draw_command(CommandRanges(range_fraction=0.8), 1, k) for k in range(500)])
    assert np.all(np.abs(sweep) <= np.array([0.8, 0.6, 1.2]) + 1e-12)

    source = VelocityCommandSource(CommandRanges(zero_fraction=0.0), seed=5)
    context = source.CreateDefaultContext()
    simulator = Simulator(source, context)
    simulator.Initialize()
    seen = [source.get_output_port().Eval(context).copy()]
    for t in (3.99, 4.01, 7.99, 8.01):
        simulator.AdvanceTo(t)
        seen.append(source.get_output_port().Eval(context).copy())
    np.testing.assert_allclose(seen[0], seen[1])  # held for 4 s
    assert not np.allclose(seen[1], seen[2])  # resampled at 4 s
    np.testing.assert_allclose(seen[2], seen[3])
    assert not np.allclose(seen[3], seen[4])
    np.testing.assert_allclose(seen[2], draw_command(source.ranges, 5, 1))


def test_command_stream_reproducible_and_reseedable():
    source = VelocityCommandSource(seed=2)
    a, b = source.CreateDefaultContext(), source.CreateDefaultContext()
    for c in (a, b):
        Simulator(source, c).Initialize()
    np.testing.assert_allclose(source.get_output_port().Eval(a), source.get_output_port().Eval(b))
    source.SetSeed(b, 9)
    Simulator(source, b).Initialize()
    np.testing.assert_allclose(source.get_output_port().Eval(b), draw_command(source.ranges, 9, 0))


def test_random_first_change_desynchronises_episodes_and_keeps_the_period():
    """first_change_random (training only): each seed's first change on its own control tick in (0, 4] s,
    then every 4 s; the LeafSystem changes exactly when first_change_time says."""
    ranges = CommandRanges(zero_fraction=0.0, first_change_random=True)
    firsts = [first_change_time(ranges, seed, 0.01) for seed in range(200)]
    assert all(0 < t <= 4.0 + 1e-12 and abs(t / 0.01 - round(t / 0.01)) < 1e-9 for t in firsts)
    assert len(set(firsts)) > 150 and min(firsts) < 0.5 and max(firsts) > 3.5  # spread over the period
    assert first_change_time(ranges, 7, 0.01) == first_change_time(ranges, 7, 0.01)  # seeded
    assert first_change_time(CommandRanges(), 7, 0.01) == 4.0  # off: the paper's (and the evaluations') 4 s

    seed = 3
    first = first_change_time(ranges, seed, 0.01)
    source = VelocityCommandSource(ranges, seed=seed, tick=0.01)
    context = source.CreateDefaultContext()
    simulator = Simulator(source, context)
    simulator.Initialize()
    seen = []
    for t in (first - 0.005, first + 0.005, first + 3.995, first + 4.005):
        simulator.AdvanceTo(t)
        seen.append(source.get_output_port().Eval(context).copy())
    np.testing.assert_allclose(seen[0], draw_command(ranges, seed, 0))
    np.testing.assert_allclose(seen[1], draw_command(ranges, seed, 1))
    np.testing.assert_allclose(seen[2], draw_command(ranges, seed, 1))
    np.testing.assert_allclose(seen[3], draw_command(ranges, seed, 2))
    with pytest.raises(ValueError, match="tick"):
        VelocityCommandSource(ranges, seed=1)


def _privileged_diagram(include_heightmap):
    m = reference_robot("a1")
    sim = make_simulation_diagram(m)
    builder = DiagramBuilder()
    builder.AddSystem(sim.diagram)
    priv = builder.AddSystem(PrivilegedObservation(m, sim.terrain, sim.indices, include_heightmap))
    for name in ("robot_state", "body_poses", "contact_results"):
        builder.Connect(sim.diagram.GetOutputPort(name), priv.GetInputPort(name))
    builder.ExportInput(sim.diagram.GetInputPort("joint_position_command"), "joint_position_command")
    builder.ExportInput(priv.GetInputPort("observation"), "observation")
    if include_heightmap:
        builder.ExportInput(priv.GetInputPort("heightmap"), "heightmap")
    builder.ExportOutput(priv.get_output_port(), "critic_observation")
    return m, sim, builder.Build()


def test_privileged_fields_standing_a1():
    m, sim, diagram = _privileged_diagram(include_heightmap=True)
    context = diagram.CreateDefaultContext()
    sim.set_spawn_state(context)
    diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(m))
    o_h = np.arange(45.0)
    diagram.GetInputPort("observation").FixValue(context, o_h)
    diagram.GetInputPort("heightmap").FixValue(context, np.full(108, 0.3))
    Simulator(diagram, context).AdvanceTo(1.0)
    o_v = diagram.GetOutputPort("critic_observation").Eval(context)
    assert o_v.shape == (221,)
    np.testing.assert_allclose(o_v[0:3], 0, atol=0.02)  # standing still
    np.testing.assert_allclose(o_v[3:48], o_h)
    np.testing.assert_allclose(o_v[48:60], m.nominal_q)
    np.testing.assert_allclose(o_v[60:77], descriptor(m))
    np.testing.assert_array_equal(o_v[77:81], [1, 1, 1, 1])  # all feet on the ground
    np.testing.assert_allclose(o_v[81:85], 0.7)  # flat ground friction
    x = sim.diagram.GetOutputPort("robot_state").Eval(sim.diagram.GetMyContextFromRoot(context))
    # Foot heights in the base frame agree with the closed-form kinematics at the current joints.
    expected = foot_positions(m, x[7:19])[:, 2] - m.foot_radius
    np.testing.assert_allclose(o_v[85:89], expected, atol=1e-9)
    np.testing.assert_allclose(o_v[89:101], m.kp)
    np.testing.assert_allclose(o_v[101:113], m.kd)
    np.testing.assert_allclose(o_v[113:], 0.3)


def test_blind_critic_size_and_airborne_contacts():
    m, sim, diagram = _privileged_diagram(include_heightmap=False)
    context = diagram.CreateDefaultContext()
    q = sim.spawn_positions()
    q[6] += 0.2  # lifted: no foot touches
    sim.set_spawn_state(context, q)
    diagram.GetInputPort("joint_position_command").FixValue(context, m.nominal_q)
    diagram.GetInputPort("observation").FixValue(context, np.zeros(45))
    o_v = diagram.GetOutputPort("critic_observation").Eval(context)
    assert o_v.shape == (113,)
    np.testing.assert_array_equal(o_v[77:81], [0, 0, 0, 0])


def test_proprioception_drops_sim_truth():
    x = np.arange(37.0)
    x[0:4] = [1, 0, 0, 0]
    p = robot_state_to_proprioception(x)
    assert p.shape == (31,)
    np.testing.assert_allclose(p[4:7], x[19:22])  # base level: world and base angular velocity agree
    np.testing.assert_allclose(p[7:19], x[7:19])
    np.testing.assert_allclose(p[19:31], x[25:37])
    assert RobotStateToProprioception().get_output_port().size() == 31
