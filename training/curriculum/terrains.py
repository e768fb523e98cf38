"""Per (reference robot, terrain kind) a particle filter of terrain parameter vectors, fresh samples at the pair's SR."""

import math
from dataclasses import dataclass, field

import numpy as np

from models.terrain.factory import (
    KIND_PROBABILITIES,
    TERRAIN_KINDS,
    draw_terrain_parameter_vector,
    sample_terrain_kind,
    terrain_config_from_vector,
    terrain_parameter_bounds,
    terrain_parameter_names,
)
from training.curriculum.particle_filter import (
    ID_BLOCK,
    TERRAIN_ID_BASE,
    ParticleFilterConfig,
    ParticleFilterCurriculum,
    _split_rng,
)
from training.curriculum.sampling_range import SamplingRangeConfig, SamplingRangeCurriculum

# ---------------------------------------------------------------------------- terrains


def _terrain_particle_filter_default() -> ParticleFilterConfig:
    return ParticleFilterConfig(num_particles=12, walk_fraction=0.4, fresh_fraction=0.1, zero_weight=0.0)


@dataclass(kw_only=True)
class TerrainCurriculumConfig:
    """Terrain configurations: per (reference robot, terrain kind) a particle filter and an SR."""

    particle_filter: ParticleFilterConfig = field(default_factory=_terrain_particle_filter_default)
    """The paper's terrain filter: 12 configurations, n_w 0.4, n_SR 0.1, gamma 0, N_traj 20 s."""
    sampling_range: SamplingRangeConfig = field(default_factory=SamplingRangeConfig)
    """SR rule of the fresh samples: SR_0 0.1, +-0.01, Tr_high 0.7, Tr_low 0.55."""


