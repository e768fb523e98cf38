"""One particle filter of morphology factor vectors per reference robot."""

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from models.morphology import Morphology, MorphologyError
from models.reference_robots import reference_robot
from models.sampling import (
    MorphologySamplingConfig,
    draw_sampling_factors,
    identity_factors,
    morphology_from_factors,
    sampling_factor_bounds,
    sampling_factor_names,
)
from training.curriculum.particle_filter import (
    ID_BLOCK,
    ROBOT_ID_BASE,
    ParticleFilterConfig,
    ParticleFilterCurriculum,
    _draw_admitted,
    _split_rng,
)

# ---------------------------------------------------------------------------- robots


def _robot_particle_filter_default() -> ParticleFilterConfig:
    return ParticleFilterConfig(num_particles=30, walk_fraction=0.1, fresh_fraction=0.4, zero_weight=1.0)


@dataclass(kw_only=True)
class RobotCurriculumConfig:
    """Robot configurations: one particle filter of sampling-factor vectors per reference robot."""

    particle_filter: ParticleFilterConfig = field(default_factory=_robot_particle_filter_default)
    """The paper's robot filter: 30 particles, n_w 0.1, n_SR 0.4, gamma 1, N_traj 20 s."""
    sampling: MorphologySamplingConfig = field(default_factory=MorphologySamplingConfig)
    """Ranges of the factors; fresh samples are drawn at SR = 1 (the paper fixes SR = 1 for robots)."""
    reference_in_first_slot: bool = True
    """Slot 0 starts as the reference robot itself (factors 1, COM shift 0), so the real platform is
    trained on from the first iteration; the other slots start as fresh (admitted) draws."""



def _reference(name: str) -> Morphology:
    try:
        return reference_robot(name)
    except KeyError as e:
        raise ValueError(f"robots: {e.args[0]}") from None


class RobotCurriculum:
    """Per reference robot a ParticleFilterCurriculum over morphology factor vectors.

    ``admit(morphology) -> bool`` (optional; the 2 s stand test of diagrams.admission) screens every
    new configuration - initial draws, walks and fresh samples. A rejected candidate is redrawn up to
    ``max_admission_tries`` times; rejections are counted in the update summaries and ``summary()``.
    An initial slot whose draws are all rejected falls back to the reference robot.
    """

    def __init__(self, robots, config: RobotCurriculumConfig | None = None,
                 rng: np.random.Generator | None = None,
                 admit: Callable[[Morphology], bool] | None = None):
        self.config = RobotCurriculumConfig() if config is None else config
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
        self.robots = tuple(robots)
        if not self.robots or len(set(self.robots)) != len(self.robots):
            raise ValueError(f"robots: expected distinct reference robot names, got {robots!r}")
        self._references = {r: _reference(r) for r in self.robots}
        self._user_admit = admit
        self.rejected = {r: 0 for r in self.robots}
        self._cache: dict[int, Morphology] = {}
        pf_cfg = self.config.particle_filter
        sampling = self.config.sampling
        lower, upper = sampling_factor_bounds(sampling, 1.0)
        self.filters: dict[str, ParticleFilterCurriculum] = {}
        for k, robot in enumerate(self.robots):
            child = _split_rng(rng)
            admit_vec = None if admit is None else self._vector_admission(robot)
            draw = lambda g: draw_sampling_factors(g, sampling, 1.0)
            initial = []
            for slot in range(pf_cfg.num_particles):
                if slot == 0 and self.config.reference_in_first_slot:
                    initial.append(identity_factors(sampling))
                    continue
                x, r = _draw_admitted(lambda draw=draw, child=child: draw(child), admit_vec,
                                      pf_cfg.max_admission_tries)
                self.rejected[robot] += r
                initial.append(identity_factors(sampling) if x is None else x)
            self.filters[robot] = ParticleFilterCurriculum(
                np.array(initial), lower, upper, draw, pf_cfg, child, admit=admit_vec,
                id_base=ROBOT_ID_BASE + k * ID_BLOCK, names=sampling_factor_names(sampling))

    def _vector_admission(self, robot: str) -> Callable[[np.ndarray], bool]:
        def admit(factors: np.ndarray) -> bool:
            try:
                m = morphology_from_factors(self._references[robot], factors, name=f"{robot}_candidate")
            except MorphologyError:
                return False  # a factor combination the Morphology validation rejects cannot stand either
            return bool(self._user_admit(m))
        return admit

    def _filter(self, robot: str) -> ParticleFilterCurriculum:
        if robot not in self.filters:
            raise ValueError(f"robot: must be one of {self.robots}, got {robot!r}")
        return self.filters[robot]

    def morphology(self, robot: str, slot: int) -> Morphology:
        """The Morphology in `slot` of `robot`'s filter, named ``{reference}_c{config id}``."""
        pf = self._filter(robot)
        cid = pf.particle_id(slot)
        if cid not in self._cache:
            ref = self._references[robot]
            self._cache[cid] = morphology_from_factors(ref, pf.particle(slot), name=f"{ref.name}_c{cid}")
        return self._cache[cid]

    def draw(self, robot: str, rng: np.random.Generator) -> tuple[int, int, Morphology]:
        """(slot, config id, Morphology) of a uniformly drawn slot of `robot` (for an episode reset)."""
        slot = self._filter(robot).sample_slot(rng)
        return slot, self.filters[robot].particle_id(slot), self.morphology(robot, slot)

    def update(self, scores: dict) -> dict:
        """Update every robot's filter with `scores` (id -> (Tr_lin, Tr_zero)); summaries per robot."""
        out = {}
        for robot, pf in self.filters.items():
            out[robot] = pf.update(scores)
            self.rejected[robot] += out[robot]["rejected"]
        live = {int(i) for pf in self.filters.values() for i in pf.ids}
        self._cache = {i: m for i, m in self._cache.items() if i in live}
        return out

    def summary(self) -> dict:
        """Per robot: ids, the mean and spread of every factor, rejections so far."""
        out = {}
        names = sampling_factor_names(self.config.sampling)
        for robot, pf in self.filters.items():
            x = pf.particles
            out[robot] = {
                "updates": pf.updates, "rejected": self.rejected[robot], "ids": pf.ids.tolist(),
                "mean": dict(zip(names, x.mean(axis=0).tolist())),
                "std": dict(zip(names, x.std(axis=0).tolist())),
            }
        return out

    def state_dict(self) -> dict:
        return {"filters": {r: pf.state_dict() for r, pf in self.filters.items()}, "rejected": dict(self.rejected)}

    def load_state_dict(self, state: dict) -> None:
        if set(state["filters"]) != set(self.robots):
            raise ValueError(f"state filters: expected robots {sorted(self.robots)}, got {sorted(state['filters'])}")
        for r, pf in self.filters.items():
            pf.load_state_dict(state["filters"][r])
        self.rejected = {r: int(state["rejected"].get(r, 0)) for r in self.robots}
        self._cache.clear()
