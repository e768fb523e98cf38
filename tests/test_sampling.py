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
    # Links scaled by 0.1-1.9 make robots whose base sinks, that tip over or whose legs collide
    # (seed 0: draws 6, 8 and 10): those draws are rejected and counted, never returned.
    wild = MorphologySamplingConfig(link_length=0.9)
    samples, rejected = admitted_samples("a1", n=9, seed=0, config=wild)
    assert len(samples) == 9 and rejected >= 2
    assert all(not stand_test(m).fell for m in samples)


# ---------------------------------------------------------------- factor vectors (curriculum interface)

from models.sampling import (  # noqa: E402
    NUM_SAMPLING_FACTORS,
    SAMPLING_FACTOR_NAMES,
    draw_sampling_factors,
    identity_factors,
    morphology_from_factors,
    sampling_factor_bounds,
)


def _legacy_sample_morphology(reference, rng, config=None, sr=1.0, name=None):
    """sample_morphology as it was before the factor-vector refactor (verbatim), to pin equality."""
    c = MorphologySamplingConfig() if config is None else config

    def factor(half_width):
        return float(rng.uniform(1 - sr * half_width, 1 + sr * half_width))

    s_hip = factor(c.hip_position)
    vec = lambda v, s: (np.asarray(v) * s).tolist()
    base_size = np.asarray(reference.base_size) * np.array([s_hip, s_hip, 1.0])
    kp_f, kd_f, tau_f = factor(c.pd_gain), factor(c.pd_gain), factor(c.torque_limit)
    return dataclasses.replace(
        reference,
        name=name or reference.name,
        hip_position=vec(reference.hip_position, s_hip),
        base_size=base_size.tolist(),
        hfe_offset=vec(reference.hfe_offset, factor(c.link_length)),
        kfe_offset=vec(reference.kfe_offset, factor(c.link_length)),
        foot_offset=vec(reference.foot_offset, factor(c.link_length)),
        base_mass=reference.base_mass * factor(c.base_mass),
        hip_mass=reference.hip_mass * factor(c.link_mass),
        thigh_mass=reference.thigh_mass * factor(c.link_mass),
        shank_mass=reference.shank_mass * factor(c.link_mass),
        base_com=(np.asarray(reference.base_com) + rng.uniform(-sr * c.base_com, sr * c.base_com, 3)).tolist(),
        base_inertia=None if reference.base_inertia is None else reference.base_inertia,
        kp=vec(reference.kp, kp_f),
        kd=vec(reference.kd, kd_f),
        torque_limit=vec(reference.torque_limit, tau_f),
        foot_radius=reference.foot_radius * factor(c.foot_radius),
    )


@pytest.mark.parametrize("robot", ["a1", "aliengo", "anymal_b", "anymal_c"])
@pytest.mark.parametrize("sr", [1.0, 0.3])
def test_refactor_gives_identical_draws(robot, sr):
    ref = reference_robot(robot)
    wild = MorphologySamplingConfig(link_length=0.5, base_com=0.1)
    for config in (None, wild):
        a, b = np.random.default_rng(11), np.random.default_rng(11)
        for _ in range(4):
            assert sample_morphology(ref, a, config, sr, "x") == _legacy_sample_morphology(ref, b, config, sr, "x")
        # The streams stay in step: same number of draws consumed.
        assert a.uniform() == b.uniform()


def test_factor_vector_round_trip_reproduces_sample_morphology():
    ref = reference_robot("anymal_c")
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    for _ in range(5):
        f = draw_sampling_factors(a)
        assert f.shape == (NUM_SAMPLING_FACTORS,) == (len(SAMPLING_FACTOR_NAMES),)
        assert morphology_from_factors(ref, f, "s") == sample_morphology(ref, b, name="s")


def test_factor_vector_meaning_by_hand():
    ref = reference_robot("a1")
    f = identity_factors()
    assert morphology_from_factors(ref, f) == ref
    f[SAMPLING_FACTOR_NAMES.index("base_mass")] = 1.25
    f[SAMPLING_FACTOR_NAMES.index("kfe_offset")] = 0.9
    f[SAMPLING_FACTOR_NAMES.index("base_com_y")] = 0.02
    m = morphology_from_factors(ref, f)
    assert m.base_mass == pytest.approx(1.25 * ref.base_mass)
    np.testing.assert_allclose(m.kfe_offset, 0.9 * np.asarray(ref.kfe_offset))
    np.testing.assert_allclose(m.base_com, np.asarray(ref.base_com) + [0.0, 0.02, 0.0])
    assert m.hip_mass == ref.hip_mass and m.kp == ref.kp
    with pytest.raises(ValueError, match="factors: expected 15 finite numbers"):
        morphology_from_factors(ref, np.ones(14))


