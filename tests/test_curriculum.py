"""Curricula on synthetic tracking scores: indicators, scores, SR rule, particle filters."""

import dataclasses
import json
import math

import numpy as np
import pytest
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from models.morphology import Morphology
from models.reference_robots import reference_robot
from models.sampling import SAMPLING_FACTOR_NAMES, morphology_from_factors, sampling_factor_bounds
from models.terrain.factory import CONFIG_TYPES, terrain_from_config, terrain_parameter_bounds
from models.terrain.params import TABLE
from systems.velocity_command_source import CommandRanges, draw_command
from training.curriculum import (
    ID_BLOCK,
    TERRAIN_ID_BASE,
    ParticleFilterConfig,
    ParticleFilterCurriculum,
    RobotCurriculum,
    RobotCurriculumConfig,
    SamplingRangeConfig,
    SamplingRangeCurriculum,
    TerrainCurriculum,
    TerrainCurriculumConfig,
    TrackingScores,
    skip_slow_commands,
    slow_linear_commands,
    tracking_indicators,
)

NAN = math.nan

# ---------------------------------------------------------------------------- indicators


def test_tracking_indicators_by_hand():
    # Threshold 0.3 * ||(1.0, 0.75)|| = 0.3 * 1.25 = 0.375 m/s along the command.
    command = [[1.0, 0.0, 0.0],     # v along x 0.4 > 0.375 -> 1
               [1.0, 0.0, 0.5],     # 0.35 along x (0.9 sideways does not help) -> 0
               [0.6, 0.8, 0.0],     # (0.3, 0.3) . (0.6, 0.8) = 0.42 -> 1
               [-1.0, 0.0, 0.0],    # moving +0.5 against a -x command: -0.5 -> 0 (signed)
               [0.0, 0.0, 0.0],     # zero: ||(0.1, 0.1, 0.1)|| = 0.173 < 0.2 -> nu_zero 1
               [0.0, 0.0, 0.0],     # zero: ||(0.1, 0.1, 0.15)|| = 0.206 -> 0
               [0.0, 0.0, 1.0]]     # yaw only: neither score
    v = [[0.4, 0.0], [0.35, 0.9], [0.3, 0.3], [0.5, 0.0], [0.1, 0.1], [0.1, 0.1], [0.0, 0.0]]
    wz = [0.0, 0.0, 0.0, 0.0, 0.1, 0.15, 1.0]
    is_zero, nu_lin, nu_zero = tracking_indicators(command, v, wz)
    np.testing.assert_array_equal(is_zero, [False, False, False, False, True, True, False])
    np.testing.assert_array_equal(nu_lin, [1, 0, 1, 0, NAN, NAN, NAN])
    np.testing.assert_array_equal(nu_zero, [NAN, NAN, NAN, NAN, 1, 0, NAN])
    # The paper's literal |projection| counts the backwards walker.
    _, nu_abs, _ = tracking_indicators(command, v, wz, absolute=True)
    assert nu_abs[3] == 1.0
    # 3-D velocities are accepted (z ignored); a larger max_lin raises the bar: 0.3 * 2 = 0.6.
    _, nu_big, _ = tracking_indicators([[1.0, 0.0, 0.0]] * 2, [[0.55, 0, 5.0], [0.65, 0, 0]], [0, 0], max_lin=(2.0, 0.0001))
    np.testing.assert_array_equal(nu_big, [0.0, 1.0])
    with pytest.raises(ValueError, match="base_lin_vel: expected shape"):
        tracking_indicators(command, np.zeros((7, 4)), wz)
    with pytest.raises(ValueError, match="max_lin: expected two finite numbers"):
        tracking_indicators(command, v, wz, max_lin=(1.0, -1.0))


