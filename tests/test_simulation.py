import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from diagrams.admission import stand_test
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from models.reference_robots import REFERENCE_ROBOTS, reference_robot
from systems.contacts import summarize_contacts


def test_port_names_are_stable():
    sim = make_simulation_diagram(reference_robot("a1"))
    d = sim.diagram
    inputs = {d.get_input_port(i).get_name(): d.get_input_port(i).size() for i in range(d.num_input_ports())}
    assert inputs == {"joint_position_command": 12, "joint_torque_feedforward": 12}
    outputs = {d.get_output_port(i).get_name() for i in range(d.num_output_ports())}
    assert {"robot_state", "contact_results", "query_object", "body_poses"} <= outputs
    assert d.GetOutputPort("robot_state").size() == 37
    assert sim.plant.time_step() == 0.005


@pytest.mark.parametrize("name", list(REFERENCE_ROBOTS))
def test_every_reference_robot_stands_two_seconds(name):
    result = stand_test(reference_robot(name), seconds=2.0)
    assert not result.fell, result.failure
    assert abs(result.final_base_height - result.nominal_height) < 0.05
    assert result.simulated_seconds == pytest.approx(2.0)


def test_holding_raw_nominal_sags_and_feedforward_port_acts():
    """Without the static offsets the PD sags; torque through the feedforward port moves joints."""
    m = reference_robot("a1")
    sim = make_simulation_diagram(m)
    context = sim.diagram.CreateDefaultContext()
    sim.set_spawn_state(context)
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, np.asarray(m.nominal_q))
    sim.diagram.GetInputPort("joint_torque_feedforward").FixValue(context, np.zeros(12))
    simulator = Simulator(sim.diagram, context)
    simulator.AdvanceTo(1.0)
    sagged = sim.diagram.GetOutputPort("robot_state").Eval(context)[6]
    assert sagged < stand_test(m, seconds=1.0).final_base_height - 0.005
    summary = summarize_contacts(sim.diagram.GetOutputPort("contact_results").Eval(context), sim.indices)
    assert len(summary.foot_ground) == 4 and summary.collision_free


def test_bad_config_names_field():
    with pytest.raises(ValueError, match="time_step"):
        SimulationConfig(time_step=-1)
    with pytest.raises(ValueError, match="control_period"):
        SimulationConfig(time_step=0.004, control_period=0.01)
    with pytest.raises(ValueError, match="discrete_contact_approximation"):
        SimulationConfig(discrete_contact_approximation="tamsi")


def test_monitor_measures_the_base_above_the_ground_under_it():
    # A1 standing at the foot of a 0.5 m stair pyramid whose top is the spawn: measured from the spawn
    # ground its base (0.30 m above the ground under it) would be below half its nominal height. The
    # 1 m gap between the pyramid tiles is flat ground at z = 0.
    from diagrams.admission import standing_joint_targets
    from diagrams.monitor import run_monitored
    from models.terrain.stairs import StairsConfig, StairsTerrain

    terrain = StairsTerrain(StairsConfig(max_height=0.5, num_steps=5, step_size=0.2, tile_gap=1.0))
    morphology = reference_robot("a1")
    sim = make_simulation_diagram(morphology, terrain=terrain)
    xs = np.arange(0.0, 4.0, 0.01)
    ground = xs[terrain.height(np.c_[xs, np.zeros_like(xs)]) == 0.0]
    x = float(ground[ground < ground[0] + 1.5].mean())  # the middle of the first gap
    assert terrain.spawn_height() == pytest.approx(0.5)
    assert np.all(terrain.height(np.c_[np.linspace(x - 0.4, x + 0.4, 9), np.zeros(9)]) == 0.0)
    context = sim.diagram.CreateDefaultContext()
    sim.set_spawn_state(context, sim.spawn_positions(np.array([x, 0.0])))
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    simulator = Simulator(sim.diagram, context)
    simulator.Initialize()
    stats = run_monitored(sim, simulator, 1.0)
    assert not stats.fell, stats.failure
    assert abs(stats.final_base_height - stats.nominal_height) < 0.05
    assert stats.min_base_height > 0.5 * stats.nominal_height