class TerrainCurriculum:
    """Terrain configurations per (reference robot, kind in flat/slope/stairs/hilly).

    Each pair has a ParticleFilterCurriculum over the table-parameter vector of the kind
    (models.terrain.factory.terrain_parameter_vector; bounds: the table's full ranges) whose fresh
    samples are drawn at the pair's current SR, and a SamplingRangeCurriculum. The initial particles
    are draws at SR_0.

    SR update, our reading of "based on the average tracking performance of all robot particles
    belonging to the same reference model": the configuration ids of a pair are used only by
    episodes of that reference model's robot particles, so each configuration's Tr_lin already pools
    all of them; the SR of the pair follows the mean Tr_lin over the pair's configurations that have
    linear-command data (each configuration counts once, as the paper's Tr_mean "over all
    configurations c_i"). The SR is updated first, so this update's fresh samples use the new SR.

    Hilly noise seeds are not a curriculum dimension: a configuration's seed is its id, so a
    particle keeps its hills while it lives and a copy or a walked particle (new id) gets new ones.
    """

    def __init__(self, robots, config: TerrainCurriculumConfig | None = None,
                 rng: np.random.Generator | None = None, layout: dict | None = None):
        self.config = TerrainCurriculumConfig() if config is None else config
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
        self.robots = tuple(robots)
        if not self.robots or len(set(self.robots)) != len(self.robots):
            raise ValueError(f"robots: expected distinct reference robot names, got {robots!r}")
        self.layout = {k: dict(v) for k, v in (layout or {}).items()}
        unknown = set(self.layout) - set(TERRAIN_KINDS)
        if unknown:
            raise ValueError(f"layout: keys must be terrain kinds {TERRAIN_KINDS}, got {sorted(unknown)}")
        self.filters: dict[tuple[str, str], ParticleFilterCurriculum] = {}
        self.ranges: dict[tuple[str, str], SamplingRangeCurriculum] = {}
        self.last_tr_lin_mean: dict[tuple[str, str], float] = {}
        pf_cfg = self.config.particle_filter
        for i, robot in enumerate(self.robots):
            for j, kind in enumerate(TERRAIN_KINDS):
                key = (robot, kind)
                sr = SamplingRangeCurriculum(self.config.sampling_range)
                self.ranges[key] = sr
                child = _split_rng(rng)
                lower, upper = terrain_parameter_bounds(kind)
                # The sampler reads the pair's SR when called, so fresh samples follow the curriculum.
                fresh = lambda g, kind=kind, sr=sr: draw_terrain_parameter_vector(kind, sr.sr, g)
                initial = np.array([fresh(child) for _ in range(pf_cfg.num_particles)])
                self.filters[key] = ParticleFilterCurriculum(
                    initial, lower, upper, fresh, pf_cfg, child,
                    id_base=TERRAIN_ID_BASE + (i * len(TERRAIN_KINDS) + j) * ID_BLOCK,
                    names=terrain_parameter_names(kind))
                self.last_tr_lin_mean[key] = math.nan

    def _key(self, robot: str, kind: str) -> tuple[str, str]:
        if robot not in self.robots:
            raise ValueError(f"robot: must be one of {self.robots}, got {robot!r}")
        if kind not in TERRAIN_KINDS:
            raise ValueError(f"terrain kind: must be one of {TERRAIN_KINDS}, got {kind!r}")
        return robot, kind

    def config_for(self, robot: str, kind: str, slot: int):
        """The terrain config in `slot` of (robot, kind), for terrain_from_config(kind, config)."""
        pf = self.filters[self._key(robot, kind)]
        return terrain_config_from_vector(kind, pf.particle(slot), seed=pf.particle_id(slot),
                                          **self.layout.get(kind, {}))

    def draw(self, robot: str, rng: np.random.Generator):
        """(kind, slot, config, config id): the kind lottery (flat 10 %, others 30 %), then a uniform slot."""
        kind = sample_terrain_kind(rng)
        pf = self.filters[self._key(robot, kind)]
        slot = pf.sample_slot(rng)
        return kind, slot, self.config_for(robot, kind, slot), pf.particle_id(slot)

    def update(self, scores: dict) -> dict:
        """SR then particle-filter update of every (robot, kind); summaries keyed 'robot/kind'."""
        out = {}
        for key, pf in self.filters.items():
            tr = [scores[int(i)][0] for i in pf.ids if int(i) in scores and math.isfinite(scores[int(i)][0])]
            mean = float(np.mean(tr)) if tr else math.nan
            self.last_tr_lin_mean[key] = mean
            sr = self.ranges[key].update(mean)
            out[f"{key[0]}/{key[1]}"] = {**pf.update(scores), "sr": sr, "tr_lin_mean": mean}
        return out

    def summary(self) -> dict:
        """Per 'robot/kind': SR, last mean Tr_lin, update count and the mean of every parameter."""
        out = {}
        for key, pf in self.filters.items():
            out[f"{key[0]}/{key[1]}"] = {
                "sr": self.ranges[key].sr, "tr_lin_mean": self.last_tr_lin_mean[key], "updates": pf.updates,
                "mean": dict(zip(pf.names, pf.particles.mean(axis=0).tolist())),
            }
        return out

    def state_dict(self) -> dict:
        return {
            "filters": {f"{r}/{k}": pf.state_dict() for (r, k), pf in self.filters.items()},
            "ranges": {f"{r}/{k}": s.state_dict() for (r, k), s in self.ranges.items()},
        }

    def load_state_dict(self, state: dict) -> None:
        keys = {f"{r}/{k}" for r, k in self.filters}
        if set(state["filters"]) != keys or set(state["ranges"]) != keys:
            raise ValueError(f"state: expected entries for {sorted(keys)}")
        for (r, k), pf in self.filters.items():
            pf.load_state_dict(state["filters"][f"{r}/{k}"])
            self.ranges[(r, k)].load_state_dict(state["ranges"][f"{r}/{k}"])


assert math.isclose(sum(KIND_PROBABILITIES.values()), 1.0)