def test_tracking_scores_arithmetic():
    s = TrackingScores()
    # id 5: two linear steps (one tracked) at dt 0.01 and one zero step (tracked);
    # id 7: one yaw-only step (no time) and one zero step (not tracked).
    s.add(np.array([5, 5, 7]), [False, False, False], [1.0, 0.0, NAN], [NAN, NAN, NAN], 0.01)
    s.add(np.array([5, 7]), [True, True], [NAN, NAN], [1.0, 0.0], 0.01)
    s.add(np.array([5]), [False], [1.0], [NAN], 0.02)
    # id 5: linear 0.01 + 0.01 + 0.02 = 0.04 s, tracked 0.03 s -> 0.75; zero 0.01 s tracked -> 1
    assert s.totals(5) == pytest.approx((0.04, 0.03, 0.01, 0.01))
    sc = s.scores()
    assert sc[5] == pytest.approx((0.75, 1.0))
    assert math.isnan(sc[7][0]) and sc[7][1] == 0.0
    assert s.seconds() == pytest.approx({5: 0.05, 7: 0.01})
    # JSON round trip keeps everything.
    t = TrackingScores()
    t.load_state_dict(json.loads(json.dumps(s.state_dict())))
    assert t.scores().keys() == sc.keys() and t.scores()[5] == pytest.approx(sc[5])
    s.reset([7])
    assert set(s.scores()) == {5}
    s.reset()
    assert s.scores() == {}
    # A voided step (NaN under a zero command, e.g. a failed simulation) adds no time.
    s.add(np.array([1]), [True], [NAN], [NAN], 0.01)
    assert s.totals(1) == (0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"nu_zero: indicator values must be in \[0, 1\]"):
        s.add(np.array([1]), [True], [NAN], [2.0], 0.01)
    with pytest.raises(ValueError, match="config_ids: expected a 1-D integer array"):
        s.add(np.array([1.5]), [True], [NAN], [1.0], 0.01)
    with pytest.raises(ValueError, match=r"dt: must be a finite number in \(0, inf\)"):
        s.add(np.array([1]), [True], [NAN], [1.0], 0.0)


def test_zero_step_never_counts_as_linear_time():
    s = TrackingScores()
    # A caller that filled nu_lin = 1 on a zero-command step must not inflate Tr_lin.
    s.add(np.array([1, 1]), [True, False], [1.0, 0.0], [1.0, NAN], 0.01)
    assert s.totals(1) == pytest.approx((0.01, 0.0, 0.01, 0.01))


def test_a_fall_forfeits_the_rest_of_the_episode():
    """A robot that stands 0.2 s under a zero command and falls scores its 0.2 s against the 20 s
    episode it lost (out of the band), not 0.15 of 0.2 s tracked (inside it)."""
    dt = 0.01
    literal, forfeiting = TrackingScores(), TrackingScores()
    for t in range(20):
        tracked = 1.0 if t < 15 else 0.0  # tipping over for the last 50 ms
        lost = 19.8 if t == 19 else 0.0
        literal.add(np.array([3]), [True], [NAN], [tracked], dt)
        forfeiting.add(np.array([3]), [True], [NAN], [tracked], dt, forfeit=np.array([lost]))
    assert literal.scores()[3][1] == pytest.approx(0.75)
    assert forfeiting.totals(3) == pytest.approx((0.0, 0.0, 20.0, 0.15))
    assert forfeiting.scores()[3][1] == pytest.approx(0.0075)
    lo, hi = ParticleFilterConfig().band
    assert lo <= literal.scores()[3][1] <= hi and not lo <= forfeiting.scores()[3][1] <= hi
    # Under a linear command the lost time is linear time; a yaw-only step forfeits nothing.
    s = TrackingScores()
    s.add(np.array([4, 5]), [False, False], [1.0, NAN], [NAN, NAN], dt, forfeit=np.array([2.0, 3.0]))
    assert s.totals(4) == pytest.approx((2.01, 0.01, 0.0, 0.0)) and s.totals(5) == (0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="forfeit: expected"):
        s.add(np.array([4]), [False], [1.0], [NAN], dt, forfeit=np.array([-1.0]))
    with pytest.raises(ValueError, match="falls_forfeit_episode: must be a bool"):
        ParticleFilterConfig(falls_forfeit_episode=1)


