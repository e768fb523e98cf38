"""Reward terms against hand-computed states (the paper's reward table)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from systems import reward_terms as R
from systems.reward_terms import REWARD_TERMS, RewardInputs, RewardWeights, compute_rewards, total_reward

DT = 0.01


def _state(**over) -> RewardInputs:
    """Two envs: env 0 walks with a moving command, env 1 has the zero command.

    Every number below is chosen so each kernel can be worked out by hand.
    """
    q_n = np.tile([0.0, 0.8, -1.5], 4)
    q = np.stack([q_n.copy(), q_n.copy()])
    q[0, 0] += 0.1          # ||q - q^n||^2 = 0.1^2 + 0.2^2 = 0.05
    q[0, 4] -= 0.2
    q_des_prev2 = np.stack([q_n, q_n])
    q_des_prev = q_des_prev2.copy()
    q_des_prev[0, 0] += 0.1
    q_des = q_des_prev2.copy()
    q_des[0, 0] += 0.3      # s1: 0.2^2 = 0.04; s2: 0.3 - 0.2 + 0 = 0.1 -> 0.01
    tilt = 0.3
    fields = dict(
        command=[[0.5, 0.0, 0.2], [0.0, 0.0, 0.0]],
        base_lin_vel=[[0.3, 0.1, 0.2], [0.1, -0.1, 0.0]],
        base_ang_vel=[[0.1, -0.2, 0.7], [0.0, 0.0, 0.0]],
        gravity_base=[[np.sin(tilt), 0.0, np.cos(tilt)], [0.0, 0.0, 1.0]],
        base_height=[0.30, 0.40],
        nominal_height=[0.40, 0.40],
        q=q, q_nominal=np.stack([q_n, q_n]),
        qd=np.stack([np.full(12, 2.0), np.zeros(12)]),
        qd_prev=np.stack([np.full(12, 1.9), np.zeros(12)]),
        tau=np.stack([np.full(12, 10.0), np.zeros(12)]),
        q_des=q_des, q_des_prev=q_des_prev, q_des_prev2=q_des_prev2,
        foot_contact=[[True, True, False, False], [True, False, True, False]],
        foot_velocity_xy=[[[0.3, 0.4], [0.0, 0.0], [1.0, 1.0], [2.0, 0.0]],
                          [[0.0, 0.0], [5.0, 0.0], [0.0, 0.0], [1.0, 1.0]]],
        swing_time=[[0.0, 0.0, 0.3, 0.2], [0.0, 0.25, 0.0, 0.1]],
        last_swing_duration=[[0.7, 0.9, 0.0, 0.0], [0.9, 0.0, 0.0, 0.0]],
        first_contact=[[True, False, False, False], [True, False, False, False]],
        foot_height=[[0.0, 0.0, 0.04, 0.15], [0.0, 0.07, 0.0, 0.10]],
        last_swing_apex=[[0.06, 0.0, 0.0, 0.0], [0.2, 0.0, 0.0, 0.0]],
        dt=DT,
    )
    fields.update(over)
    return RewardInputs(**fields)


# Unweighted kernels of the two envs, worked out by hand from _state().
EXPECTED_KERNELS = {
    # env 0: ||(0.5, 0) - (0.3, 0.1)||^2 = 0.05 -> 1 - tanh(0.2); env 1: 0.02 -> 1 - tanh(0.08)
    "lin_vel": [1 - 0.197375320224904, 1 - 0.07982976911113136],
    # env 0: (0.2 - 0.7)^2 = 0.25 -> 1 - tanh(0.5); env 1: 0 -> 1
    "ang_vel": [1 - 0.46211715726000974, 1.0],
    # env 0: tilt 0.3 rad -> tanh(0.3)^2; env 1 level
    "orientation": [0.2913126124515909 ** 2, 0.0],
    # env 0: (0.3 - 0.4)^2 = 0.01 -> tanh(0.01)
    "height": [0.00999966667999946, 0.0],
    # env 0: 0.2^2 + 0.25 (0.1 + 0.2) = 0.04 + 0.075
    "undesired_motion": [0.115, 0.0],
    "joint_position": [0.05, 0.0],
    # 12 joints at 2 rad/s
    "joint_velocity": [48.0, 0.0],
    # (2.0 - 1.9) / 0.01 = 10 rad/s^2 on 12 joints
    "joint_acceleration": [1200.0, 0.0],
    "joint_torque": [1200.0, 0.0],
    "action_smoothness": [0.04, 0.0],
    "action_smoothness_2": [0.01, 0.0],
    # env 0: only the feet in contact count: LF |(0.3, 0.4)| = 0.5, RF 0; env 1: LF 0, LH 0
    "foot_slip": [0.5, 0.0],
    # env 0 moving: LF touches down after 0.7 s -> 0.7 - 0.5 (RF's 0.9 is no touchdown);
    # env 1 zero command: -(0.25 + 0.1), its touchdown is ignored
    "air_time": [0.2, -0.35],
    # Target 0.25 x 0.40 = 0.10 m. Env 0: foot 0 slides on the ground at 0.5 m/s (all short), foot 1
    # stands still (free), foot 2 swings at 0.04 m (60 % short) at sqrt(2) m/s, foot 3 at 0.15 m (clear).
    # Env 1: foot 1 at 0.07 m (30 % short) at 5 m/s, foot 3 exactly at the target, feet 0 and 2 still.
    "foot_clearance": [0.5 + 0.36 * np.sqrt(2.0), 0.09 * 5.0],
    # Env 0 moving: LF touches down after a swing 0.06 m high, 60 % of the 0.10 m target; env 1's
    # touchdown (0.2 m, above target) is under the zero command: nothing.
    "swing_height": [0.6, 0.0],
    # The squared planar error of lin_vel's kernel, as it is: env 0 0.05, env 1 0.02.
    "lin_vel_error": [0.05, 0.02],
    # The same errors through the fine kernel exp(-e^2 / 0.1^2).
    "lin_vel_fine": [np.exp(-5.0), np.exp(-2.0)],
}


def test_terms_are_the_papers_in_table_order():
    assert REWARD_TERMS == tuple(EXPECTED_KERNELS)
    w = RewardWeights()
    assert [getattr(w, t) for t in REWARD_TERMS] == [
        3.0, 1.5, -5.0, -20.0, -0.5, -0.2, -3e-4, -1e-7, -3.5e-5, -0.12, -0.05, -0.25, 6.0, 0.0, 0.0, 0.0, 0.0]
    # The last four are ours, off by default: the paper's reward has 13 terms.
    assert REWARD_TERMS[13:] == ("foot_clearance", "swing_height", "lin_vel_error", "lin_vel_fine")
    assert w.termination == -0.2 and w.scale_by_dt is True


@pytest.mark.parametrize("term", REWARD_TERMS)
def test_each_kernel_by_hand(term):
    got = getattr(R, f"r_{term}")(_state())
    np.testing.assert_allclose(got, EXPECTED_KERNELS[term], rtol=1e-12, atol=1e-14)


def test_weighted_terms_scale_by_dt():
    s = _state()
    w = RewardWeights()
    terms = compute_rewards(s, w)
    assert set(terms) == set(REWARD_TERMS)
    # Spot checks by hand: 3 * (1 - tanh(0.2)) * 0.01, and -20 * tanh(0.01) * 0.01.
    np.testing.assert_allclose(terms["lin_vel"][0], 0.0240787403932529, rtol=1e-12)
    np.testing.assert_allclose(terms["height"][0], -0.00199993333599989, rtol=1e-12)
    for t in REWARD_TERMS:
        np.testing.assert_allclose(terms[t], getattr(w, t) * DT * np.asarray(EXPECTED_KERNELS[t]), rtol=1e-12)
    unscaled = compute_rewards(s, RewardWeights(scale_by_dt=False))
    for t in REWARD_TERMS:
        np.testing.assert_allclose(unscaled[t], getattr(w, t) * np.asarray(EXPECTED_KERNELS[t]), rtol=1e-12)


def test_air_time_rewards_long_swings_when_moving_and_penalises_lifting_when_standing():
    w = RewardWeights(scale_by_dt=False)
    # Moving: a 0.8 s swing ending now earns +6 * 0.3; a 0.3 s one costs 6 * 0.2.
    moving = _state(command=[[0.5, 0.0, 0.0]] * 2, first_contact=[[True, False, False, False]] * 2,
                    last_swing_duration=[[0.8, 0, 0, 0], [0.3, 0, 0, 0]])
    np.testing.assert_allclose(compute_rewards(moving, w)["air_time"], [1.8, -1.2], rtol=1e-12)
    # A feet-in-the-air but no-touchdown step earns nothing while moving.
    none = _state(command=[[0.0, 0.0, 1.0]] * 2, first_contact=np.zeros((2, 4), bool))
    np.testing.assert_allclose(compute_rewards(none, w)["air_time"], [0.0, 0.0])
    # Standing: feet 0.3 s and 0.2 s in the air cost 6 * 0.5; all feet down costs nothing.
    standing = _state(command=np.zeros((2, 3)), swing_time=[[0.0, 0.0, 0.3, 0.2], [0.0] * 4])
    np.testing.assert_allclose(compute_rewards(standing, w)["air_time"], [-3.0, 0.0], rtol=1e-12)


def test_zero_command_threshold():
    cmds = np.array([[0.0, 0.0, 0.0], [1e-8, 0.0, 0.0], [0.0, 0.0, 1e-3], [0.01, 0.0, 0.0]])
    np.testing.assert_array_equal(R.is_zero_command(cmds), [True, True, False, False])


def test_total_reward_adds_unscaled_termination_penalty():
    s = _state()
    terms = compute_rewards(s)
    base = sum(terms[t] for t in REWARD_TERMS)
    total = total_reward(terms, np.array([False, True]))
    np.testing.assert_allclose(total, base + np.array([0.0, -0.2]), rtol=1e-12)
    # The penalty is -0.2 even with dt scaling (0.01 s): it is not multiplied by dt.
    np.testing.assert_allclose(total[1] - base[1], -0.2, rtol=1e-12)
    with pytest.raises(ValueError, match="terms: missing reward term"):
        total_reward({"lin_vel": terms["lin_vel"]}, np.array([False, True]))
    with pytest.raises(ValueError, match="terminated: expected shape"):
        total_reward(terms, np.array([True]))


def test_batching_matches_single_env_evaluations():
    s = _state()
    batched = compute_rewards(s)
    for i in range(2):
        single = RewardInputs(**{f.name: (getattr(s, f.name) if f.name == "dt" else getattr(s, f.name)[i:i + 1])
                                 for f in dataclasses.fields(s)})
        one = compute_rewards(single)
        for t in REWARD_TERMS:
            assert one[t].shape == (1,)
            np.testing.assert_allclose(one[t][0], batched[t][i], rtol=1e-14)
    # A larger random batch gives (N,) arrays.
    rng = np.random.default_rng(0)
    big = {f.name: rng.uniform(-1, 1, (50, *R._SHAPES[f.name])) for f in dataclasses.fields(s) if f.name != "dt"}
    for b in R._BOOL_FIELDS:
        big[b] = big[b] > 0
    out = compute_rewards(RewardInputs(**big, dt=DT))
    assert all(out[t].shape == (50,) for t in REWARD_TERMS)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "3", True])
def test_bad_weight_rejected_with_field_name(bad):
    with pytest.raises(ValueError, match=r"joint_torque: reward weight must be a finite number"):
        RewardWeights(joint_torque=bad)
    with pytest.raises(ValueError, match="scale_by_dt: must be a bool"):
        RewardWeights(scale_by_dt=1)


def test_bad_inputs_named():
    with pytest.raises(ValueError, match=r"dt: control period must be a finite number in \(0, inf\)"):
        _state(dt=0.0)
    with pytest.raises(ValueError, match=r"tau: expected shape \(2, 12\)"):
        _state(tau=np.zeros((2, 11)))
    with pytest.raises(ValueError, match="qd: every entry must be finite"):
        _state(qd=np.full((2, 12), np.nan))


def test_weights_round_trip_through_drake_yaml():
    w = RewardWeights(height=-10.0, scale_by_dt=False)
    assert yaml_load_typed(schema=RewardWeights, data=yaml_dump_typed(w)) == w
    assert yaml_load_typed(schema=RewardWeights, data="air_time: 2.0\n") == RewardWeights(air_time=2.0)


def test_only_positive_rewards_clips_the_per_step_sum_not_the_penalty():
    n = len(REWARD_TERMS)
    terms = {t: np.array([-0.01, 0.002]) for t in REWARD_TERMS}  # sums: n x -0.01 and n x +0.002
    clipped = total_reward(terms, np.array([True, False]))
    np.testing.assert_allclose(clipped, [0.0 - 0.2, n * 0.002], rtol=1e-12)
    raw = total_reward(terms, np.array([True, False]), RewardWeights(only_positive_rewards=False))
    np.testing.assert_allclose(raw, [n * -0.01 - 0.2, n * 0.002], rtol=1e-12)
    with pytest.raises(ValueError, match="only_positive_rewards"):
        RewardWeights(only_positive_rewards=1)


def test_contact_flicker_is_not_a_swing():
    """A foot that loses contact for 1-2 ticks (10-20 ms) is tapping, not stepping: no touchdown is
    scored and no air time accrues; from 3 ticks on it is a swing."""
    from systems.reward import swing_bookkeeping

    dt, min_swing = 0.01, 0.025

    def run(pattern):
        """Contacts per tick (1 in contact) -> the touchdowns scored and the scored swing times."""
        swing, was, scored, air = 0.0, True, [], []
        for c in pattern:
            out = swing_bookkeeping(np.array([bool(c)]), np.array([was]), np.array([swing]), dt, min_swing,
                                    np.zeros(1))
            if out["first_contact"][0]:
                scored.append(round(float(out["last_swing_duration"][0]), 6))
            air.append(round(float(out["swing_time"][0]), 6))
            swing, was = (0.0 if c else swing + dt), bool(c)
        return scored, air

    assert run([1, 0, 1, 1, 0, 0, 1]) == ([], [0, 0, 0, 0, 0, 0, 0])  # gaps of 1 and 2 ticks: flicker
    scored, air = run([1, 0, 0, 0, 1])
    assert scored == [0.04] and air == [0, 0, 0, 0.03, 0]  # 3 ticks out of contact: a 0.04 s swing
    # With the filter off every gap is a swing, as before the filter existed.
    out = swing_bookkeeping(np.array([True]), np.array([False]), np.array([0.01]), dt, 0.0, np.zeros(1))
    assert out["first_contact"][0] and out["last_swing_duration"][0] == pytest.approx(0.02)


def test_air_time_min_swing_is_checked():
    with pytest.raises(ValueError, match=r"air_time_min_swing: must be a number of seconds in \[0, 1\)"):
        RewardWeights(air_time_min_swing=-0.01)


def test_foot_clearance_weight_and_target_height():
    # Target 0.5 x 0.40 = 0.20 m: env 0 feet 0 (on the ground, 0.5 m/s), 2 (80 % short, sqrt(2) m/s)
    # and 3 (25 % short, 2 m/s); env 1 feet 1 (65 % short, 5 m/s) and 3 (50 % short, sqrt(2) m/s).
    w = RewardWeights(foot_clearance=-2.0, foot_clearance_height=0.5)
    got = compute_rewards(_state(), w)["foot_clearance"]
    kernel = [0.5 + 0.64 * np.sqrt(2.0) + 0.0625 * 2.0, 0.4225 * 5.0 + 0.25 * np.sqrt(2.0)]
    np.testing.assert_allclose(got, -2.0 * DT * np.array(kernel), rtol=1e-12)
    # Off by default, so the paper's reward is unchanged.
    assert np.all(compute_rewards(_state())["foot_clearance"] == 0.0)
    for bad in (0.0, 1.0, -0.1, True):
        with pytest.raises(ValueError, match=r"foot_clearance_height: must be a fraction of the nominal height in \(0, 1\)"):
            RewardWeights(foot_clearance_height=bad)


def test_swing_height_weight_target_and_cap():
    # Target 0.5 x 0.40 = 0.20 m: env 0's 0.06 m swing reaches 30 % of it. With three touchdowns, one
    # above the target (capped at 1), one on a swing whose apex is below the ground (clipped at 0):
    # 0.3 + 1 + 0.
    w = RewardWeights(swing_height=3.0, foot_clearance_height=0.5)
    np.testing.assert_allclose(compute_rewards(_state(), w)["swing_height"], [3.0 * DT * 0.3, 0.0], rtol=1e-12)
    s = _state(first_contact=[[True, True, True, False], [False] * 4],
               last_swing_apex=[[0.06, 0.5, -0.01, 0.0], [0.0] * 4])
    np.testing.assert_allclose(compute_rewards(s, w)["swing_height"], [3.0 * DT * 1.3, 0.0], rtol=1e-12)
    # No touchdown, nothing; off by default.
    s = _state(first_contact=[[False] * 4, [False] * 4])
    assert np.all(compute_rewards(s, w)["swing_height"] == 0.0)
    assert np.all(compute_rewards(_state())["swing_height"] == 0.0)


def test_swing_bookkeeping_keeps_the_apex_of_each_counted_swing():
    """A foot lifts for 5 ticks (heights at the ticks up to 0.05 m), touches down; then taps for one."""
    from systems.reward import swing_apex_at_tick, swing_bookkeeping

    heights = [0.0, 0.01, 0.03, 0.05, 0.04, 0.02, 0.0, 0.004, 0.0]
    contact = [True, False, False, False, False, False, True, False, True]
    swing, apex, was = np.zeros(1), np.zeros(1), np.array([True])
    scored = []
    for h, c in zip(heights, contact):
        c = np.array([c])
        out = swing_bookkeeping(c, was, swing, DT, 0.025, apex)
        if out["first_contact"][0]:
            scored.append((round(float(out["last_swing_duration"][0]), 6), float(out["last_swing_apex"][0])))
        # What the tick stores (RewardSystem.DoStorePast / VectorEnv._tick)
        swing, apex, was = np.where(c, 0.0, swing + DT), swing_apex_at_tick(c, apex, np.array([h])), c
    # The 5-tick swing is scored (0.06 s, as the air-time term counts it) with its apex; the 1-tick tap
    # is contact flicker, not scored.
    assert scored == [(0.06, 0.05)]


def test_penalty_scale_multiplies_all_but_the_tracking_terms():
    terms = {t: np.array([0.0]) for t in REWARD_TERMS}
    terms["lin_vel"], terms["ang_vel"] = np.array([0.03]), np.array([0.01])
    terms["foot_slip"], terms["air_time"] = np.array([-0.02]), np.array([-0.01])
    terms["lin_vel_error"] = np.array([-0.004])  # ours, a tracking term: k_c leaves it alone
    w = RewardWeights(only_positive_rewards=False)
    assert total_reward(terms, np.array([False]), w)[0] == pytest.approx(0.006)
    assert total_reward(terms, np.array([False]), w, penalty_scale=0.5)[0] == pytest.approx(0.021)
    # The termination penalty is an event, not a penalty term: never scaled.
    assert total_reward(terms, np.array([True]), w, penalty_scale=0.5)[0] == pytest.approx(0.021 - 0.2)
    with pytest.raises(ValueError, match=r"penalty_scale: must be in \[0, 1\]"):
        total_reward(terms, np.array([False]), w, penalty_scale=1.5)


def test_penalty_curriculum_schedule():
    from training.curriculum.penalties import PenaltyCurriculumConfig

    off = PenaltyCurriculumConfig()
    assert off.scale(0) == 1.0 and off.scale(500) == 1.0
    c = PenaltyCurriculumConfig(initial_penalty_scale=0.3, exponent=0.997)
    assert c.scale(0) == pytest.approx(0.3) and c.scale(1) == pytest.approx(0.3 ** 0.997)
    values = [c.scale(i) for i in range(0, 3000, 100)]
    assert all(a < b for a, b in zip(values, values[1:])) and values[-1] < 1.0
    assert 0.89 < c.scale(811) < 0.91
    with pytest.raises(ValueError, match=r"penalty_curriculum.initial_penalty_scale: must be in \(0, 1\]"):
        PenaltyCurriculumConfig(initial_penalty_scale=0.0)


def _moving_at(base_lin_vel):
    """len(base_lin_vel) copies of _state()'s env 0 under the zero command, each moving at its row of
    base_lin_vel: the planar error is that row's (v_x, v_y)."""
    n = len(base_lin_vel)
    env0 = _state()
    return _state(command=[[0.0, 0.0, 0.0]] * n, base_lin_vel=base_lin_vel,
                  **{k: np.repeat(getattr(env0, k)[:1], n, axis=0)
                     for k in R._SHAPES if k not in ("command", "base_lin_vel")})


