"""JointPdController: the clipped PD law by hand, and agreement with the plant's built-in PD."""


import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, MatrixGain

from diagrams.plant_setup import add_morphology, nominal_positions
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from models.morphology import NUM_JOINTS
from models.reference_robots import reference_robot
from models.sdf import morphology_to_sdf
from systems.joint_pd_controller import JointPdController

A1 = reference_robot("a1")
KP, KD, LIMIT = (np.asarray(v, float) for v in (A1.kp, A1.kd, A1.torque_limit))
V_JOINTS = np.linspace(-3.0, 3.0, NUM_JOINTS)
# Offsets of q_des from q: small ones stay linear, the 3 rad ones hit +-tau_max on every A1 joint.
SMALL = np.array([0.1, -0.2, 0.3] * 4)
LARGE = np.array([3.0, -3.0, 3.0, -3.0] * 3)


def _eval(controller, q_des, q, qdot):
    context = controller.CreateDefaultContext()
    controller.GetInputPort("joint_position_command").FixValue(context, q_des)
    controller.GetInputPort("joint_positions").FixValue(context, q)
    controller.GetInputPort("joint_velocities").FixValue(context, qdot)
    return controller.GetOutputPort("joint_torques").Eval(context), context


def test_pd_matches_hand_computation_with_clipping():
    kp = np.full(12, 10.0); kd = np.full(12, 0.5); tau_max = np.full(12, 4.0)
    controller = JointPdController(kp=kp, kd=kd, tau_max=tau_max)
    q = np.linspace(-1, 1, 12)
    q_des = q + np.array([0.1, -0.1, 0.2, 1.0, -1.0, 0.0] * 2)
    qdot = np.array([1.0, 0.0, -2.0, 0.0, 0.0, 4.0] * 2)
    tau, _ = _eval(controller, q_des, q, qdot)
    # By hand: 10*0.1-0.5 = 0.5; 10*-0.1 = -1; 10*0.2+1 = 3; 10 -> clip 4; -10 -> clip -4; -2.
    np.testing.assert_allclose(tau, [0.5, -1.0, 3.0, 4.0, -4.0, -2.0] * 2, atol=1e-12)


def test_pd_from_morphology_uses_its_gains():
    controller = JointPdController(A1)
    np.testing.assert_array_equal(controller.kp, KP)
    np.testing.assert_array_equal(controller.tau_max, LIMIT)
    with pytest.raises(ValueError, match="kp"):
        JointPdController(kp=[1.0] * 11, kd=[0.0] * 12, tau_max=[1.0] * 12)


def test_periodic_mode_holds_the_torque_between_updates():
    controller = JointPdController(A1, update_period=0.01)
    assert not controller.HasDirectFeedthrough(1, 0)
    context = controller.CreateDefaultContext()
    q = np.asarray(A1.nominal_q, float)
    controller.GetInputPort("joint_position_command").FixValue(context, q + SMALL)
    controller.GetInputPort("joint_positions").FixValue(context, q)
    qdot_port = controller.GetInputPort("joint_velocities")
    qdot_port.FixValue(context, np.zeros(12))
    simulator = Simulator(controller, context)
    simulator.AdvanceTo(0.005)  # the t = 0 update has happened
    np.testing.assert_allclose(controller.GetOutputPort("joint_torques").Eval(context), KP * SMALL)
    qdot_port.FixValue(context, V_JOINTS)  # a change between updates is not seen ...
    np.testing.assert_allclose(controller.GetOutputPort("joint_torques").Eval(context), KP * SMALL)
    simulator.AdvanceTo(0.0101)  # ... until the next update at t = 0.01
    np.testing.assert_allclose(controller.GetOutputPort("joint_torques").Eval(context), KP * SMALL - KD * V_JOINTS)


@pytest.mark.parametrize("offset", [SMALL, LARGE], ids=["linear", "clipped"])
def test_pd_equals_continuous_plant_pd_on_the_same_state(offset):
    # A continuous plant evaluates its PD explicitly: its net actuation is the PD of the state.
    plant = MultibodyPlant(0.0)
    instance = add_morphology(plant, A1)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, instance, nominal_positions(A1, [0, 0, 1.0]))
    plant.SetVelocities(context, instance, np.r_[np.zeros(6), V_JOINTS])
    q = np.asarray(A1.nominal_q, float)
    q_des = q + offset
    plant.get_desired_state_input_port(instance).FixValue(context, np.r_[q_des, np.zeros(12)])
    plant_tau = plant.get_net_actuation_output_port().Eval(context)
    tau, _ = _eval(JointPdController(A1), q_des, q, V_JOINTS)
    np.testing.assert_allclose(tau, plant_tau, rtol=1e-12, atol=1e-9)
    if offset is LARGE:
        np.testing.assert_allclose(np.abs(tau), LIMIT)  # every joint saturated