def test_slow_linear_commands_cap_a_perfect_trackers_score():
    """Under linear commands no faster than 0.375 m/s nu_lin is 0 even for a robot that tracks them
    exactly, so uniform commands at 80 % of the ranges cap Tr_lin near 0.77; skipping that time lets a
    perfect tracker score 1, while a fall under a slow command still counts against it."""
    slow = slow_linear_commands([[0.3, 0.0, 0.0], [0.2, 0.3, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.0],
                                 [0.0, 0.0, 1.0], [0.0, -0.375, 0.0]])
    np.testing.assert_array_equal(slow, [True, True, False, False, False, True])
    ranges = CommandRanges(range_fraction=0.8, turn_fraction=0.1)
    command = np.array([draw_command(ranges, 11, k) for k in range(20000)])
    _, nu_lin, _ = tracking_indicators(command, command[:, :2], command[:, 2])  # v = command exactly
    literal, skipping = TrackingScores(), TrackingScores()
    ids, zero = np.zeros(len(command), np.int64), np.linalg.norm(command, axis=1) == 0
    literal.add(ids, zero, nu_lin, np.full(len(command), NAN), 0.02)
    skipping.add(ids, zero, skip_slow_commands(nu_lin, slow_linear_commands(command)), np.full(len(command), NAN), 0.02)
    assert literal.scores()[0][0] == pytest.approx(0.77, abs=0.01)
    assert skipping.scores()[0][0] == 1.0
    # A fall (forfeit > 0) under a slow command scores 0 instead of being voided; a failed step stays NaN.
    out = skip_slow_commands([1.0, 0.0, 1.0, NAN], [True, True, False, True], forfeit=np.array([0.0, 5.0, 0.0, 5.0]))
    np.testing.assert_array_equal(out, [NAN, 0.0, 1.0, NAN])
    with pytest.raises(ValueError, match="slow: expected shape"):
        skip_slow_commands([1.0, 0.0], [True])
    with pytest.raises(ValueError, match="skip_slow_commands: must be a bool"):
        ParticleFilterConfig(skip_slow_commands="yes")
    assert ParticleFilterConfig().skip_slow_commands is False  # the paper's reading by default


# ---------------------------------------------------------------------------- sampling range


def test_sampling_range_rule_and_clipping():
    sr = SamplingRangeCurriculum()
    assert sr.sr == 0.1
    assert sr.update(0.5) == 0.1          # below low, clipped at the 0.1 minimum
    assert sr.update(0.71) == 0.11        # above high: + 0.01
    assert sr.update(0.7) == 0.11         # not above high: unchanged
    assert sr.update(0.55) == 0.11        # not below low: unchanged
    assert sr.update(NAN) == 0.11         # no data: unchanged
    assert sr.update(0.54) == 0.1         # - 0.01
    for _ in range(5):
        sr.update(0.9)
    assert sr.sr == 0.15                  # stays on the 0.01 grid (float sums would give 0.15000000000000002)
    for _ in range(100):
        sr.update(0.9)
    assert sr.sr == 1.0                   # clipped at 1
    other = SamplingRangeCurriculum()
    other.load_state_dict(json.loads(json.dumps(sr.state_dict())))
    assert other.sr == 1.0
    with pytest.raises(ValueError, match=r"initial: must be a finite number in \[0.1, 1\]"):
        SamplingRangeConfig(initial=0.05)
    with pytest.raises(ValueError, match=r"low: must be a finite number in \[0, 0.7\]"):
        SamplingRangeConfig(low=0.8)


# ---------------------------------------------------------------------------- particle filter


def _pf(p=10, d=2, seed=0, fresh_value=0.123, admit=None, **cfg):
    config = ParticleFilterConfig(num_particles=p, **cfg)
    x = np.stack([np.linspace(0.0, 0.9, p)] * d, axis=1)
    return ParticleFilterCurriculum(x, np.zeros(d), np.ones(d), lambda g: np.full(d, fresh_value), config,
                                    np.random.default_rng(seed), admit=admit, id_base=1000)


