"""SEA simulator, the shipped actuator net, the ActuatorNetwork system and its training CLI."""

import json

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from models.actuator_sea import DATASET_COLUMNS, SeaActuator, SeaParameters, generate_sea_dataset, write_dataset_csv
from models.reference_robots import reference_robot
from systems.actuator_net_model import DEFAULT_CHECKPOINT, ActuatorNetConfig, load_actuator_net
from systems.actuator_network import ActuatorNetwork
from systems.joint_pd_controller import pd_torques
from training.train_actuator_net import load_dataset_csv, main, make_windows

ANYMAL = reference_robot("anymal_c")
SHIPPED_VALIDATION_RMSE = 1.5  # N m; torques span +-80 N m (std ~30 N m) in these data


@pytest.fixture(scope="module")
def net():
    return load_actuator_net(DEFAULT_CHECKPOINT)


def _hold(q_des, q, seconds=1.0, params=None):
    sea = SeaActuator(params)
    sea.reset(q)
    for _ in range(int(seconds / 0.01)):
        tau = sea.step(q_des, q, 0.0)
    return float(tau[0]), sea


# --- SEA simulator -----------------------------------------------------------------
def test_sea_static_torque_is_the_pd_torque_carried_by_the_spring():
    p = SeaParameters()
    tau, sea = _hold(0.35, 0.3)
    assert tau == pytest.approx(p.kp * 0.05, abs=1e-6)
    # The spring carries it: deflection tau / k_s.
    assert sea.drive.theta[0] - 0.3 == pytest.approx(tau / p.spring_stiffness, abs=1e-9)


def test_sea_saturates_at_the_torque_limit():
    p = SeaParameters()
    tau, _ = _hold(3.3, 0.3)
    assert tau == pytest.approx(p.torque_limit, abs=1e-6)
    tau, _ = _hold(-2.7, 0.3, params=SeaParameters(torque_limit=30.0))
    assert tau == pytest.approx(-30.0, abs=1e-6)


def test_sea_torque_lags_a_command_step():
    # The reason for a history-based model: right after a step the torque has not reached the PD value.
    sea = SeaActuator()
    sea.reset(0.0)
    torques = [float(sea.step(0.1, 0.0, 0.0)[0]) for _ in range(30)]
    pd = 80.0 * 0.1
    assert torques[0] == pytest.approx(0.0, abs=1e-9)  # measured before the step acts
    assert 0.5 * pd < torques[1] < 0.95 * pd  # 10 ms later: rising, not there yet
    assert torques[-1] == pytest.approx(pd, abs=1e-3)  # settles at the PD torque


def test_sea_dataset_is_seeded_and_has_the_columns():
    a = generate_sea_dataset(20, seed=3, num_channels=4)
    b = generate_sea_dataset(20, seed=3, num_channels=4)
    c = generate_sea_dataset(20, seed=4, num_channels=4)
    assert set(DATASET_COLUMNS) <= set(a)
    assert len(a["tau"]) == 2000
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    assert not np.allclose(a["tau"], c["tau"])


# --- the shipped net ---------------------------------------------------------------
def test_shipped_net_predicts_held_out_sea_torques(net):
    assert DEFAULT_CHECKPOINT.stat().st_size < 300_000
    sidecar = json.loads(DEFAULT_CHECKPOINT.with_suffix(".json").read_text())
    assert sidecar["validation_rmse_nm"] < SHIPPED_VALIDATION_RMSE
    # Held out: a seed the shipped net was not trained on (it used seed 0).
    data = generate_sea_dataset(200, seed=12345, num_channels=8)
    windows = make_windows(data, net.config, 0.01)
    x = np.concatenate([windows["train"][0], windows["validation"][0]])
    y = np.concatenate([windows["train"][1], windows["validation"][1]])
    rmse = float(np.sqrt(np.mean((net(x) - y) ** 2)))
    assert rmse < SHIPPED_VALIDATION_RMSE
    assert rmse < 0.1 * np.std(y)


# --- the ActuatorNetwork system ---------------------------------------------------
def _context_with_inputs(system, q_des, q, qdot):
    context = system.CreateDefaultContext()
    ports = [system.GetInputPort(n) for n in ("joint_position_command", "joint_positions", "joint_velocities")]
    for port, value in zip(ports, (q_des, q, qdot)):
        port.FixValue(context, value)
    return context, ports


def test_history_holds_samples_at_the_net_spacing_most_recent_first(net):
    system = ActuatorNetwork(net, ANYMAL, time_step=0.005)
    q = np.zeros(12)
    context, (cmd, _, vel) = _context_with_inputs(system, q, q, q)
    simulator = Simulator(system, context)
    simulator.Initialize()
    # Sample k (error 0.001 k, velocity -k) is the input during [0.005 k, 0.005 (k + 1)); the
    # update at 0.005 k stores it (Drake applies it at the start of the step from 0.005 k).
    for k in range(7):
        cmd.FixValue(context, np.full(12, 0.001 * k))
        vel.FixValue(context, np.full(12, -float(k)))
        if k < 6:
            simulator.AdvanceTo(0.005 * (k + 1))
    features = system.HistoryFeatures(context)
    # Now at k = 6 (t = 0.03): samples k = 6, 4, 2 are t, t - 0.01, t - 0.02.
    np.testing.assert_allclose(features, np.tile([0.006, 0.004, 0.002, -6.0, -4.0, -2.0], (12, 1)), atol=1e-12)
    tau = system.GetOutputPort("joint_torques").Eval(context)
    np.testing.assert_allclose(tau, np.clip(net(features), -80, 80))


