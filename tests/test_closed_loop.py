import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from diagrams.closed_loop import make_closed_loop
from diagrams.controller import make_controller
from models.reference_robots import REFERENCE_ROBOTS, reference_robot
from systems.checkpoint import load_checkpoint, save_checkpoint
from systems.networks import make_networks
from systems.variants import VARIANTS

SIZES = {"moral": (77, 221), "moral_blind": (77, 113), "moral_plus": (77, 221), "ppal": (185, 221)}


@pytest.mark.parametrize("variant_name", list(VARIANTS))
@pytest.mark.parametrize("robot", list(REFERENCE_ROBOTS))
def test_variant_runs_two_seconds_closed_loop(variant_name, robot):
    loop = make_closed_loop(reference_robot(robot), make_networks(variant_name, seed=0), variant_name,
                            stochastic=True, seed=3)
    d = loop.diagram
    assert d.GetOutputPort("actor_observation").size() == SIZES[variant_name][0]
    assert d.GetOutputPort("critic_observation").size() == SIZES[variant_name][1]
    assert d.GetOutputPort("observation_history").size() == 270
    context = d.CreateDefaultContext()
    loop.set_initial_state(context, seed=3)
    simulator = Simulator(d, context)
    simulator.AdvanceTo(2.0)
    for name in ("robot_state", "actor_observation", "critic_observation", "joint_position_command",
                 "velocity_estimate", "morphology_estimate"):
        assert np.all(np.isfinite(d.GetOutputPort(name).Eval(context))), name


def test_controller_ports_match_the_hardware_contract():
    blind = make_controller(make_networks("moral_plus", 0), "moral_plus", reference_robot("a1").nominal_q)
    inputs = {blind.get_input_port(i).get_name(): blind.get_input_port(i).size() for i in range(blind.num_input_ports())}
    assert inputs == {"proprioception": 31, "velocity_command": 3}
    ppal = make_controller(make_networks("ppal", 0), "ppal", reference_robot("a1").nominal_q)
    assert ppal.GetInputPort("heightmap_noisy").size() == 108
    assert ppal.GetOutputPort("joint_position_command").size() == 12


def test_checkpoint_loads_into_the_controller(tmp_path):
    """A saved checkpoint drives the controller exactly like the networks it came from."""
    qn = reference_robot("anymal_c").nominal_q
    networks = make_networks("ppal", seed=5)
    path = save_checkpoint(tmp_path / "ckpt.pt", networks, config={"variant": "ppal"})
    loaded, config, _ = load_checkpoint(path, expected_variant="ppal")
    assert config == {"variant": "ppal"}
    outputs = []
    for nets in (networks, loaded):
        c = make_controller(nets, "ppal", qn)
        context = c.CreateDefaultContext()
        proprio = np.concatenate([[1, 0, 0, 0], [0.1, 0.0, -0.1], np.asarray(qn) + 0.02, np.full(12, 0.3)])
        c.GetInputPort("proprioception").FixValue(context, proprio)
        c.GetInputPort("velocity_command").FixValue(context, [0.5, 0.0, 0.2])
        c.GetInputPort("heightmap_noisy").FixValue(context, np.linspace(0.3, 0.6, 108))
        simulator = Simulator(c, context)
        simulator.AdvanceTo(0.015)  # two policy ticks
        outputs.append(c.GetOutputPort("joint_position_command").Eval(context).copy())
    np.testing.assert_allclose(outputs[0], outputs[1], rtol=1e-6)
    assert not np.allclose(outputs[0], qn)  # the policy acted
    with pytest.raises(Exception, match="ppal"):
        load_checkpoint(path, expected_variant="moral_blind")


@pytest.mark.parametrize("joint_controller", ["pd", "actuator_net"])
def test_torque_level_joint_controllers_in_the_loop(joint_controller):
    """The LeafSystem PD (or the actuator net) drives a torque-controlled plant in closed loop."""
    loop = make_closed_loop(reference_robot("anymal_c"), make_networks("moral_plus", seed=0), "moral_plus",
                            joint_controller=joint_controller)
    d = loop.diagram
    assert d.HasSubsystemNamed("joint_torque_controller")
    context = d.CreateDefaultContext()
    loop.set_initial_state(context, seed=1)
    Simulator(d, context).AdvanceTo(1.0)
    x = d.GetOutputPort("robot_state").Eval(context)
    assert np.all(np.isfinite(x))
    assert x[6] > 0.3  # the base is still up after a second of untrained control