def test_weights_are_band_indicators():
    pf = _pf(p=5)
    ids = pf.ids
    scores = {int(ids[0]): (0.5, 0.99),    # lin in band only -> 1/2
              int(ids[1]): (0.45, 0.95),   # both in band (inclusive) -> 1
              int(ids[2]): (0.2, 0.3),     # neither -> 0
              int(ids[3]): (0.96, 0.5)}    # zero in band only -> 1/2
    # ids[4] has no data: each term takes the mean over the scored particles,
    # lin (1 + 1 + 0 + 0) / 4 = 0.5, zero (0 + 1 + 0 + 1) / 4 = 0.5 -> w = 0.5
    w, stats = pf.weights(scores)
    np.testing.assert_allclose(w, [0.5, 1.0, 0.0, 0.5, 0.5])
    assert stats["scored"] == 4 and stats["lin_in_band"] == 0.5
    # gamma = 0 (terrain): only the linear term counts.
    pf0 = _pf(p=5, zero_weight=0.0)
    w0, _ = pf0.weights({int(i): s for i, s in zip(pf0.ids, scores.values())})
    np.testing.assert_allclose(w0, [0.5, 0.5, 0.0, 0.0, 0.25])


def test_resampling_keeps_only_in_band_particles():
    pf = _pf(p=10, walk_fraction=0.0, fresh_fraction=0.0)
    before, ids = pf.particles, pf.ids
    good = [2, 5, 7]
    scores = {int(i): ((0.6, 0.6) if k in good else (0.99, 0.1)) for k, i in enumerate(ids)}
    summary = pf.update(scores)
    after = pf.particles
    # Every particle is a copy of an in-band one; the in-band ones kept their slots and ids.
    assert all(any(np.array_equal(row, before[g]) for g in good) for row in after)
    for g in good:
        np.testing.assert_array_equal(after[g], before[g])
        assert pf.ids[g] == ids[g]
    copies = [sum(np.array_equal(row, before[g]) for row in after) for g in good]
    assert sorted(copies) == [3, 3, 4]
    changed = [k for k in range(10) if k not in good]
    assert all(pf.ids[k] != ids[k] for k in changed)
    assert len(set(pf.ids.tolist())) == 10 and min(pf.ids[changed]) >= 1000 + 10
    assert summary["resampled"] == 7 and summary["walked"] == 0 and summary["fresh"] == 0


def test_all_zero_weights_keep_every_particle():
    pf = _pf(p=6, walk_fraction=0.0, fresh_fraction=0.0)
    before, ids = pf.particles, pf.ids
    pf.update({int(i): (0.1, 0.1) for i in ids})
    np.testing.assert_array_equal(pf.particles, before)
    np.testing.assert_array_equal(pf.ids, ids)


def test_nearest_when_none_in_band_weights_by_distance_to_the_band():
    # Terrain filter (gamma 0): every scored particle below the band [0.45, 0.95]. Distances
    # 0.45-0.16 = 0.29, 0.35, 0.41, 0.45 (max) -> c = 1 - d / 0.45; the unscored one takes the mean.
    pf = _pf(p=5, zero_weight=0.0, nearest_when_none_in_band=True, walk_fraction=0.0, fresh_fraction=0.0)
    ids, before = pf.ids, pf.particles
    scores = {int(ids[0]): (0.16, NAN), int(ids[1]): (0.10, NAN), int(ids[2]): (0.04, NAN),
              int(ids[3]): (0.0, NAN)}
    w, stats = pf.weights(scores)
    c = [0.16 / 0.45, 0.10 / 0.45, 0.04 / 0.45, 0.0]
    np.testing.assert_allclose(w, 0.5 * np.array([*c, np.mean(c)]))
    assert stats["nearest"] == 1
    summary = pf.update(scores)
    # The farthest (Tr 0) is replaced; the nearest keeps its slot and id and gains a copy.
    assert summary["resampled"] >= 1 and pf.ids[0] == ids[0]
    assert not any(np.array_equal(row, before[3]) for row in pf.particles)
    assert sum(np.array_equal(row, before[0]) for row in pf.particles) >= 2
    # Above the band the hardest-to-track (the lowest score) is the nearest.
    pf = _pf(p=5, zero_weight=0.0, nearest_when_none_in_band=True)
    ids = pf.ids
    w, _ = pf.weights({int(ids[0]): (0.97, NAN), int(ids[1]): (1.0, NAN)})
    np.testing.assert_allclose(w[:2], [0.5 * (1 - 0.02 / 0.05), 0.0])
    # One particle in the band: the paper's rule as before, nothing else weighted.
    w, stats = pf.weights({int(ids[0]): (0.5, NAN), int(ids[1]): (0.1, NAN)})
    np.testing.assert_allclose(w[:2], [0.5, 0.0])
    assert stats["nearest"] == 0
    # Off (the paper's reading), or every score as far from the band: every particle kept.
    off = _pf(p=5, zero_weight=0.0, walk_fraction=0.0, fresh_fraction=0.0)
    off.update({int(i): (0.1, NAN) for i in off.ids})
    np.testing.assert_array_equal(off.particles, before)
    w, stats = pf.weights({int(i): (0.1, NAN) for i in pf.ids})
    assert not np.any(w > 0) and stats["nearest"] == 0
    with pytest.raises(ValueError, match="nearest_when_none_in_band: must be a bool"):
        ParticleFilterConfig(nearest_when_none_in_band="yes")