def test_factor_bounds_by_hand_and_contain_draws():
    lower, upper = sampling_factor_bounds(MorphologySamplingConfig(), sr=0.5)
    by_name = dict(zip(SAMPLING_FACTOR_NAMES, zip(lower, upper)))
    assert by_name["hip_position"] == pytest.approx((0.925, 1.075))     # 1 -+ 0.5 * 0.15
    assert by_name["kd"] == pytest.approx((0.9, 1.1))                   # 1 -+ 0.5 * 0.20
    assert by_name["base_com_z"] == pytest.approx((-0.015, 0.015))      # 0 -+ 0.5 * 0.03
    rng = np.random.default_rng(2)
    draws = np.array([draw_sampling_factors(rng, sr=0.5) for _ in range(300)])
    assert np.all(draws >= lower) and np.all(draws <= upper)
    with pytest.raises(ValueError, match="sr: must be in"):
        sampling_factor_bounds(sr=1.5)


# ---------------------------------------------------------------- stand-pose randomisation (ours, opt-in)

from models.sampling import POSE_FACTOR_NAMES, sampling_factor_names  # noqa: E402


def test_pose_factors_follow_the_fifteen_and_leave_pose_free_draws_as_they_were():
    pose = MorphologySamplingConfig(nominal_hfe=0.3, nominal_kfe=0.2)
    assert sampling_factor_names() == SAMPLING_FACTOR_NAMES
    assert sampling_factor_names(pose) == SAMPLING_FACTOR_NAMES + POSE_FACTOR_NAMES
    assert identity_factors().shape == (15,) and identity_factors(pose).shape == (19,)
    a, b = np.random.default_rng(4), np.random.default_rng(4)
    with_pose, without = draw_sampling_factors(a, pose), draw_sampling_factors(b, MorphologySamplingConfig())
    np.testing.assert_array_equal(with_pose[:15], without)  # the same 15 draws, then four more
    assert np.all(np.abs(with_pose[15:17]) <= 0.3) and np.all(np.abs(with_pose[17:]) <= 0.2)
    lower, upper = sampling_factor_bounds(pose, sr=0.5)
    np.testing.assert_allclose(lower[15:], [-0.15, -0.15, -0.1, -0.1])
    np.testing.assert_allclose(upper[15:], [0.15, 0.15, 0.1, 0.1])
    with pytest.raises(ValueError, match=r"nominal_hfe: half-width must be in \[0, 0.5\], got 0.6"):
        MorphologySamplingConfig(nominal_hfe=0.6)


def test_pose_factors_shift_the_front_and_hind_thighs_and_knees_by_hand():
    ref = reference_robot("a1")
    pose = MorphologySamplingConfig(nominal_hfe=0.3)
    f = identity_factors(pose)
    assert morphology_from_factors(ref, f) == ref
    f[15:] = [0.1, -0.2, 0.05, -0.1]  # HFE front, HFE hind, KFE front, KFE hind
    q, q0 = np.asarray(morphology_from_factors(ref, f).nominal_q), np.asarray(ref.nominal_q)
    np.testing.assert_allclose(q - q0, [0, 0.1, 0.05, 0, 0.1, 0.05, 0, -0.2, -0.1, 0, -0.2, -0.1])
    with pytest.raises(ValueError, match="factors: expected 15 finite numbers.*or 19 with nominal_hfe_front"):
        morphology_from_factors(ref, np.ones(17))


def test_a_pose_sampling_robot_curriculum_trains_on_shifted_stand_poses():
    from training.curriculum.robots import RobotCurriculum, RobotCurriculumConfig

    config = RobotCurriculumConfig(sampling=MorphologySamplingConfig(nominal_hfe=0.35, nominal_kfe=0.2))
    rc = RobotCurriculum(["a1"], config, rng=np.random.default_rng(0))
    pf = rc.filters["a1"]
    assert pf.names == SAMPLING_FACTOR_NAMES + POSE_FACTOR_NAMES and pf.particles.shape == (30, 19)
    ref = reference_robot("a1")
    shifts = np.array([np.asarray(rc.morphology("a1", s).nominal_q) - ref.nominal_q for s in range(30)])
    assert np.all(shifts[0] == 0)  # slot 0 is the reference
    assert np.all(shifts[:, 0::3] == 0)  # HAA untouched
    assert np.abs(shifts[:, 7]).max() > 0.1 and np.abs(shifts[:, 7]).max() <= 0.35  # the hind thighs move
    assert "nominal_hfe_hind" in rc.summary()["a1"]["mean"]