@pytest.mark.parametrize("offset", [SMALL, LARGE], ids=["linear", "clipped"])
def test_pd_equals_simulation_diagram_pd_after_a_step(offset):
    # The discrete (SAP) plant of the simulation Diagram applies its PD implicitly: the torque
    # of a step is the PD law at the state at the END of that step. Sampled output ports report the
    # actuation of the step just taken (unsampled ones would solve the next step); this equality is
    # why the closed loop's "joint_torques" with the plant PD is the PD law at the current state.
    sim = make_simulation_diagram(A1, SimulationConfig(use_sampled_output_ports=True))
    context = sim.diagram.CreateDefaultContext()
    sim.set_spawn_state(context)
    plant_context = sim.plant.GetMyMutableContextFromRoot(context)
    sim.plant.SetVelocities(plant_context, sim.model_instance, np.r_[np.zeros(6), V_JOINTS])
    q_des = np.asarray(A1.nominal_q, float) + offset
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, q_des)
    Simulator(sim.diagram, context).AdvanceTo(sim.config.time_step)
    plant_tau = sim.plant.get_net_actuation_output_port().Eval(plant_context)
    q = sim.plant.GetPositions(plant_context, sim.model_instance)[7:]
    qdot = sim.plant.GetVelocities(plant_context, sim.model_instance)[6:]
    tau, _ = _eval(JointPdController(A1), q_des, q, qdot)
    np.testing.assert_allclose(tau, plant_tau, rtol=1e-9, atol=1e-7)
    if offset is LARGE:
        assert np.sum(np.isclose(np.abs(tau), LIMIT)) >= 6  # the clipped case is exercised


def _plant_without_pd(builder, time_step):
    """The A1 plant with the same SDF minus drake:controller_gains (torque-controlled actuators)."""
    sdf = morphology_to_sdf(A1, pd_in_plant=False)
    plant = builder.AddSystem(MultibodyPlant(time_step))
    (instance,) = Parser(plant).AddModelsFromString(sdf, "sdf")
    plant.Finalize()
    return plant, instance


def test_controller_in_the_loop_reproduces_the_plant_pd_motion():
    # Same robot in free fall (no ground) for 0.05 s: built-in PD versus JointPdController
    # wired to the actuation input of a gainless plant. Continuous plants evaluate PD
    # explicitly, so both closed loops are the same ODE.
    q0 = nominal_positions(A1, [0, 0, 1.0])
    q_des = np.asarray(A1.nominal_q, float) + SMALL

    builder = DiagramBuilder()
    reference = builder.AddSystem(MultibodyPlant(0.0))
    ref_instance = add_morphology(reference, A1)
    reference.Finalize()
    source = builder.AddSystem(ConstantVectorSource(np.r_[q_des, np.zeros(12)]))
    builder.Connect(source.get_output_port(), reference.get_desired_state_input_port(ref_instance))

    plant, instance = _plant_without_pd(builder, 0.0)
    pd = builder.AddSystem(JointPdController(A1))
    command = builder.AddSystem(ConstantVectorSource(q_des))
    select_q = builder.AddSystem(MatrixGain(np.eye(37)[7:19]))
    select_v = builder.AddSystem(MatrixGain(np.eye(37)[25:37]))
    builder.Connect(plant.get_state_output_port(instance), select_q.get_input_port())
    builder.Connect(plant.get_state_output_port(instance), select_v.get_input_port())
    builder.Connect(command.get_output_port(), pd.GetInputPort("joint_position_command"))
    builder.Connect(select_q.get_output_port(), pd.GetInputPort("joint_positions"))
    builder.Connect(select_v.get_output_port(), pd.GetInputPort("joint_velocities"))
    builder.Connect(pd.GetOutputPort("joint_torques"), plant.get_actuation_input_port(instance))
    diagram = builder.Build()

    context = diagram.CreateDefaultContext()
    for p, inst in ((reference, ref_instance), (plant, instance)):
        p.SetPositions(p.GetMyMutableContextFromRoot(context), inst, q0)
    simulator = Simulator(diagram, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-8)
    simulator.AdvanceTo(0.05)
    x_ref = reference.GetPositions(reference.GetMyContextFromRoot(context), ref_instance)
    x = plant.GetPositions(plant.GetMyContextFromRoot(context), instance)
    assert np.max(np.abs(x_ref[7:] - q0[7:])) > 0.01  # the joints did move
    np.testing.assert_allclose(x, x_ref, atol=1e-5)