@pytest.mark.parametrize("p, walk, fresh, n_walk, n_fresh", [(30, 0.1, 0.4, 3, 12), (12, 0.4, 0.1, 5, 1),
                                                             (10, 0.25, 0.25, 3, 3)])
def test_walk_and_fresh_counts_and_id_changes(p, walk, fresh, n_walk, n_fresh):
    pf = _pf(p=p, walk_fraction=walk, fresh_fraction=fresh)
    before, ids = pf.particles, pf.ids
    # No scores: equal weights, resampling keeps everything, so only walks and fresh samples change slots.
    summary = pf.update({})
    after = pf.particles
    is_fresh = np.all(after == 0.123, axis=1)
    moved = np.any(after != before, axis=1)
    assert summary["walked"] == n_walk and summary["fresh"] == n_fresh and summary["resampled"] == 0
    assert is_fresh.sum() == n_fresh and moved.sum() == n_walk + n_fresh
    np.testing.assert_array_equal(pf.ids != ids, moved)
    assert sorted(pf.ids[moved].tolist()) == list(range(1000 + p, 1000 + p + n_walk + n_fresh))


def test_walk_moves_toward_or_past_the_nearest_distinct_neighbour():
    x = np.array([[0.2], [0.2], [0.5], [1.0]])
    pf = ParticleFilterCurriculum(x, [0.0], [1.0], lambda g: np.array([0.0]),
                                  ParticleFilterConfig(num_particles=4), np.random.default_rng(3))
    # From 0.2 the copy at 0.2 is skipped; the nearest distinct neighbour is 0.5: u in [0, 1.5) -> [0.2, 0.65).
    steps = np.array([pf._walk(x[0], x[1:])[0] for _ in range(500)])
    assert steps.min() >= 0.2 and steps.max() < 0.65 and steps.max() > 0.5  # some go past the neighbour
    # Clipped to the bounds: from 0.5 toward 1.0 with reach 1.5 can reach 1.25, clipped to 1.
    pf.config.walk_reach = 3.0
    far = np.array([pf._walk(np.array([0.9]), np.array([[1.0], [0.0]]))[0] for _ in range(200)])
    assert far.max() == 1.0 and far.min() >= 0.9


def test_bounds_respected_over_many_updates():
    rng = np.random.default_rng(5)
    lower, upper = np.array([-1.0, 0.0, 10.0]), np.array([1.0, 0.5, 20.0])
    x = rng.uniform(lower, upper, (12, 3))
    pf = ParticleFilterCurriculum(x, lower, upper, lambda g: g.uniform(lower, upper),
                                  ParticleFilterConfig(num_particles=12, walk_fraction=0.5, fresh_fraction=0.2,
                                                       walk_reach=3.0), np.random.default_rng(6))
    for _ in range(50):
        pf.update({int(i): (rng.uniform(), rng.uniform()) for i in pf.ids})
        assert np.all(pf.particles >= lower) and np.all(pf.particles <= upper)


