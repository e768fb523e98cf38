"""Analysis: graph, properties, linearisation (Drake's and finite differences) and Hn sensitivity."""

import json
import math
import shutil

import numpy as np
import pytest
import torch
from pydrake.examples import PendulumPlant
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LinearSystem

from diagrams.analysis import (
    DiscreteGroupBlock,
    SampledMap,
    closed_loop_linearisation,
    drake_linearisation,
    eigen_summary,
    finite_difference_jacobian,
    heightmap_sensitivity,
    supports_autodiff,
    system_properties,
    write_diagram_graph,
)
from diagrams.analysis.sensitivity import actor_heightmap_jacobian
from diagrams.cli import main
from diagrams.closed_loop import make_closed_loop
from models.reference_robots import reference_robot
from systems.checkpoint import save_checkpoint
from systems.networks import make_networks

H, G_OVER_L, B = 0.01, 9.81 / 0.5, 0.8


class EulerPendulum(LeafSystem):
    """A damped pendulum stepped by explicit Euler: a Python system without AutoDiff support.

    .. pydrake_system::

        name: EulerPendulum
    """

    def __init__(self):
        super().__init__()
        self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(H, 0.0, self._step)

    def _step(self, context, discrete_state):
        theta, omega = context.get_discrete_state(0).get_value()
        discrete_state.get_mutable_vector(0).SetFromVector(
            [theta + H * omega, omega + H * (-G_OVER_L * math.sin(theta) - B * omega)])


def _hold_pose_networks(variant="moral_blind"):
    networks = make_networks(variant, seed=0)
    with torch.no_grad():
        last = networks.actor.mlp.linear_layers()[-1]
        last.weight.zero_()
        last.bias.zero_()
    return networks


def test_drake_linearisation_of_the_pendulum_matches_the_analytic_eigenvalues():
    plant = PendulumPlant()
    assert supports_autodiff(plant)
    context = plant.CreateDefaultContext()
    params = plant.get_mutable_parameters(context)
    params.set_mass(1.0), params.set_length(0.5), params.set_damping(0.2), params.set_gravity(9.81)
    plant.get_input_port(0).FixValue(context, [0.0])
    context.SetContinuousState([0.0, 0.0])  # hanging down
    lin = drake_linearisation(plant, context)
    # m l^2 theta'' = -m g l sin(theta) - b theta'  ->  lambda^2 + (b / m l^2) lambda + g / l = 0
    expected = np.roots([1.0, 0.2 / 0.25, 9.81 / 0.5])
    summary = eigen_summary(lin["A"], discrete=False)
    np.testing.assert_allclose(np.sort_complex(summary["eigenvalues"]), np.sort_complex(expected), atol=1e-12)
    assert not lin["discrete"] and summary["verdict"] == "stable"
    context.SetContinuousState([math.pi, 0.0])  # upright: one real positive root
    upright = eigen_summary(drake_linearisation(plant, context)["A"], discrete=False)
    assert upright["verdict"] == "unstable"
    assert upright["max_real_part"] == pytest.approx(max(np.roots([1.0, 0.8, -9.81 / 0.5]).real), abs=1e-12)


