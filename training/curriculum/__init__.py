"""Curricula over robot and terrain configurations (the paper's "Parameter Sampling Strategies").

Pieces, bottom up:

- :func:`tracking_indicators` - the per-step indicators nu_lin, nu_zero (paper eq. "tracking").
- :class:`TrackingScores` - seconds under each kind of command and seconds tracked, per
  configuration id, giving Tr_lin and Tr_zero.
- :class:`ParticleFilterCurriculum` - the SIR particle filter over real parameter vectors
  (weights from band indicators, systematic resampling, nearest-neighbour walks, fresh samples).
- :class:`SamplingRangeCurriculum` - the performance-based SR rule (paper eq. "sr").
- :class:`RobotCurriculum` - one particle filter of morphology factor vectors per reference robot.
- :class:`TerrainCurriculum` - one particle filter of terrain parameter vectors per (reference
  robot, terrain kind), its fresh samples drawn at that pair's SR.

Configuration ids. Every particle slot carries an integer id; a slot whose particle changes gets
a new id, so the scores of an old particle are never mixed into a new one. Ids are unique across
all curricula of a run (each particle filter owns a block of ``ID_BLOCK`` ids; robot blocks start
at ``ROBOT_ID_BASE``, terrain blocks at ``TERRAIN_ID_BASE``), so one :class:`TrackingScores` can
hold both: each env step is added once with the robot id and once with the terrain id, and each
curriculum's ``update`` picks out its own ids.

When to update (``update_period_s``, the paper's N_traj = 20 s) is the caller's decision; the
filters only act on the scores they are given. A caller typically updates once every configuration
has had about N_traj seconds of rollouts (``TrackingScores.seconds``), then resets the scores.
"""


from training.curriculum.particle_filter import (
    ID_BLOCK,
    ROBOT_ID_BASE,
    TERRAIN_ID_BASE,
    ParticleFilterConfig,
    ParticleFilterCurriculum,
)
from training.curriculum.robots import RobotCurriculum, RobotCurriculumConfig
from training.curriculum.sampling_range import SamplingRangeConfig, SamplingRangeCurriculum
from training.curriculum.terrains import TerrainCurriculum, TerrainCurriculumConfig
from training.curriculum.tracking import (TRACKING_FRACTION, ZERO_SPEED_LIMIT, TrackingScores, skip_slow_commands,
                                          slow_linear_commands, tracking_indicators)

__all__ = ["ID_BLOCK", "ROBOT_ID_BASE", "TERRAIN_ID_BASE", "TRACKING_FRACTION", "ZERO_SPEED_LIMIT",
           "ParticleFilterConfig", "ParticleFilterCurriculum", "RobotCurriculum", "RobotCurriculumConfig",
           "SamplingRangeConfig", "SamplingRangeCurriculum", "TerrainCurriculum", "TerrainCurriculumConfig",
           "TrackingScores", "skip_slow_commands", "slow_linear_commands", "tracking_indicators"]