def test_lin_vel_error_pulls_where_the_tanh_kernel_is_flat():
    """The squared-error term (ours, off by default) is weight x dt x ||c_xy - v_xy||^2 (lin_vel's kernel
    has gone flat at 0.8 and 1.2 m/s of error; this one keeps growing)."""
    errors = np.array([0.05, 0.3, 0.8, 1.2])
    s = _moving_at(np.c_[errors, np.zeros(4), np.zeros(4)])
    assert RewardWeights().lin_vel_error == 0.0
    terms = compute_rewards(s, RewardWeights(lin_vel_error=-2.0))
    np.testing.assert_allclose(terms["lin_vel_error"], -2.0 * DT * errors ** 2, rtol=1e-12)
    assert np.all(terms["lin_vel"][2:] < 3.0 * DT * 0.1)
    assert yaml_load_typed(schema=RewardWeights, data="lin_vel_error: -2.0\n") == RewardWeights(lin_vel_error=-2.0)
    with pytest.raises(ValueError, match=r"lin_vel_error: reward weight must be a finite number"):
        RewardWeights(lin_vel_error=True)


def test_lin_vel_fine_pulls_where_the_tanh_kernel_is_flat():
    """The fine tracking term (ours, off by default) is weight x dt x exp(-e^2 / sigma^2): between 0 and
    0.07 m/s of error it loses a third of its value where lin_vel's kernel loses 2 %, and within a jump
    (e >= 3 sigma) it is gone."""
    errors = np.array([0.0, 0.07, 0.3, 0.8])
    s = _moving_at(np.c_[np.zeros(4), errors, np.zeros(4)])
    assert RewardWeights().lin_vel_fine == 0.0 and RewardWeights().lin_vel_fine_sigma == 0.1
    terms = compute_rewards(s, RewardWeights(lin_vel_fine=1.5))
    np.testing.assert_allclose(terms["lin_vel_fine"], 1.5 * DT * np.exp(-errors ** 2 / 0.01), rtol=1e-12)
    assert 0.6 < terms["lin_vel_fine"][1] / terms["lin_vel_fine"][0] < 0.62
    assert terms["lin_vel"][1] / terms["lin_vel"][0] > 0.98
    assert terms["lin_vel_fine"][2] < 1e-3 * terms["lin_vel_fine"][0]
    wide = compute_rewards(s, RewardWeights(lin_vel_fine=1.5, lin_vel_fine_sigma=0.3))["lin_vel_fine"]
    np.testing.assert_allclose(wide, 1.5 * DT * np.exp(-errors ** 2 / 0.09), rtol=1e-12)
    assert yaml_load_typed(schema=RewardWeights, data="lin_vel_fine: 1.5\nlin_vel_fine_sigma: 0.05\n") == \
        RewardWeights(lin_vel_fine=1.5, lin_vel_fine_sigma=0.05)
    for bad in (0.0, -0.1, 11.0, True, float("nan")):
        with pytest.raises(ValueError, match=r"lin_vel_fine_sigma: must be a speed in m/s in \(0, 10\]"):
            RewardWeights(lin_vel_fine_sigma=bad)
