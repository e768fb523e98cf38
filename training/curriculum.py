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

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from models.morphology import Morphology, MorphologyError
from models.reference_robots import reference_robot
from models.sampling import (
    SAMPLING_FACTOR_NAMES,
    MorphologySamplingConfig,
    draw_sampling_factors,
    identity_factors,
    morphology_from_factors,
    sampling_factor_bounds,
)
from models.terrain.factory import (
    KIND_PROBABILITIES,
    TERRAIN_KINDS,
    draw_terrain_parameter_vector,
    sample_terrain_kind,
    terrain_config_from_vector,
    terrain_parameter_bounds,
    terrain_parameter_names,
)
from systems.reward_terms import ZERO_COMMAND_THRESHOLD

TRACKING_FRACTION = 0.3
"""nu_lin = 1 when the velocity along the command exceeds this fraction of ||[v_x^max, v_y^max]||."""
ZERO_SPEED_LIMIT = 0.2
"""nu_zero = 1 when ||(v_x, v_y, omega_z)|| is below this during a zero command."""

ID_BLOCK = 10**9
"""Ids per particle filter (far more than a run creates: 30 new ids per 20 s update)."""
ROBOT_ID_BASE = 0
TERRAIN_ID_BASE = 10**12


# ---------------------------------------------------------------------------- indicators