def test_reproducible_and_state_dict_round_trip_continues_identically():
    def scores_for(pf, seed):
        r = np.random.default_rng(seed)
        return {int(i): (r.uniform(), r.uniform()) for i in pf.ids}

    a, b = _pf(p=12, seed=9, walk_fraction=0.3, fresh_fraction=0.2), _pf(p=12, seed=9, walk_fraction=0.3,
                                                                          fresh_fraction=0.2)
    for k in range(3):
        sa, sb = a.update(scores_for(a, k)), b.update(scores_for(b, k))
        assert sa == sb
    np.testing.assert_array_equal(a.particles, b.particles)
    np.testing.assert_array_equal(a.ids, b.ids)

    saved = json.loads(json.dumps(a.state_dict()))
    expected = a.update(scores_for(a, 10))
    c = _pf(p=12, seed=12345, walk_fraction=0.3, fresh_fraction=0.2)   # another seed: the state brings the RNG
    c.load_state_dict(saved)
    got = c.update(scores_for(c, 10))
    assert got == expected
    np.testing.assert_array_equal(c.particles, a.particles)
    np.testing.assert_array_equal(c.ids, a.ids)
    assert c.updates == a.updates == 4


def test_admission_rejections_keep_the_slot_and_are_counted():
    pf = _pf(p=10, walk_fraction=0.2, fresh_fraction=0.3, admit=lambda x: False, max_admission_tries=4)
    before, ids = pf.particles, pf.ids
    s = pf.update({})
    assert s["walked"] == 0 and s["fresh"] == 0 and s["rejected"] == (2 + 3) * 4
    np.testing.assert_array_equal(pf.particles, before)
    np.testing.assert_array_equal(pf.ids, ids)


def test_sample_slot_and_particle_access():
    pf = _pf(p=4)
    rng = np.random.default_rng(0)
    slots = [pf.sample_slot(rng) for _ in range(400)]
    assert set(slots) == {0, 1, 2, 3}
    np.testing.assert_allclose(pf.particle(3), [0.9, 0.9])
    with pytest.raises(ValueError, match=r"slot: must be an integer in \[0, 3\]"):
        pf.particle(4)


def test_bad_particle_filter_inputs_named():
    with pytest.raises(ValueError, match=r"walk_fraction: must be a finite number in \[0, 1\]"):
        ParticleFilterConfig(walk_fraction=1.5)
    with pytest.raises(ValueError, match="walk_fraction \\+ fresh_fraction"):
        ParticleFilterConfig(walk_fraction=0.7, fresh_fraction=0.7)
    with pytest.raises(ValueError, match="band: expected"):
        ParticleFilterConfig(band=[0.9, 0.5])
    with pytest.raises(ValueError, match=r"num_particles: must be an integer in \[1"):
        ParticleFilterConfig(num_particles=0)
    with pytest.raises(ValueError, match=r"initial_particles: expected shape \(30, d\)"):
        ParticleFilterCurriculum(np.zeros((3, 2)), [0, 0], [1, 1], lambda g: np.zeros(2), None,
                                 np.random.default_rng(0))
    with pytest.raises(ValueError, match="initial_particles: every particle must lie within"):
        ParticleFilterCurriculum(np.full((30, 1), 2.0), [0], [1], lambda g: np.zeros(1), None,
                                 np.random.default_rng(0))
    with pytest.raises(ValueError, match="rng: expected a numpy.random.Generator"):
        ParticleFilterCurriculum(np.zeros((30, 1)), [0], [1], lambda g: np.zeros(1), None, 0)
    pf = _pf(p=4, fresh_value=7.0, fresh_fraction=0.5)
    with pytest.raises(ValueError, match="sample_fresh: every particle must lie within"):
        pf.update({})


def test_configs_load_from_drake_yaml():
    c = yaml_load_typed(schema=ParticleFilterConfig, data="num_particles: 12\nband: [0.4, 0.9]\n")
    assert c == ParticleFilterConfig(num_particles=12, band=[0.4, 0.9])
    t = yaml_load_typed(schema=TerrainCurriculumConfig, data="sampling_range: {step: 0.02}\n")
    assert t.particle_filter == ParticleFilterConfig(num_particles=12, walk_fraction=0.4, fresh_fraction=0.1,
                                                     zero_weight=0.0)
    assert t.sampling_range.step == 0.02
    r = yaml_load_typed(schema=RobotCurriculumConfig, data=yaml_dump_typed(RobotCurriculumConfig()))
    assert r == RobotCurriculumConfig() and r.particle_filter.num_particles == 30


# ---------------------------------------------------------------------------- terrain curriculum

ROBOTS = ("a1", "aliengo", "anymal_b", "anymal_c")


