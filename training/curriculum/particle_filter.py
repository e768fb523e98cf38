"""The SIR particle filter over real parameter vectors (weights from band indicators, systematic resampling, nearest-neighbour walks, fresh samples) and the configuration-id blocks."""

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

ID_BLOCK = 10**9
"""Ids per particle filter (far more than a run creates: 30 new ids per 20 s update)."""
ROBOT_ID_BASE = 0
TERRAIN_ID_BASE = 10**12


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
    falls_forfeit_episode: bool = True
    """Score the rest of an episode that ended early (a fall, a self-collision) as command time not
    tracked (TrackingScores.add's ``forfeit``). The paper's Tr counts only the time a command was
    active and is silent on falls; read literally, a configuration the policy falls on within
    0.2 s of every spawn lands inside the band and one it stands on for 20 s above it, so the
    filter breeds the former (seen in training: every particle of a robot collapsing the same
    leg within 0.3 s). False is the literal reading."""
    skip_slow_commands: bool = False
    """Leave the time under linear commands no faster than nu_lin's threshold (0.375 m/s for the paper's
    ranges; tracking.slow_linear_commands) out of Tr_lin, except the step of a fall. There nu_lin is 1
    only for a robot that outruns its command, so that time caps every controller's Tr_lin: at 80 % of
    the ranges a perfect tracker scores at most 0.77 (0.85 at the full ranges), and a filter's band and
    the terrain SR's Tr_high 0.7 then measure the command mix more than the world. Ours; False is the
    paper's reading."""
    nearest_when_none_in_band: bool = False
    """When particles have scores but none has one inside the band (every weight 0), weight each by how
    near the band its scores lie, ``w_i = 1/2 (c_lin + gamma c_zero)``, ``c = 1 - d / max_j d_j`` with d a
    score's distance to the band (the farthest gets 0), instead of keeping every particle as the
    paper's rule does (uniform weights). Seen in training: A1's and Aliengo's 12 stair configurations
    all scoring Tr_lin 0.0-0.16 on 3-13 cm steps, held there update after update because the fresh
    draws at the pair's SR are as steep; this resamples toward the gentlest of them (or, when all
    score above the band, the hardest). Ours; False is the paper's reading."""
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
        if not isinstance(self.falls_forfeit_episode, (bool, np.bool_)):
            raise ValueError(f"falls_forfeit_episode: must be a bool, got {self.falls_forfeit_episode!r}")
        if not isinstance(self.skip_slow_commands, (bool, np.bool_)):
            raise ValueError(f"skip_slow_commands: must be a bool, got {self.skip_slow_commands!r}")
        if not isinstance(self.nearest_when_none_in_band, (bool, np.bool_)):
            raise ValueError(f"nearest_when_none_in_band: must be a bool, got {self.nearest_when_none_in_band!r}")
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
      outcome of systematic resampling under uniform weights; with ``nearest_when_none_in_band``
      scored particles that all miss the band are weighted by their nearness to it instead.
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
        stats["nearest"] = 0
        if self.config.nearest_when_none_in_band and stats["scored"] and not np.any(w > 0):
            w = self._nearness(tr, lo, hi)
            stats["nearest"] = int(np.any(w > 0))
        return w, stats

    def _nearness(self, tr: np.ndarray, lo: float, hi: float) -> np.ndarray:
        """nearest_when_none_in_band's weights: per term c = 1 - d / max_j d_j over the particles with
        data (d: distance of the score to [lo, hi]); particles without data take the mean, as above."""
        c = np.zeros_like(tr)
        for k in range(2):
            have = np.isfinite(tr[:, k])
            if not have.any():
                continue
            d = np.maximum(lo - tr[have, k], 0.0) + np.maximum(tr[have, k] - hi, 0.0)
            c[have, k] = 1.0 - d / d.max() if d.max() > 0 else 0.0
            c[~have, k] = float(np.mean(c[have, k]))
        return 0.5 * (c[:, 0] + self.config.zero_weight * c[:, 1])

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



def _split_rng(rng: np.random.Generator) -> np.random.Generator:
    """An independent child generator (each filter checkpoints its own stream)."""
    return np.random.default_rng(int(rng.integers(0, 2**63 - 1)))