def tracking_indicators(command, base_lin_vel, base_ang_vel_z, max_lin=(1.0, 0.75), absolute: bool = False
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-step tracking indicators of N envs: (is_zero_command, nu_lin, nu_zero), each (N,).

    - ``is_zero_command``: ||(v_x, v_y, omega_z)^des|| < ZERO_COMMAND_THRESHOLD (the reward's test).
    - ``nu_lin``: under a linear command (||c_xy|| >= the threshold) 1.0 if the projection of the
      base velocity onto the command direction, ``v_xy . c_xy / ||c_xy||``, exceeds
      0.3 ||max_lin|| (0.375 m/s for the paper's 1.0, 0.75), else 0.0. The paper's wording
      ("projection of the commanded onto the current base linear velocity") would be
      ``c . v / ||v||``, which is undefined for a robot at rest and equals ||c|| for a robot
      creeping in the right direction; projecting the velocity onto the command measures how
      much of the commanded motion happens, which is what tracking means. The paper's |.| would
      also count walking against the command; we compare the signed projection unless
      ``absolute`` is True (the literal reading).
      **NaN** where there is no linear command: zero commands, and yaw-only commands
      (c_xy = 0, omega_z != 0), whose linear tracking is undefined - those count for neither
      score (TrackingScores skips NaN).
    - ``nu_zero``: under a zero command 1.0 if ||(v_x, v_y, omega_z)|| < 0.2, else 0.0; **NaN**
      under any other command.

    base_lin_vel is (N, 2) or (N, 3) in the base frame (only x, y are used); base_ang_vel_z (N,).
    """
    c = np.asarray(command, dtype=float)
    if c.ndim != 2 or c.shape[1] != 3:
        raise ValueError(f"command: expected shape (N, 3), got {c.shape}")
    n = c.shape[0]
    v = np.asarray(base_lin_vel, dtype=float)
    if v.ndim != 2 or v.shape[0] != n or v.shape[1] not in (2, 3):
        raise ValueError(f"base_lin_vel: expected shape ({n}, 2) or ({n}, 3), got {v.shape}")
    wz = np.asarray(base_ang_vel_z, dtype=float).reshape(-1)
    if wz.shape != (n,):
        raise ValueError(f"base_ang_vel_z: expected shape ({n},), got {np.shape(base_ang_vel_z)}")
    m = np.asarray(max_lin, dtype=float)
    if m.shape != (2,) or not np.all(np.isfinite(m)) or not np.all(m > 0):
        raise ValueError(f"max_lin: expected two finite numbers in (0, inf), got {max_lin!r}")

    is_zero = np.linalg.norm(c, axis=1) < ZERO_COMMAND_THRESHOLD
    c_xy = c[:, :2]
    c_norm = np.linalg.norm(c_xy, axis=1)
    linear = c_norm >= ZERO_COMMAND_THRESHOLD
    # The guard only avoids 0/0 where the result is masked out anyway.
    along = np.sum(v[:, :2] * c_xy, axis=1) / np.where(linear, c_norm, 1.0)
    if absolute:
        along = np.abs(along)
    nu_lin = np.where(linear, (along > TRACKING_FRACTION * np.linalg.norm(m)).astype(float), np.nan)
    speed = np.sqrt(np.sum(np.square(v[:, :2]), axis=1) + np.square(wz))
    nu_zero = np.where(is_zero, (speed < ZERO_SPEED_LIMIT).astype(float), np.nan)
    return is_zero, nu_lin, nu_zero


class TrackingScores:
    """Seconds under linear / zero commands and seconds tracked, accumulated per configuration id.

    Tr_lin = seconds with nu_lin = 1 / seconds under a linear command; Tr_zero likewise for zero
    commands (the paper's Tr_i^cmd = sum_t nu(t) / T_i^tot, with time weights dt).
    """

    # Column layout of the per-id totals.
    _LIN_T, _LIN_OK, _ZERO_T, _ZERO_OK = range(4)

    def __init__(self):
        self._totals: dict[int, np.ndarray] = {}

    def add(self, config_ids, is_zero, nu_lin, nu_zero, dt: float) -> None:
        """Add one step of N envs (dt seconds each).

        NaN indicators add no time: tracking_indicators' "no such command", or a step the caller voids.
        """
        ids = np.asarray(config_ids)
        if ids.ndim != 1 or not (np.issubdtype(ids.dtype, np.integer) or ids.size == 0):
            raise ValueError(f"config_ids: expected a 1-D integer array, got dtype {ids.dtype} shape {ids.shape}")
        n = ids.shape[0]
        zero = np.asarray(is_zero, dtype=bool)
        lin = np.asarray(nu_lin, dtype=float)
        nz = np.asarray(nu_zero, dtype=float)
        for name, a in (("is_zero", zero), ("nu_lin", lin), ("nu_zero", nz)):
            if a.shape != (n,):
                raise ValueError(f"{name}: expected shape ({n},), got {a.shape}")
        if isinstance(dt, bool) or not (np.isscalar(dt) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: must be a finite number in (0, inf), got {dt!r}")
        # A step under a zero command never counts as linear time, even if the caller filled nu_lin.
        # NaN marks a step that says nothing about tracking (another command kind, or a step the
        # caller voids, e.g. a failed simulation): it adds no time to either score.
        lin_mask = np.isfinite(lin) & ~zero
        zero_mask = np.isfinite(nz) & zero
        for name, a, mask in (("nu_lin", lin, lin_mask), ("nu_zero", nz, zero_mask)):
            if np.any((a[mask] < 0) | (a[mask] > 1)):
                raise ValueError(f"{name}: indicator values must be in [0, 1]")
        contrib = np.zeros((n, 4))
        contrib[:, self._LIN_T] = lin_mask * dt
        contrib[:, self._LIN_OK] = np.where(lin_mask, lin, 0.0) * dt
        contrib[:, self._ZERO_T] = zero_mask * dt
        contrib[:, self._ZERO_OK] = np.where(zero_mask, nz, 0.0) * dt
        unique, inverse = np.unique(ids, return_inverse=True)
        sums = np.zeros((unique.size, 4))
        np.add.at(sums, inverse, contrib)
        for i, row in zip(unique.tolist(), sums):
            if i in self._totals:
                self._totals[i] += row
            else:
                self._totals[i] = row.copy()

    def scores(self) -> dict[int, tuple[float, float]]:
        """id -> (Tr_lin, Tr_zero); NaN where no time of that command was accumulated."""
        out = {}
        for i, t in self._totals.items():
            tr_lin = t[self._LIN_OK] / t[self._LIN_T] if t[self._LIN_T] > 0 else math.nan
            tr_zero = t[self._ZERO_OK] / t[self._ZERO_T] if t[self._ZERO_T] > 0 else math.nan
            out[i] = (float(tr_lin), float(tr_zero))
        return out

    def seconds(self) -> dict[int, float]:
        """id -> seconds accumulated under linear and zero commands together."""
        return {i: float(t[self._LIN_T] + t[self._ZERO_T]) for i, t in self._totals.items()}

    def totals(self, config_id: int) -> tuple[float, float, float, float]:
        """(linear seconds, linear seconds tracked, zero seconds, zero seconds tracked) of one id."""
        t = self._totals.get(int(config_id), np.zeros(4))
        return tuple(float(x) for x in t)

    def reset(self, ids=None) -> None:
        """Forget everything, or only the given ids."""
        if ids is None:
            self._totals.clear()
        else:
            for i in np.asarray(ids).reshape(-1).tolist():
                self._totals.pop(int(i), None)

    def state_dict(self) -> dict:
        ids = sorted(self._totals)
        return {"ids": ids, "totals": [self._totals[i].tolist() for i in ids]}

    def load_state_dict(self, state: dict) -> None:
        ids, totals = state["ids"], state["totals"]
        if len(ids) != len(totals) or any(len(t) != 4 for t in totals):
            raise ValueError("state: 'ids' and 'totals' must pair up, 4 numbers per id")
        self._totals = {int(i): np.asarray(t, dtype=float) for i, t in zip(ids, totals)}


# ---------------------------------------------------------------------------- particle filter


def _check_number(name: str, value, lo: float, hi: float, lo_open: bool = False) -> None:
    ok = not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)
    ok = ok and (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        interval = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"
        raise ValueError(f"{name}: must be a finite number in {interval}, got {value!r}")


def _check_int(name: str, value, lo: int, hi: int) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise ValueError(f"{name}: must be an integer in [{lo}, {hi}], got {value!r}")


@dataclass(kw_only=True)
class ParticleFilterConfig:
    """SIR particle filter over configuration parameters (defaults: the paper's robot filter)."""

    num_particles: int = 30
    """Particles (configurations) per filter: 30 per reference robot, 12 per terrain kind and robot."""
    walk_fraction: float = 0.1
    """n_w: fraction of particles replaced by nearest-neighbour walks after resampling (rounded half up)."""
    fresh_fraction: float = 0.4
    """n_SR: fraction of particles replaced by fresh samples after resampling (rounded half up)."""
    band: list[float] = field(default_factory=lambda: [0.45, 0.95])
    """[low, high]: a tracking score inside it (inclusive) makes a particle worth keeping."""
    zero_weight: float = 1.0
    """gamma: weight of the zero-command band indicator (1 for robots, 0 for terrains), in [0, 1]."""
    update_period_s: float = 20.0
    """N_traj: seconds of rollouts between updates (scheduling is the caller's, see module docstring)."""
    walk_reach: float = 1.5
    """A walk moves x to x + u (x_nn - x), u ~ U(0, walk_reach), in bound-normalised space: 1 lands on
    the nearest neighbour, above 1 goes past it."""
    walk_jitter: float = 0.05
    """Std of a Gaussian step (fraction of each range) when no distinct neighbour exists (all copies)."""
    max_admission_tries: int = 10
    """Walk or fresh candidates tried per slot when an admission test rejects them; after that the
    slot keeps its resampled particle."""

    def __post_init__(self):
        _check_int("num_particles", self.num_particles, 1, 100000)
        _check_number("walk_fraction", self.walk_fraction, 0.0, 1.0)
        _check_number("fresh_fraction", self.fresh_fraction, 0.0, 1.0)
        if self.walk_fraction + self.fresh_fraction > 1.0 + 1e-12:
            raise ValueError(f"walk_fraction + fresh_fraction: must be in [0, 1], got "
                             f"{self.walk_fraction + self.fresh_fraction!r}")
        band = list(self.band)
        if len(band) != 2:
            raise ValueError(f"band: expected [low, high] with 0 <= low < high <= 1, got {self.band!r}")
        _check_number("band[0]", band[0], 0.0, 1.0)
        _check_number("band[1]", band[1], 0.0, 1.0)
        if not band[0] < band[1]:
            raise ValueError(f"band: expected [low, high] with 0 <= low < high <= 1, got {self.band!r}")
        self.band = [float(b) for b in band]
        _check_number("zero_weight", self.zero_weight, 0.0, 1.0)
        _check_number("update_period_s", self.update_period_s, 0.0, math.inf, lo_open=True)
        _check_number("walk_reach", self.walk_reach, 0.0, 10.0, lo_open=True)
        _check_number("walk_jitter", self.walk_jitter, 0.0, 1.0, lo_open=True)
        _check_int("max_admission_tries", self.max_admission_tries, 1, 10000)

    def count(self, fraction: float) -> int:
        """round(fraction * num_particles), half up (Python's round would send 2.5 to 2)."""
        return math.floor(fraction * self.num_particles + 0.5)


def _draw_admitted(draw: Callable[[], np.ndarray], admit: Callable[[np.ndarray], bool] | None, tries: int
                   ) -> tuple[np.ndarray | None, int]:
    """First candidate from `draw` that `admit` accepts within `tries`, and the rejection count."""
    rejected = 0
    for _ in range(tries):
        x = draw()
        if admit is None or admit(x):
            return x, rejected
        rejected += 1
    return None, rejected


class ParticleFilterCurriculum:
    """Sequential importance resampling over configuration vectors (paper eq. w_k_i_particleUp).

    Each update: weight, resample, walk, refresh.

    - **Weights**: ``w_i = 1/2 (1[Tr_lin in band] + gamma 1[Tr_zero in band])``, the paper's
      equation read as band indicators (a configuration is worth training on when the policy
      tracks it neither perfectly nor hopelessly). A term without data for a particle (NaN score,
      or the id missing from the scores) takes the mean of that indicator over the particles that
      have data, so an untested particle keeps, on average, its share (one copy); if no particle
      has data for a term, the term is dropped (0 for all).
    - **Resampling**: systematic (low variance). Each particle that draws at least one copy keeps
      its own slot (and id); extra copies fill the slots of particles that drew none. If all
      weights are zero nothing is preferred and every particle keeps its slot, which is the exact
      outcome of systematic resampling under uniform weights.
    - **Walks** (``round(n_w P)`` distinct random slots): the particle moves by u (x_nn - x),
      u ~ U(0, walk_reach), toward and possibly past its nearest *distinct* neighbour (copies at
      distance 0 are skipped) in the space normalised by the bounds, then is clipped to the bounds.
      With no distinct neighbour a Gaussian step of std walk_jitter (normalised) is taken.
    - **Fresh samples** (``round(n_SR P)`` other random slots): ``sample_fresh(rng)``.
    - Walk and fresh candidates must pass ``admit`` (when given) within max_admission_tries,
      otherwise the slot keeps its resampled particle; rejections are counted.
    - Every slot whose particle changed gets a new id (``id_base + next_id``).

    All randomness of updates comes from the generator passed at construction (saved in
    state_dict); ``sample_slot`` uses the generator it is given.
    """

    def __init__(self, initial_particles, lower, upper, sample_fresh: Callable[[np.random.Generator], np.ndarray],
                 config: ParticleFilterConfig | None = None, rng: np.random.Generator | None = None, *,
                 admit: Callable[[np.ndarray], bool] | None = None, id_base: int = 0, names=None):
        self.config = ParticleFilterConfig() if config is None else config
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
        x = np.array(initial_particles, dtype=float)
        p = self.config.num_particles
        if x.ndim != 2 or x.shape[0] != p or x.shape[1] < 1:
            raise ValueError(f"initial_particles: expected shape ({p}, d) for num_particles = {p}, got {x.shape}")
        d = x.shape[1]
        self._lower = np.array(lower, dtype=float).reshape(-1)
        self._upper = np.array(upper, dtype=float).reshape(-1)
        for name, b in (("lower", self._lower), ("upper", self._upper)):
            if b.shape != (d,) or not np.all(np.isfinite(b)):
                raise ValueError(f"{name}: expected {d} finite numbers, got {b!r}")
        if np.any(self._lower > self._upper):
            raise ValueError("lower, upper: every lower bound must be <= its upper bound")
        if not np.all(np.isfinite(x)):
            raise ValueError("initial_particles: every entry must be finite")
        self._check_in_bounds("initial_particles", x)
        # Dimensions of zero width are fixed; a unit span keeps their normalised coordinate at 0.
        span = self._upper - self._lower
        self._span = np.where(span > 0, span, 1.0)
        self._particles = x
        self._sample_fresh = sample_fresh
        self._admit = admit
        self._rng = rng
        _check_int("id_base", id_base, 0, 2**62)
        self._id_base = int(id_base)
        self._ids = self._id_base + np.arange(p, dtype=np.int64)
        self._next_id = p
        self.names = tuple(names) if names is not None else tuple(f"x{i}" for i in range(d))
        if len(self.names) != d:
            raise ValueError(f"names: expected {d} names, got {len(self.names)}")
        self.updates = 0

    # -- access ------------------------------------------------------------------
    @property
    def num_particles(self) -> int:
        return self._particles.shape[0]

    @property
    def dim(self) -> int:
        return self._particles.shape[1]

    @property
    def particles(self) -> np.ndarray:
        return self._particles.copy()

    @property
    def ids(self) -> np.ndarray:
        return self._ids.copy()

    @property
    def lower(self) -> np.ndarray:
        return self._lower.copy()

    @property
    def upper(self) -> np.ndarray:
        return self._upper.copy()

    def particle(self, slot: int) -> np.ndarray:
        return self._particles[self._check_slot(slot)].copy()

    def particle_id(self, slot: int) -> int:
        return int(self._ids[self._check_slot(slot)])

    def sample_slot(self, rng: np.random.Generator) -> int:
        """A uniformly drawn slot (for an episode reset)."""
        return int(rng.integers(self.num_particles))

    def _check_slot(self, slot) -> int:
        _check_int("slot", slot, 0, self.num_particles - 1)
        return int(slot)

    def _check_in_bounds(self, name: str, x: np.ndarray) -> None:
        tol = 1e-9 * np.maximum(1.0, np.abs(self._upper - self._lower))
        if np.any(x < self._lower - tol) or np.any(x > self._upper + tol):
            raise ValueError(f"{name}: every particle must lie within [lower, upper]")

    # -- update ------------------------------------------------------------------
    def weights(self, scores: dict) -> tuple[np.ndarray, dict]:
        """The importance weights for `scores` (id -> (Tr_lin, Tr_zero)) and score statistics."""
        lo, hi = self.config.band
        tr = np.array([scores.get(int(i), (math.nan, math.nan)) for i in self._ids], dtype=float).reshape(-1, 2)
        ind = np.where(np.isfinite(tr), ((tr >= lo) & (tr <= hi)).astype(float), np.nan)
        stats = {}
        for k, name in enumerate(("lin", "zero")):
            have = np.isfinite(ind[:, k])
            neutral = float(np.mean(ind[have, k])) if have.any() else 0.0
            stats[f"{name}_scored"] = int(have.sum())
            stats[f"{name}_in_band"] = neutral if have.any() else math.nan
            stats[f"mean_tr_{name}"] = float(np.mean(tr[have, k])) if have.any() else math.nan
            ind[~have, k] = neutral
        w = 0.5 * (ind[:, 0] + self.config.zero_weight * ind[:, 1])
        stats["scored"] = int(np.sum(np.any(np.isfinite(tr), axis=1)))
        return w, stats

    def _systematic_sources(self, w: np.ndarray) -> np.ndarray:
        """Source particle of every slot after systematic resampling (survivors keep their slot)."""
        p = w.size
        if not np.any(w > 0):
            return np.arange(p)
        cum = np.cumsum(w) / np.sum(w)
        # From the last positive weight on the sum is 1; pinning it exactly keeps rounding from
        # ever selecting a trailing zero-weight particle (side="right" skips zero-width intervals).
        cum[np.flatnonzero(w > 0)[-1]:] = 1.0
        positions = (self._rng.uniform() + np.arange(p)) / p
        counts = np.bincount(np.searchsorted(cum, positions, side="right"), minlength=p)
        sources = np.arange(p)
        extra = [i for i in range(p) for _ in range(max(counts[i] - 1, 0))]
        vacant = np.flatnonzero(counts == 0)
        sources[vacant] = extra
        return sources

    def _walk(self, x: np.ndarray, others: np.ndarray) -> np.ndarray:
        z = (x - self._lower) / self._span
        zo = (others - self._lower) / self._span
        dist = np.linalg.norm(zo - z, axis=1)
        distinct = dist > 1e-12
        if distinct.any():
            nn = zo[np.flatnonzero(distinct)[np.argmin(dist[distinct])]]
            z_new = z + self._rng.uniform(0.0, self.config.walk_reach) * (nn - z)
        else:
            z_new = z + self._rng.normal(0.0, self.config.walk_jitter, z.size)
        return self._lower + np.clip(z_new, 0.0, 1.0) * (self._upper - self._lower)

    def _fresh(self) -> np.ndarray:
        x = np.asarray(self._sample_fresh(self._rng), dtype=float).reshape(-1)
        if x.shape != (self.dim,) or not np.all(np.isfinite(x)):
            raise ValueError(f"sample_fresh: must return {self.dim} finite numbers, got {x!r}")
        self._check_in_bounds("sample_fresh", x[None])
        return np.clip(x, self._lower, self._upper)

    def update(self, scores: dict) -> dict:
        """Weight, resample, walk and refresh; returns a summary of what happened."""
        cfg = self.config
        p = self.num_particles
        w, stats = self.weights(scores)
        sources = self._systematic_sources(w)
        new = self._particles[sources].copy()
        changed = sources != np.arange(p)
        resampled = int(changed.sum())

        n_walk = cfg.count(cfg.walk_fraction)
        n_fresh = min(cfg.count(cfg.fresh_fraction), p - n_walk)
        order = self._rng.permutation(p)
        walk_slots, fresh_slots = order[:n_walk], order[n_walk:n_walk + n_fresh]
        # Walks look at the resampled set (not at each other's results), so their order does not matter.
        base = new.copy()
        walked = fresh = rejected = 0
        for s in walk_slots:
            others = np.delete(base, s, axis=0)
            x, r = _draw_admitted(lambda s=s, others=others: self._walk(base[s], others), self._admit,
                                  cfg.max_admission_tries)
            rejected += r
            if x is not None:
                new[s], changed[s] = x, True
                walked += 1
        for s in fresh_slots:
            x, r = _draw_admitted(self._fresh, self._admit, cfg.max_admission_tries)
            rejected += r
            if x is not None:
                new[s], changed[s] = x, True
                fresh += 1

        for s in np.flatnonzero(changed):
            if self._next_id >= ID_BLOCK:
                raise RuntimeError(f"particle filter ids: block of {ID_BLOCK} ids starting at {self._id_base} used up")
            self._ids[s] = self._id_base + self._next_id
            self._next_id += 1
        self._particles = new
        self.updates += 1
        return {
            "particles": p, **stats, "mean_weight": float(np.mean(w)),
            "resampled": resampled, "walked": walked, "fresh": fresh, "rejected": rejected,
            "changed": int(changed.sum()),
        }

    # -- checkpointing -------------------------------------------------------------
    def state_dict(self) -> dict:
        """Plain Python (JSON-able): particles, ids, next id, update count and the RNG state."""
        return {
            "particles": self._particles.tolist(), "ids": self._ids.tolist(), "next_id": self._next_id,
            "id_base": self._id_base, "updates": self.updates, "rng": copy.deepcopy(self._rng.bit_generator.state),
        }

    def load_state_dict(self, state: dict) -> None:
        x = np.asarray(state["particles"], dtype=float)
        if x.shape != self._particles.shape:
            raise ValueError(f"state particles: expected shape {self._particles.shape}, got {x.shape}")
        self._check_in_bounds("state particles", x)
        ids = np.asarray(state["ids"], dtype=np.int64)
        if ids.shape != (self.num_particles,):
            raise ValueError(f"state ids: expected {self.num_particles} ids, got {ids.shape}")
        rng_state = state["rng"]
        if rng_state.get("bit_generator") != type(self._rng.bit_generator).__name__:
            raise ValueError(f"state rng: saved for {rng_state.get('bit_generator')!r}, this filter uses "
                             f"{type(self._rng.bit_generator).__name__}")
        self._particles = x
        self._ids = ids
        self._next_id = int(state["next_id"])
        self._id_base = int(state["id_base"])
        self.updates = int(state["updates"])
        self._rng.bit_generator.state = copy.deepcopy(rng_state)


# ---------------------------------------------------------------------------- sampling range


@dataclass(kw_only=True)
class SamplingRangeConfig:
    """Performance-based sampling range (paper eq. "sr"; defaults: the paper's terrain values)."""

    initial: float = 0.1
    """SR_0."""
    step: float = 0.01
    """Change of SR per update."""
    minimum: float = 0.1
    """Lowest SR, in (0, 1]."""
    maximum: float = 1.0
    """Highest SR, in (0, 1]."""
    high: float = 0.7
    """Tr_high^lin: SR grows when the mean Tr_lin is above it."""
    low: float = 0.55
    """Tr_low^lin: SR shrinks when the mean Tr_lin is below it."""

    def __post_init__(self):
        _check_number("minimum", self.minimum, 0.0, 1.0, lo_open=True)
        _check_number("maximum", self.maximum, self.minimum, 1.0)
        _check_number("initial", self.initial, self.minimum, self.maximum)
        _check_number("step", self.step, 0.0, 1.0)
        _check_number("high", self.high, 0.0, 1.0)
        _check_number("low", self.low, 0.0, self.high)


class SamplingRangeCurriculum:
    """SR_{t+1} = SR_t + step if Tr_mean > high, - step if Tr_mean < low, else SR_t; clipped."""

    def __init__(self, config: SamplingRangeConfig | None = None):
        self.config = SamplingRangeConfig() if config is None else config
        self._sr = float(self.config.initial)

    @property
    def sr(self) -> float:
        return self._sr

    def update(self, tr_lin_mean: float) -> float:
        """The new SR; a NaN mean (no data) leaves it unchanged."""
        c = self.config
        if tr_lin_mean is None or not math.isfinite(tr_lin_mean):
            return self._sr
        if tr_lin_mean > c.high:
            sr = self._sr + c.step
        elif tr_lin_mean < c.low:
            sr = self._sr - c.step
        else:
            return self._sr
        # Rounding keeps repeated +-0.01 steps on the decimal grid (0.1 + 0.01 is 0.11000000000000001).
        self._sr = round(min(max(sr, c.minimum), c.maximum), 10)
        return self._sr

    def state_dict(self) -> dict:
        return {"sr": self._sr}

    def load_state_dict(self, state: dict) -> None:
        sr = float(state["sr"])
        _check_number("state sr", sr, self.config.minimum, self.config.maximum)
        self._sr = sr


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


def _split_rng(rng: np.random.Generator) -> np.random.Generator:
    """An independent child generator (each filter checkpoints its own stream)."""
    return np.random.default_rng(int(rng.integers(0, 2**63 - 1)))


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
                    initial.append(identity_factors())
                    continue
                x, r = _draw_admitted(lambda draw=draw, child=child: draw(child), admit_vec,
                                      pf_cfg.max_admission_tries)
                self.rejected[robot] += r
                initial.append(identity_factors() if x is None else x)
            self.filters[robot] = ParticleFilterCurriculum(
                np.array(initial), lower, upper, draw, pf_cfg, child, admit=admit_vec,
                id_base=ROBOT_ID_BASE + k * ID_BLOCK, names=SAMPLING_FACTOR_NAMES)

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
        for robot, pf in self.filters.items():
            x = pf.particles
            out[robot] = {
                "updates": pf.updates, "rejected": self.rejected[robot], "ids": pf.ids.tolist(),
                "mean": dict(zip(SAMPLING_FACTOR_NAMES, x.mean(axis=0).tolist())),
                "std": dict(zip(SAMPLING_FACTOR_NAMES, x.std(axis=0).tolist())),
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
