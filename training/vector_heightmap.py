"""The HeightmapSensor LeafSystem's state and updates, for K robots at once (training/vector_env.py).

Per robot, as systems/heightmap_sensor.py: an episode draws its noise scale and
latency from ``default_rng([seed, 0])``; a capture (exact scan and the noisy one,
noise from ``default_rng([seed, 1, capture])``) is taken at the episode start and
published at once, then every ``scan_period`` and published ``latency`` later,
quantised to the control tick. ``scan`` and ``scan_noisy`` are what the outputs
``heightmap`` and ``heightmap_noisy`` hold.
"""

from __future__ import annotations

import numpy as np

from systems.heightmap_sensor import HeightmapSensorConfig

_TIME_EPS = 1e-9


class VectorHeightmapSensor:
    """Scans of K robots; `height(what, xy (n, M, 2), envs)` looks terrain heights up per robot."""

    def __init__(self, config: HeightmapSensorConfig, scan_points: np.ndarray, height):
        self.config = config
        self._points = scan_points  # (K, N, 2), base frame
        self._height = height
        K, n = scan_points.shape[:2]
        z = lambda *shape: np.zeros((K, *shape))
        self.scan, self.scan_noisy, self._pending, self._pending_noisy = z(n), z(n), z(n), z(n)
        self._seed, self._captures = np.zeros(K, dtype=np.int64), np.zeros(K, dtype=np.int64)
        self._noise_scale, self._latency, self._next_scan = z(), z(), z()
        self._pending_time, self._pending_valid = z(), np.zeros(K, dtype=bool)

    def reset(self, k: int, seed: int, x: np.ndarray) -> None:
        """SetEpisodeSeed + the initialisation capture of robot k at its state x (37)."""
        rng = np.random.default_rng([seed, 0])
        self._noise_scale[k] = rng.uniform(*self.config.noise_scale_range)
        self._latency[k] = rng.uniform(*self.config.latency_range)
        self._seed[k], self._captures[k] = seed, 0
        exact, noisy = self._capture(np.array([k]), x[None])
        self.scan[k], self.scan_noisy[k] = exact[0], noisy[0]
        self._next_scan[k] = self.config.scan_period
        self._pending_valid[k] = False

    def tick(self, local_time: np.ndarray, x: np.ndarray) -> None:
        """DoTick at each robot's episode time `local_time` (K,), states x (K, 37) before the tick."""
        capture = local_time >= self._next_scan - _TIME_EPS
        if capture.any():
            envs = np.flatnonzero(capture)
            exact, noisy = self._capture(envs, x[envs])
            self._pending[envs], self._pending_noisy[envs] = exact, noisy
            self._pending_time[envs], self._pending_valid[envs] = local_time[envs], True
            period = self.config.scan_period
            late = np.floor((local_time[envs] - self._next_scan[envs]) / period + _TIME_EPS) + 1
            self._next_scan[envs] += period * np.maximum(1, late)
        publish = self._pending_valid & (local_time >= self._pending_time + self._latency - _TIME_EPS)
        if publish.any():
            self.scan[publish], self.scan_noisy[publish] = self._pending[publish], self._pending_noisy[publish]
            self._pending_valid[publish] = False

    def _capture(self, envs: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Exact and noisy scans (len(envs), N) of states `x`; advances those robots' capture counters.
        The grid turns with the base yaw only, as a gravity-aligned elevation map does."""
        w, qx, qy, qz = x[:, 0:4].T
        yaw = np.arctan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        p = self._points[envs]
        world = np.stack([x[:, 4:5] + c * p[..., 0] - s * p[..., 1], x[:, 5:6] + s * p[..., 0] + c * p[..., 1]], -1)
        exact = x[:, 6:7] - self._height("height", world, envs)
        noisy = np.empty_like(exact)
        for i, k in enumerate(envs):
            rng = np.random.default_rng([int(self._seed[k]), 1, int(self._captures[k])])
            scale = self._noise_scale[k]
            noisy[i] = exact[i] + rng.uniform(-scale, scale, size=exact.shape[1])
            self._captures[k] += 1
        return exact, noisy
