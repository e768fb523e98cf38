"""The robot-centric heightmap sensor: exact scans H and noisy, delayed, held scans Hn.

Heights are read from the terrain's own height function (not ray casts), so
scans are exact and cost microseconds.
"""


import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from models.terrain.base import Terrain

ROBOT_STATE_SIZE = 37

# Layout of the episode/timing state vector (discrete state group EPISODE).
SEED, SCAN_COUNTER, NOISE_SCALE, LATENCY, NEXT_SCAN_TIME, PENDING_TIME, PENDING_VALID = range(7)
EPISODE_SIZE = 7
# Discrete state groups.
HEIGHTMAP, HEIGHTMAP_NOISY, PENDING, PENDING_NOISY, EPISODE = range(5)
# Sub-streams of the per-episode seed: one for the episode draws, one per scan.
_EPISODE_STREAM, _SCAN_STREAM = 0, 1
_TIME_EPS = 1e-9


@dataclass(kw_only=True)
class HeightmapSensorConfig:
    """Timing and noise of the heightmap sensor."""

    scan_period: float = 0.2
    """Sample-and-hold period of the scans, s (5 Hz in the paper)."""
    update_period: float = 0.01
    """Tick of the sensor's discrete update, s (the 100 Hz control rate); latency is quantised to it."""
    latency_range: list[float] = field(default_factory=lambda: [0.0, 0.1])
    """Latency drawn uniformly per episode from [lo, hi], s; hi < scan_period."""
    noise_scale_range: list[float] = field(default_factory=lambda: [0.02, 0.1])
    """Noise scale s drawn uniformly per episode from [lo, hi], m (paper: U(0.02, 0.1))."""
    seed: int = 0
    """Seed of the default context (episode draws and per-scan noise)."""

    def __post_init__(self):
        for name in ("scan_period", "update_period"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"heightmap sensor {name}: must be a finite number > 0, got {v!r}")
        ratio = self.scan_period / self.update_period
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError(f"heightmap sensor scan_period: must be a multiple of update_period "
                             f"({self.update_period}), got {self.scan_period!r}")
        lo, hi = self.latency_range
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo <= hi < self.scan_period):
            raise ValueError(f"heightmap sensor latency_range: must satisfy 0 <= lo <= hi < scan_period "
                             f"({self.scan_period}), got {self.latency_range!r}")
        lo, hi = self.noise_scale_range
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo <= hi):
            raise ValueError(f"heightmap sensor noise_scale_range: must satisfy 0 <= lo <= hi, got {self.noise_scale_range!r}")


