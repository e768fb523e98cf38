"""Seeded 2-D fractal (fBm) value noise, vectorised in numpy.

Value noise on the integer lattice: a random value in [-1, 1] per lattice
node, blended with the quintic fade 6t^5 - 15t^4 + 10t^3 (C2-smooth). The
fractal sums octaves o = 0, 1, ... with frequency lacunarity^o and amplitude
gain^o; a fractional octave count weights the last octave by its fraction,
so the height field changes continuously with the parameter (octaves = 0 is
flat). The sum is divided by the total amplitude of the ceil(octaves) octaves,
so it stays in [-a, a] with a = `amplitude()` (1 for whole octave counts,
less while the first octave is fading in, 0 for no octaves).
"""

from __future__ import annotations

import math

import numpy as np

LATTICE = 256  # lattice values repeat every 256 cells: far beyond any tile


class FractalNoise:
    def __init__(self, rng: np.random.Generator, octaves: float, lacunarity: float, gain: float,
                 base_frequency: float):
        self.octaves = float(octaves)
        self.lacunarity = float(lacunarity)
        self.gain = float(gain)
        self.base_frequency = float(base_frequency)
        n = max(1, math.ceil(self.octaves))
        self.values = rng.uniform(-1.0, 1.0, size=(n, LATTICE, LATTICE))
        self.shifts = rng.uniform(0.0, LATTICE, size=(n, 2))  # decorrelate octaves

    def _octave(self, o: int, p: np.ndarray) -> np.ndarray:
        p = p + self.shifts[o]
        i = np.floor(p).astype(np.int64)
        t = p - i
        f = t * t * t * (t * (t * 6 - 15) + 10)
        v = self.values[o]
        x0, y0 = i[:, 0] % LATTICE, i[:, 1] % LATTICE
        x1, y1 = (x0 + 1) % LATTICE, (y0 + 1) % LATTICE
        bottom = v[x0, y0] * (1 - f[:, 0]) + v[x1, y0] * f[:, 0]
        top = v[x0, y1] * (1 - f[:, 0]) + v[x1, y1] * f[:, 0]
        return bottom * (1 - f[:, 1]) + top * f[:, 1]

    def _weights(self) -> np.ndarray:
        o = np.arange(math.ceil(self.octaves))
        return np.minimum(1.0, self.octaves - o) * self.gain**o

    def amplitude(self) -> float:
        """Bound a of |noise|: the weight of the octaves present relative to whole octaves."""
        w = self._weights()
        full = np.sum(self.gain ** np.arange(len(w)))
        return float(np.sum(w) / full) if len(w) else 0.0

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        w = self._weights()
        total = np.zeros(xy.shape[0])
        for o, weight in enumerate(w):
            total += weight * self._octave(o, xy * self.base_frequency * self.lacunarity**o)
        return total / np.sum(self.gain ** np.arange(len(w))) if len(w) else total