def test_terrain_kind_lottery_frequencies_and_configs():
    tc = TerrainCurriculum(ROBOTS, rng=np.random.default_rng(0))
    rng = np.random.default_rng(1)
    kinds = []
    for k in range(20000):
        kind, slot, config, cid = tc.draw(ROBOTS[k % 4], rng)
        kinds.append(kind)
        if k < 40:
            assert isinstance(config, CONFIG_TYPES[kind]) and 0 <= slot < 12
            assert cid == tc.filters[(ROBOTS[k % 4], kind)].particle_id(slot) and cid >= TERRAIN_ID_BASE
    freq = {k: kinds.count(k) / len(kinds) for k in ("flat", "slope", "stairs", "hilly")}
    # Binomial std at p = 0.3, n = 20000 is 0.0032: 0.02 is a loose (6 sigma) bound.
    assert freq == pytest.approx({"flat": 0.1, "slope": 0.3, "stairs": 0.3, "hilly": 0.3}, abs=0.02)


def test_terrain_initial_particles_are_sr0_draws_and_seed_is_the_id():
    tc = TerrainCurriculum(["a1"], rng=np.random.default_rng(0))
    for kind in ("flat", "slope", "stairs", "hilly"):
        pf = tc.filters[("a1", kind)]
        assert pf.num_particles == 12
        for name, row in zip(TABLE[kind], pf.particles.T):
            lo, hi = TABLE[kind][name].interval(0.1)
            assert np.all(row >= lo) and np.all(row <= hi)
    hilly = tc.config_for("a1", "hilly", 3)
    assert hilly.seed == tc.filters[("a1", "hilly")].particle_id(3) % (2**31 - 1)
    assert hilly.num_samples == round(hilly.num_samples)
    assert terrain_from_config("stairs", tc.config_for("a1", "stairs", 0)).name == "stairs"
    # Ids of the 4 kinds live in separate blocks.
    bases = sorted(int(tc.filters[("a1", k)].ids[0]) // ID_BLOCK for k in ("flat", "slope", "stairs", "hilly"))
    assert len(set(bases)) == 4


def test_terrain_sr_follows_mean_tracking_and_fresh_samples_use_it():
    cfg = TerrainCurriculumConfig(particle_filter=ParticleFilterConfig(
        num_particles=12, walk_fraction=0.0, fresh_fraction=1.0, zero_weight=0.0))
    tc = TerrainCurriculum(["a1", "anymal_c"], cfg, rng=np.random.default_rng(2))
    stairs = tc.filters[("a1", "stairs")]
    # a1 stairs: mean Tr_lin (0.8 * 6 + 0.7 * 6) / 12 = 0.75 > 0.7; one config without linear data is ignored.
    scores = {int(i): (0.8 if k < 6 else 0.7, NAN) for k, i in enumerate(stairs.ids)}
    scores[int(stairs.ids[11])] = (NAN, 0.5)
    # a1 slope: 0.5 < 0.55 (clipped at the 0.1 minimum); anymal_c stairs: 0.6 -> unchanged.
    scores.update({int(i): (0.5, NAN) for i in tc.filters[("a1", "slope")].ids})
    scores.update({int(i): (0.6, NAN) for i in tc.filters[("anymal_c", "stairs")].ids})
    out = tc.update(scores)
    assert out["a1/stairs"]["tr_lin_mean"] == pytest.approx((0.8 * 6 + 0.7 * 5) / 11)
    assert out["a1/stairs"]["sr"] == 0.11 and tc.summary()["a1/stairs"]["sr"] == 0.11
    assert out["a1/slope"]["sr"] == 0.1 and out["anymal_c/stairs"]["sr"] == 0.1
    assert math.isnan(out["a1/hilly"]["tr_lin_mean"]) and out["a1/hilly"]["sr"] == 0.1
    # Every a1 stairs particle is a fresh draw at SR 0.11; SR 0.1 would cap max_height at 0.159.
    lo, hi = TABLE["stairs"]["max_height"].interval(0.11)
    heights = tc.filters[("a1", "stairs")].particles[:, 1]
    assert np.all((heights >= lo) & (heights <= hi)) and hi == pytest.approx(0.01 + 0.11 * 1.49)


def test_terrain_state_round_trip_continues_identically():
    a = TerrainCurriculum(["a1"], rng=np.random.default_rng(4))
    scores = {int(i): (0.8, 0.5) for pf in a.filters.values() for i in pf.ids}
    a.update(scores)
    saved = json.loads(json.dumps(a.state_dict()))
    scores2 = {int(i): (0.5, 0.5) for pf in a.filters.values() for i in pf.ids}
    expected = a.update(scores2)
    b = TerrainCurriculum(["a1"], rng=np.random.default_rng(99))
    b.load_state_dict(saved)
    assert b.summary()["a1/stairs"]["sr"] == 0.11
    assert b.update(scores2) == expected
    for key in a.filters:
        np.testing.assert_array_equal(a.filters[key].particles, b.filters[key].particles)
    bounds = terrain_parameter_bounds("hilly")
    assert np.all(b.filters[("a1", "hilly")].particles >= bounds[0])


# ---------------------------------------------------------------------------- robot curriculum


def test_robot_curriculum_morphologies_and_draws():
    rc = RobotCurriculum(["a1", "anymal_c"], rng=np.random.default_rng(0))
    ref = reference_robot("a1")
    pf = rc.filters["a1"]
    assert pf.num_particles == 30 and pf.names == SAMPLING_FACTOR_NAMES
    # Slot 0 is the reference itself.
    assert dataclasses.replace(rc.morphology("a1", 0), name=ref.name) == ref
    lower, upper = sampling_factor_bounds()
    for slot in range(30):
        m = rc.morphology("a1", slot)
        assert isinstance(m, Morphology) and m.name == f"a1_c{pf.particle_id(slot)}"
        assert m == morphology_from_factors(ref, pf.particle(slot), name=m.name)
        assert np.all(pf.particle(slot) >= lower) and np.all(pf.particle(slot) <= upper)
    slot, cid, m = rc.draw("anymal_c", np.random.default_rng(1))
    assert cid == rc.filters["anymal_c"].particle_id(slot) and m.name.endswith(f"_c{cid}")
    # Robot ids and terrain ids never collide.
    all_ids = np.concatenate([f.ids for f in rc.filters.values()])
    assert len(set(all_ids.tolist())) == 60 and all_ids.max() < TERRAIN_ID_BASE
    with pytest.raises(ValueError, match="robot: must be one of"):
        rc.draw("spot", np.random.default_rng(0))
    with pytest.raises(ValueError, match="robots: unknown robot 'spot'"):
        RobotCurriculum(["spot"], rng=np.random.default_rng(0))


def test_robot_curriculum_admission_hook_screens_and_counts():
    ref = reference_robot("aliengo")
    light = lambda m: m.base_mass <= ref.base_mass          # rejects about half of the draws
    rc = RobotCurriculum(["aliengo"], rng=np.random.default_rng(3), admit=light)
    assert rc.summary()["aliengo"]["rejected"] > 0
    assert all(rc.morphology("aliengo", s).base_mass <= ref.base_mass for s in range(30))
    before = rc.rejected["aliengo"]
    out = rc.update({})
    assert out["aliengo"]["fresh"] == 12 and out["aliengo"]["walked"] == 3
    assert rc.rejected["aliengo"] == before + out["aliengo"]["rejected"]
    assert all(rc.morphology("aliengo", s).base_mass <= ref.base_mass for s in range(30))


def test_robot_curriculum_reproducible_and_round_trips():
    a = RobotCurriculum(["a1"], rng=np.random.default_rng(8))
    b = RobotCurriculum(["a1"], rng=np.random.default_rng(8))
    np.testing.assert_array_equal(a.filters["a1"].particles, b.filters["a1"].particles)
    scores = {int(i): (0.6, 0.6 if k % 2 else 0.99) for k, i in enumerate(a.filters["a1"].ids)}
    a.update(scores)
    saved = json.loads(json.dumps(a.state_dict()))
    expected = a.update(scores)
    c = RobotCurriculum(["a1"], rng=np.random.default_rng(0))
    c.load_state_dict(saved)
    assert c.update(scores) == expected
    assert [c.morphology("a1", s) for s in range(30)] == [a.morphology("a1", s) for s in range(30)]