def test_finite_difference_map_of_a_python_system_matches_the_analytic_eigenvalues():
    system = EulerPendulum()
    assert not supports_autodiff(system)
    builder = DiagramBuilder()
    builder.AddSystem(system)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    step = SampledMap(diagram, context, [DiscreteGroupBlock(system, 0, "pendulum")], H)
    np.testing.assert_allclose(step(np.array([0.1, 0.0])), [0.1, H * -G_OVER_L * math.sin(0.1)], atol=1e-15)
    A = finite_difference_jacobian(step, np.zeros(2), epsilon=1e-6)
    analytic = np.array([[1.0, H], [-H * G_OVER_L, 1.0 - H * B]])
    np.testing.assert_allclose(A, analytic, atol=1e-8)
    summary = eigen_summary(A, discrete=True)
    np.testing.assert_allclose(np.sort_complex(summary["eigenvalues"]), np.sort_complex(np.linalg.eigvals(analytic)),
                               atol=1e-8)
    # |lambda|^2 = det = 1 - H b + H^2 g/l
    assert summary["spectral_radius"] == pytest.approx(math.sqrt(1 - H * B + H * H * G_OVER_L), abs=1e-8)
    assert summary["verdict"] == "stable"
    # ... and Drake's own linearisation of the same linear map agrees.
    linear = LinearSystem(analytic, np.zeros((2, 0)), np.zeros((0, 2)), np.zeros((0, 0)), H)
    lc = linear.CreateDefaultContext()
    np.testing.assert_allclose(drake_linearisation(linear, lc)["A"], A, atol=1e-8)


def test_eigen_summary_verdicts():
    assert eigen_summary(np.diag([0.5, -0.9]), discrete=True)["verdict"] == "stable"
    assert eigen_summary(np.diag([1.0, 0.2]), discrete=True)["verdict"] == "marginal"
    assert eigen_summary(np.array([[0.0, 1.1], [-1.1, 0.0]]), discrete=True)["verdict"] == "unstable"


def test_closed_loop_linearisation_of_a_standing_robot():
    result = closed_loop_linearisation(_hold_pose_networks(), reference_robot("a1"), settle_seconds=3.0)
    d = result.as_dict()
    assert d["method"] == "finite_difference"
    assert {"policy", "estimator", "observation_history"} <= set(d["systems_without_autodiff"])
    assert "plant" not in d["systems_without_autodiff"]
    assert d["state_blocks"] == [["robot", 33], ["observation history buffer", 225], ["held target q_des", 12]]
    assert d["state_dimension"] == 270 and len(d["eigenvalues_real"]) == 270
    assert d["period"] == pytest.approx(0.01) and d["standing"]
    assert d["equilibrium_residual"] < 1e-2
    # PD on friction contacts: stable but for a few neutral stance modes at |lambda| = 1 (+- FD error).
    assert d["verdict"] in ("stable", "marginal") and d["spectral_radius"] < 1 + 1e-4
    assert result.summary["slow_modes"] >= 1
    assert np.sum(np.hypot(d["eigenvalues_real"], d["eigenvalues_imag"]) < 0.99) > 200  # the rest decays
    assert d["spectral_radius"] == pytest.approx(np.max(np.hypot(d["eigenvalues_real"], d["eigenvalues_imag"])))


def test_blind_actor_is_exactly_insensitive_to_the_heightmap():
    for variant in ("moral", "moral_blind", "moral_plus"):
        s = heightmap_sensitivity(make_networks(variant, seed=1), reference_robot("a1"), seconds=0.3, draws=4)
        assert not s["actor_reads_heightmap"]
        for key in ("jacobian_frobenius_mean", "jacobian_spectral_mean", "jacobian_max_abs", "rms_action_per_cm",
                    "offset_action_per_cm", "mc_action_change_1cm", "mc_action_change_10cm",
                    "diagram_max_action_change_1cm"):
            assert s[key] == 0.0, (variant, key)


def test_ppal_actor_sensitivity_is_measurable_and_consistent():
    networks = make_networks("ppal", seed=1)
    s = heightmap_sensitivity(networks, reference_robot("a1"), seconds=0.5, draws=32)
    assert s["actor_reads_heightmap"] and s["rms_action_per_cm"] > 0
    # The Monte-Carlo mean |da| for 1 cm uniform noise is close to the linear RMS prediction ...
    assert s["mc_action_change_1cm"] == pytest.approx(s["rms_action_per_cm"], rel=0.25)
    # ... and 10 cm noise moves the action about ten times as much (nearly linear actor).
    assert 5 < s["mc_action_change_10cm"] / s["mc_action_change_1cm"] < 15
    assert s["diagram_max_action_change_1cm"] > 0