def test_history_starts_filled_with_the_first_sample(net):
    system = ActuatorNetwork(net, ANYMAL, time_step=0.01)
    context, _ = _context_with_inputs(system, np.full(12, 0.2), np.zeros(12), np.full(12, 0.5))
    Simulator(system, context).Initialize()
    np.testing.assert_allclose(system.HistoryFeatures(context), np.tile([0.2] * 3 + [0.5] * 3, (12, 1)))


def test_pd_branch_is_the_analytic_pd(net):
    system = ActuatorNetwork(net, ANYMAL, replacement_probability=0.0)
    q = np.asarray(ANYMAL.nominal_q, float)
    q_des, qdot = q + np.linspace(-2, 2, 12), np.linspace(3, -3, 12)
    context, _ = _context_with_inputs(system, q_des, q, qdot)
    Simulator(system, context).Initialize()
    assert not system.UsesNetwork(context)
    np.testing.assert_allclose(system.GetOutputPort("joint_torques").Eval(context),
                               pd_torques(q_des, q, qdot, ANYMAL.kp, ANYMAL.kd, ANYMAL.torque_limit))


def _episode_draws(system, context, episodes):
    simulator = Simulator(system, context)
    draws = []
    for _ in range(episodes):
        simulator.Initialize()
        draws.append(system.UsesNetwork(context))
    return np.array(draws)


def test_replacement_is_reproducible_from_the_seed_and_respects_p(net):
    system = ActuatorNetwork(net, ANYMAL, replacement_probability=0.3, seed=7)
    zeros = np.zeros(12)
    a = _episode_draws(system, _context_with_inputs(system, zeros, zeros, zeros)[0], 400)
    b = _episode_draws(system, _context_with_inputs(system, zeros, zeros, zeros)[0], 400)
    np.testing.assert_array_equal(a, b)  # same seed, same episodes
    context, _ = _context_with_inputs(system, zeros, zeros, zeros)
    system.SetReplacementSeed(context, 8)
    c = _episode_draws(system, context, 400)
    assert not np.array_equal(a, c)
    assert system.EpisodeCount(context) == 400
    # Binomial(400, 0.3): mean 120, std 9.2; +-4.5 std.
    for draws in (a, c):
        assert abs(draws.sum() - 120) < 41
    context, _ = _context_with_inputs(system, zeros, zeros, zeros)
    system.SetReplacementProbability(context, 1.0)
    assert _episode_draws(system, context, 20).all()
    with pytest.raises(ValueError, match="replacement_probability"):
        system.SetReplacementProbability(context, 1.5)


def test_time_step_must_divide_the_history_spacing(net):
    with pytest.raises(ValueError, match="time_step"):
        ActuatorNetwork(net, ANYMAL, time_step=0.003)


# --- training from a CSV ---------------------------------------------------------
def test_training_from_a_tiny_csv_writes_the_net_and_sidecar(tmp_path):
    data = generate_sea_dataset(40, seed=5, num_channels=4)
    path = tmp_path / "log.csv"
    write_dataset_csv(path, data)
    loaded = load_dataset_csv(path)
    np.testing.assert_allclose(loaded["tau"], data["tau"])
    out = tmp_path / "net.pt"
    assert main(["--csv", str(path), "--out", str(out), "--epochs", "2", "--json"]) == 0
    summary = json.loads(out.with_suffix(".json").read_text())
    assert summary["source"].startswith("csv:") and summary["rows"] == 4000
    assert summary["validation_samples"] > 0 and np.isfinite(summary["validation_rmse_nm"])
    net = load_actuator_net(out)
    assert net.config == ActuatorNetConfig()
    assert net(np.zeros((12, 6))).shape == (12,)


def test_a_csv_without_tau_is_refused_naming_the_column(tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_text("q_des,q,qd\n0.1,0.0,0.0\n0.2,0.1,0.0\n")
    with pytest.raises(ValueError, match=r"missing column\(s\) \['tau'\]"):
        load_dataset_csv(path)
    out = tmp_path / "net.pt"
    assert main(["--csv", str(path), "--out", str(out)]) == 2
    assert "tau" in capsys.readouterr().err
    assert not out.exists()


def test_a_csv_with_a_non_number_is_refused_naming_line_and_column(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("q_des,q,qd,tau\n0.1,0.0,0.0,1.0\n0.2,x,0.0,1.0\n")
    with pytest.raises(ValueError, match=r":3: column 'q'"):
        load_dataset_csv(path)
