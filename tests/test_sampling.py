import dataclasses

import numpy as np
import pytest

from diagrams.admission import admitted_samples, stand_test
from models.reference_robots import reference_robot
from models.sampling import MorphologySamplingConfig, sample_morphology


def _draws(seed, n=5):
    rng = np.random.default_rng(seed)
    return [sample_morphology(reference_robot("aliengo"), rng) for _ in range(n)]


def test_reproducible_from_seed():
    assert _draws(7) == _draws(7)
    assert _draws(7) != _draws(8)


def test_draws_inside_their_ranges():
    ref = reference_robot("anymal_b")
    c = MorphologySamplingConfig()
    rng = np.random.default_rng(0)
    for _ in range(200):
        s = sample_morphology(ref, rng, c)
        scale = np.linalg.norm(s.kfe_offset) / np.linalg.norm(ref.kfe_offset)
        assert 1 - c.link_length <= scale <= 1 + c.link_length
        hip_scale = s.hip_position[0] / ref.hip_position[0]
        assert 1 - c.hip_position <= hip_scale <= 1 + c.hip_position
        for f in ("base_mass",):
            assert 1 - c.base_mass <= getattr(s, f) / getattr(ref, f) <= 1 + c.base_mass
        for f in ("hip_mass", "thigh_mass", "shank_mass"):
            assert 1 - c.link_mass <= getattr(s, f) / getattr(ref, f) <= 1 + c.link_mass
        assert np.all(np.abs(np.subtract(s.base_com, ref.base_com)) <= c.base_com)
        assert 1 - c.pd_gain <= s.kp[0] / ref.kp[0] <= 1 + c.pd_gain
        assert 1 - c.torque_limit <= s.torque_limit[0] / ref.torque_limit[0] <= 1 + c.torque_limit
        # Direction of every offset is kept.
        np.testing.assert_allclose(np.sign(s.foot_offset), np.sign(ref.foot_offset))


def test_sampling_range_shrinks_draws():
    ref = reference_robot("a1")
    rng = np.random.default_rng(1)
    masses = [sample_morphology(ref, rng, sr=0.1).base_mass / ref.base_mass for _ in range(100)]
    assert max(abs(np.subtract(masses, 1.0))) <= 0.1 * MorphologySamplingConfig().base_mass + 1e-12
    with pytest.raises(ValueError, match="sr: must be in"):
        sample_morphology(ref, rng, sr=0.0)


def test_bad_sampling_config():
    with pytest.raises(ValueError, match="link_mass: half-width must be in"):
        MorphologySamplingConfig(link_mass=1.5)


def test_admission_rejects_an_impossible_sample():
    # A base as tall as the legs: it sits on the ground at the nominal stance.
    bad = dataclasses.replace(reference_robot("a1"), base_size=[0.267, 0.194, 0.7])
    result = stand_test(bad)
    assert result.fell and result.failure == "non-foot ground contact"


def test_admitted_samples_reproducible_and_counted():
    a, rejected_a = admitted_samples("a1", n=3, seed=4)
    b, rejected_b = admitted_samples("a1", n=3, seed=4)
    assert a == b and rejected_a == rejected_b >= 0
    assert [m.name for m in a] == ["a1_s4_0", "a1_s4_1", "a1_s4_2"]
    assert all(not stand_test(m).fell for m in a)


def test_admission_counts_rejections():
    # Legs down to 10 % of their length put the base on the ground: those draws are
    # rejected and counted, never returned.
    wild = MorphologySamplingConfig(link_length=0.9)
    samples, rejected = admitted_samples("a1", n=6, seed=0, config=wild)
    assert len(samples) == 6 and rejected >= 2
    assert all(not stand_test(m).fell for m in samples)