def test_heightmap_jacobian_matches_finite_differences_of_the_actor():
    networks = make_networks("ppal", seed=2)
    loop = make_closed_loop(reference_robot("a1"), networks, "ppal")
    context = loop.diagram.CreateDefaultContext()
    loop.set_initial_state(context)
    policy = loop.controller.GetSubsystemByName("policy")
    o = policy.ActorObservation(policy.GetMyContextFromRoot(context))
    J = actor_heightmap_jacobian(networks, o)
    nets = networks.double()
    start = 3 + 45 + 12  # Hn sits after v*, o^h, q^n

    def action(x):
        with torch.no_grad():
            return nets.actor(nets.actor_normalizer(torch.tensor(x))).numpy()

    for i in (0, 50, 107):
        dx = np.zeros_like(o)
        dx[start + i] = 1e-6
        np.testing.assert_allclose((action(o + dx) - action(o - dx)) / 2e-6, J[:, i], atol=1e-6)


def test_system_properties_of_the_closed_loop():
    loop = make_closed_loop(reference_robot("a1"), make_networks("moral_blind", 0), "moral_blind")
    rows = {r["name"]: r for r in system_properties(loop.diagram)}
    policy = rows["policy"]
    assert policy["update_period"] == pytest.approx(0.01) and policy["discrete_state_groups"] == [12, 12, 77, 2]
    assert policy["direct_feedthrough"] == [] and not policy["autodiff"]
    assert [p["name"] for p in policy["inputs"]] == ["velocity_estimate", "observation", "morphology_estimate"]
    estimator = rows["estimator"]
    assert ["observation_history", "velocity_estimate"] in estimator["direct_feedthrough"]
    assert estimator["discrete_states"] == 0 and estimator["update_period"] is None
    assert rows["plant"]["update_period"] == pytest.approx(0.005) and rows["plant"]["autodiff"]
    assert rows["velocity_command_source"]["update_period"] == pytest.approx(4.0)
    assert rows[loop.diagram.get_name()]["depth"] == 0 and rows["plant"]["depth"] == 2


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz `dot` is not installed")
def test_diagram_graph_svg_and_png(tmp_path):
    loop = make_closed_loop(reference_robot("a1"), make_networks("ppal", 0), "ppal")
    paths = write_diagram_graph(loop.diagram, tmp_path, "loop")
    svg = (tmp_path / "loop.svg").read_text()
    assert "<svg" in svg and "policy" in svg and "heightmap_sensor" in svg
    assert (tmp_path / "loop.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and paths["renderer"] == "graphviz dot"


def test_cli_analyse(tmp_path, capsys):
    ckpt = save_checkpoint(tmp_path / "hold.pt", _hold_pose_networks(), config={})
    out = tmp_path / "analysis"
    code = main(["analyse", "--checkpoint", str(ckpt), "--robot", "a1", "--out", str(out), "--settle-seconds", "1",
                 "--sensitivity-seconds", "0.2", "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["variant"] == "moral_blind" and result["linearisation"]["method"] == "finite_difference"
    assert result["sensitivity"]["rms_action_per_cm"] == 0.0
    stored = json.loads((out / "analysis.json").read_text())
    # 16 systems: the closed loop, its 15 subsystems (with the stateless joint-torque monitor and its selectors).
    assert stored["linearisation"]["state_dimension"] == 270 and len(stored["properties"]) == 16
    report = (out / "report.md").read_text()
    assert "## Closed loop linearised at the standing equilibrium" in report and "eigenvalues.png" in report
    assert (out / "properties.md").exists() and (out / "eigenvalues.png").exists()
    # A variant that does not match the checkpoint is a user error.
    assert main(["analyse", "--checkpoint", str(ckpt), "--variant", "ppal", "--out", str(out)]) == 2
    assert "ppal" in capsys.readouterr().err
