"""Tracking indicators nu_lin, nu_zero (paper eq. "tracking") and the per-configuration scores Tr_lin, Tr_zero."""

import math

import numpy as np

from systems.reward_terms import ZERO_COMMAND_THRESHOLD

TRACKING_FRACTION = 0.3
"""nu_lin = 1 when the velocity along the command exceeds this fraction of ||[v_x^max, v_y^max]||."""
ZERO_SPEED_LIMIT = 0.2
"""nu_zero = 1 when ||(v_x, v_y, omega_z)|| is below this during a zero command."""

# ---------------------------------------------------------------------------- indicators


def _commands(command) -> np.ndarray:
    c = np.asarray(command, dtype=float)
    if c.ndim != 2 or c.shape[1] != 3:
        raise ValueError(f"command: expected shape (N, 3), got {c.shape}")
    return c


def _linear_threshold(max_lin) -> float:
    """nu_lin's speed threshold along the command, 0.3 ||max_lin||."""
    m = np.asarray(max_lin, dtype=float)
    if m.shape != (2,) or not np.all(np.isfinite(m)) or not np.all(m > 0):
        raise ValueError(f"max_lin: expected two finite numbers in (0, inf), got {max_lin!r}")
    return float(TRACKING_FRACTION * np.linalg.norm(m))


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
    c = _commands(command)
    n = c.shape[0]
    v = np.asarray(base_lin_vel, dtype=float)
    if v.ndim != 2 or v.shape[0] != n or v.shape[1] not in (2, 3):
        raise ValueError(f"base_lin_vel: expected shape ({n}, 2) or ({n}, 3), got {v.shape}")
    wz = np.asarray(base_ang_vel_z, dtype=float).reshape(-1)
    if wz.shape != (n,):
        raise ValueError(f"base_ang_vel_z: expected shape ({n},), got {np.shape(base_ang_vel_z)}")
    threshold = _linear_threshold(max_lin)

    is_zero = np.linalg.norm(c, axis=1) < ZERO_COMMAND_THRESHOLD
    c_xy = c[:, :2]
    c_norm = np.linalg.norm(c_xy, axis=1)
    linear = c_norm >= ZERO_COMMAND_THRESHOLD
    # The guard only avoids 0/0 where the result is masked out anyway.
    along = np.sum(v[:, :2] * c_xy, axis=1) / np.where(linear, c_norm, 1.0)
    if absolute:
        along = np.abs(along)
    nu_lin = np.where(linear, (along > threshold).astype(float), np.nan)
    speed = np.sqrt(np.sum(np.square(v[:, :2]), axis=1) + np.square(wz))
    nu_zero = np.where(is_zero, (speed < ZERO_SPEED_LIMIT).astype(float), np.nan)
    return is_zero, nu_lin, nu_zero


def slow_linear_commands(command, max_lin=(1.0, 0.75)) -> np.ndarray:
    """(N,) True under a linear command whose planar speed is at most the nu_lin threshold
    0.3 ||max_lin|| (0.375 m/s for the paper's ranges).

    There nu_lin is 1 only for a robot that outruns its command, so such commands cap Tr_lin for every
    controller: at 80 % of the paper's ranges 23 % of the linear-command time is this slow (15 % at the
    full ranges), so a perfect tracker scores at most 0.77 (0.85), next to Tr_high 0.7.
    ParticleFilterConfig.skip_slow_commands leaves that time out of the scores.
    """
    speed = np.linalg.norm(_commands(command)[:, :2], axis=1)
    return (speed >= ZERO_COMMAND_THRESHOLD) & (speed <= _linear_threshold(max_lin))


def skip_slow_commands(nu_lin, slow, forfeit=None) -> np.ndarray:
    """nu_lin with the steps under slow linear commands (slow_linear_commands) voided (NaN), except a
    step at which an episode ended early (forfeit > 0): a fall is still linear time not tracked, so it
    scores 0 and TrackingScores.add charges its forfeited seconds."""
    out = np.array(nu_lin, dtype=float)
    slow = np.asarray(slow, dtype=bool)
    if slow.shape != out.shape:
        raise ValueError(f"slow: expected shape {out.shape}, got {slow.shape}")
    fell = np.zeros(out.shape, bool) if forfeit is None else np.asarray(forfeit, dtype=float) > 0
    out[slow & ~fell] = np.nan
    out[slow & fell & np.isfinite(out)] = 0.0
    return out


class TrackingScores:
    """Seconds under linear / zero commands and seconds tracked, accumulated per configuration id.

    Tr_lin = seconds with nu_lin = 1 / seconds under a linear command; Tr_zero likewise for zero
    commands (the paper's Tr_i^cmd = sum_t nu(t) / T_i^tot, with time weights dt). Seconds an
    early termination cut off count in the denominator when the caller passes them (``forfeit``).
    """

    # Column layout of the per-id totals.
    _LIN_T, _LIN_OK, _ZERO_T, _ZERO_OK = range(4)

    def __init__(self):
        self._totals: dict[int, np.ndarray] = {}

    def add(self, config_ids, is_zero, nu_lin, nu_zero, dt: float, forfeit=None) -> None:
        """Add one step of N envs (dt seconds each).

        NaN indicators add no time: tracking_indicators' "no such command", or a step the caller voids.

        ``forfeit`` (N,), optional: seconds of episode an early termination at this step cut off
        (0 elsewhere). They count as time under the step's command kind that was *not* tracked:
        a fall is the worst tracking there is. Without it a robot that falls 0.2 s after every
        spawn scores the fraction of those 0.2 s it stood (Tr_zero about 0.5, inside the band
        [0.45, 0.95]) while a robot that stands for 20 s scores 1.0 (above the band): the filter
        then keeps exactly the configurations the policy falls on. A step under a yaw-only command
        (both indicators NaN) forfeits nothing.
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
        lost = np.zeros(n) if forfeit is None else np.asarray(forfeit, dtype=float)
        if lost.shape != (n,) or not np.all(np.isfinite(lost)) or np.any(lost < 0):
            raise ValueError(f"forfeit: expected ({n},) finite seconds >= 0, got {np.shape(forfeit)} {forfeit!r}")
        contrib = np.zeros((n, 4))
        contrib[:, self._LIN_T] = lin_mask * (dt + lost)
        contrib[:, self._LIN_OK] = np.where(lin_mask, lin, 0.0) * dt
        contrib[:, self._ZERO_T] = zero_mask * (dt + lost)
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