def base_yaw(quat_wxyz: np.ndarray) -> float:
    """Heading of the base x axis about the world z axis."""
    w, x, y, z = quat_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class HeightmapSensor(LeafSystem):
    """Samples the terrain on a robot-centric grid.

    .. pydrake_system::

        name: HeightmapSensor
        input_ports:
        - robot_state
        output_ports:
        - heightmap
        - heightmap_noisy

    ``robot_state`` (37) is the simulation Diagram's robot state (base
    quaternion wxyz, base position, joints, velocities). The scan points are
    the base-frame grid (N, 2) rotated by the base yaw only (roll and pitch are
    ignored, as a gravity-aligned elevation map would be) and translated by the
    base xy. Each height is the ground's depth below the base,
    ``h_i = z_base - terrain.height(p_i)`` (positive on flat ground; larger
    over a hole, smaller over a step).

    Both outputs are the scan of the latest *published* capture:

    - a capture is taken every ``scan_period`` (5 Hz; sample-and-hold) and is
      published ``latency`` later (rounded up to the ``update_period`` tick);
      ``Simulator.Initialize`` captures and publishes at once, so the outputs
      are valid from the start.
    - ``heightmap`` is exact; ``heightmap_noisy`` adds independent
      U(-s, s) noise per point and capture. The scale s is drawn per episode
      (from ``noise_scale_range``), like one sensor's quality over an episode,
      so Hn - H never exceeds s and the policy meets a spread of qualities
      across episodes. The latency is drawn per episode as well.

    All of it — published and pending scans, seed, capture counter, noise
    scale, latency, next capture time — is discrete state in the Context:
    noise for capture k is drawn from ``default_rng([seed, 1, k])``, so a
    context restored to the same state reproduces the same scans.
    ``SetEpisodeSeed(context, seed)`` starts a new episode (new noise scale
    and latency); call it before ``Simulator.Initialize``.
    """

    def __init__(self, terrain: Terrain, scan_points: np.ndarray, config: HeightmapSensorConfig | None = None):
        super().__init__()
        self._terrain = terrain
        self._points = np.asarray(scan_points, float).reshape(-1, 2).copy()
        self._config = HeightmapSensorConfig() if config is None else config
        n = self._points.shape[0]
        self._robot_state = self.DeclareVectorInputPort("robot_state", ROBOT_STATE_SIZE)
        groups = [self.DeclareDiscreteState(n) for _ in range(4)]  # HEIGHTMAP .. PENDING_NOISY
        groups.append(self.DeclareDiscreteState(BasicVector(self._episode_vector(self._config.seed, 0.0))))
        assert [int(g) for g in groups] == list(range(5))
        self.DeclareStateOutputPort("heightmap", groups[HEIGHTMAP])
        self.DeclareStateOutputPort("heightmap_noisy", groups[HEIGHTMAP_NOISY])
        self.DeclareInitializationDiscreteUpdateEvent(self.DoInitialScan)
        # Discrete (not unrestricted) updates: an unrestricted update replaces the whole
        # Diagram state and so invalidates the plant's caches; measured 2x slower standing.
        self.DeclarePeriodicDiscreteUpdateEvent(self._config.update_period, 0.0, self.DoTick)

    # --- public helpers -------------------------------------------------------------
    def scan_points(self) -> np.ndarray:
        """The base-frame grid (N, 2)."""
        return self._points.copy()

    def SetEpisodeSeed(self, context, seed: int) -> None:
        """Start a new episode: re-seed, redraw noise scale and latency, reset the capture clock."""
        vector = self._episode_vector(int(seed), context.get_time())
        context.get_mutable_discrete_state(EPISODE).SetFromVector(vector)

    def GetNoiseScale(self, context) -> float:
        return float(context.get_discrete_state(EPISODE).GetAtIndex(NOISE_SCALE))

    def GetLatency(self, context) -> float:
        return float(context.get_discrete_state(EPISODE).GetAtIndex(LATENCY))

    def CalcScan(self, robot_state: np.ndarray) -> np.ndarray:
        """Exact heights (N,) for a robot state (37)."""
        yaw = base_yaw(robot_state[0:4])
        c, s = math.cos(yaw), math.sin(yaw)
        p = self._points
        world = np.column_stack([robot_state[4] + c * p[:, 0] - s * p[:, 1],
                                 robot_state[5] + s * p[:, 0] + c * p[:, 1]])
        return robot_state[6] - self._terrain.height(world)

    # --- internals --------------------------------------------------------------------
    def _episode_vector(self, seed: int, now: float) -> np.ndarray:
        if seed < 0 or seed >= 2**53:
            raise ValueError(f"heightmap sensor seed: must be in [0, 2**53), got {seed}")
        rng = np.random.default_rng([seed, _EPISODE_STREAM])
        noise_scale = rng.uniform(*self._config.noise_scale_range)
        latency = rng.uniform(*self._config.latency_range)
        v = np.zeros(EPISODE_SIZE)
        v[[SEED, NOISE_SCALE, LATENCY, NEXT_SCAN_TIME]] = [seed, noise_scale, latency, now]
        return v

    def _capture(self, context, episode: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Exact and noisy scans of the current input; advances the capture counter in `episode`."""
        exact = self.CalcScan(self._robot_state.Eval(context))
        rng = np.random.default_rng([int(episode[SEED]), _SCAN_STREAM, int(episode[SCAN_COUNTER])])
        s = episode[NOISE_SCALE]
        noisy = exact + rng.uniform(-s, s, size=exact.shape)
        episode[SCAN_COUNTER] += 1
        return exact, noisy

    def DoInitialScan(self, context, discrete):
        episode = context.get_discrete_state(EPISODE).CopyToVector()
        exact, noisy = self._capture(context, episode)
        episode[NEXT_SCAN_TIME] = context.get_time() + self._config.scan_period
        episode[PENDING_VALID] = 0.0
        discrete.get_mutable_vector(HEIGHTMAP).SetFromVector(exact)
        discrete.get_mutable_vector(HEIGHTMAP_NOISY).SetFromVector(noisy)
        discrete.get_mutable_vector(EPISODE).SetFromVector(episode)
        return EventStatus.Succeeded()

    def DoTick(self, context, discrete):
        t = context.get_time()
        episode = context.get_discrete_state(EPISODE).CopyToVector()
        if t >= episode[NEXT_SCAN_TIME] - _TIME_EPS:
            exact, noisy = self._capture(context, episode)
            discrete.get_mutable_vector(PENDING).SetFromVector(exact)
            discrete.get_mutable_vector(PENDING_NOISY).SetFromVector(noisy)
            episode[PENDING_TIME] = t
            episode[PENDING_VALID] = 1.0
            period = self._config.scan_period
            episode[NEXT_SCAN_TIME] += period * max(1, math.floor((t - episode[NEXT_SCAN_TIME]) / period + _TIME_EPS) + 1)
        if episode[PENDING_VALID] and t >= episode[PENDING_TIME] + episode[LATENCY] - _TIME_EPS:
            discrete.get_mutable_vector(HEIGHTMAP).SetFromVector(discrete.get_vector(PENDING).CopyToVector())
            discrete.get_mutable_vector(HEIGHTMAP_NOISY).SetFromVector(discrete.get_vector(PENDING_NOISY).CopyToVector())
            episode[PENDING_VALID] = 0.0
        discrete.get_mutable_vector(EPISODE).SetFromVector(episode)
        return EventStatus.Succeeded()
