"""Linearising systems and the closed loop: Drake's tools where AutoDiff exists, finite differences elsewhere.

Two ways in:

- :func:`drake_linearisation` — ``pydrake.systems.primitives.Linearize`` (exact
  derivatives through AutoDiffXd). Needs every system to support AutoDiff;
  Python ``LeafSystem`` subclasses (our Policy, Estimator, sensors, ...) do not.
- :func:`finite_difference_jacobian` on a :class:`SampledMap` — the map
  ``z_k -> z_{k+1}`` that advancing a Diagram by one ``period`` makes of chosen
  state coordinates ``z``, differentiated by (central) finite differences. Each
  evaluation clones the base Context, writes z, and runs a fresh Simulator with
  initialisation events suppressed, so the map is exactly what the simulation does.

:func:`closed_loop_linearisation` applies the second to the closed loop standing
under a zero command on flat ground. Its state coordinates (documented in
docs/evaluation.md):

- the robot in reduced coordinates (33): roll, pitch, base height, 12 joint
  angles, world angular and linear base velocity, 12 joint rates. Base x, y and
  yaw are left out: on flat ground the dynamics do not depend on them (they are
  cyclic), so each only adds a neutral eigenvalue 1 of its own;
- the observation history buffer (225) and the held target q_des (12);
- for a variant whose actor reads Hn: the published and pending noisy scans
  (2 x 108); the map then spans the scan period (0.2 s) so it is time-invariant.

Left out as bookkeeping or pure outputs: the command source (the zero command is
an input, not a state), random-stream counters, the history fill counter, the
policy's recorded action and o^a, the exact scans (they feed only the critic).
The scan noise and latency are set to zero for the linearisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


# --- eigenvalue verdicts ------------------------------------------------------------------------------
def eigen_summary(A: np.ndarray, discrete: bool, tolerance: float = 1e-6) -> dict:
    """Eigenvalues (sorted by magnitude / real part, descending) and a stable / marginal / unstable verdict.

    Discrete: stable when the spectral radius is < 1 - tolerance, unstable when > 1 + tolerance.
    Continuous: by the largest real part against +-tolerance.
    """
    A = np.atleast_2d(np.asarray(A, float))
    eig = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    if discrete:
        eig = eig[np.argsort(-np.abs(eig), kind="stable")]
        measure = float(np.max(np.abs(eig))) if eig.size else 0.0
        verdict = "stable" if measure < 1 - tolerance else "unstable" if measure > 1 + tolerance else "marginal"
        key = "spectral_radius"
    else:
        eig = eig[np.argsort(-eig.real, kind="stable")]
        measure = float(np.max(eig.real)) if eig.size else -math.inf
        verdict = "stable" if measure < -tolerance else "unstable" if measure > tolerance else "marginal"
        key = "max_real_part"
    summary = {"eigenvalues": eig, key: measure, "verdict": verdict, "discrete": discrete, "tolerance": tolerance}
    if discrete:
        # Modes within 1e-3 of the unit circle: neutral or very slow (on the ground, a continuum of
        # stances within the friction cones is in equilibrium, so some modes sit at |lambda| ~ 1).
        summary["slow_modes"] = int(np.sum(np.abs(eig) > 1 - 1e-3))
    return summary


# --- Drake's linearisation --------------------------------------------------------------------------------
def drake_linearisation(system, context, input_port_index=None, output_port_index=None) -> dict:
    """``Linearize`` at `context` (inputs must be fixed or connected); A, B, C, D and whether discrete."""
    from pydrake.systems.framework import InputPortSelection, OutputPortSelection
    from pydrake.systems.primitives import Linearize

    linear = Linearize(system, context,
                       input_port_index=InputPortSelection.kNoInput if input_port_index is None else input_port_index,
                       output_port_index=(OutputPortSelection.kNoOutput if output_port_index is None
                                          else output_port_index))
    discrete = hasattr(linear, "time_period") and linear.time_period() > 0
    return {"A": np.array(linear.A()), "B": np.array(linear.B()), "C": np.array(linear.C()),
            "D": np.array(linear.D()), "discrete": bool(discrete),
            "time_period": float(linear.time_period()) if discrete else 0.0}


# --- state coordinates of a sampled map ---------------------------------------------------------------
class DiscreteGroupBlock:
    """One discrete state group of a leaf system, as coordinates."""

    def __init__(self, system, group: int, label: str):
        self.system, self.group, self.label = system, int(group), label

    def size(self, root_context) -> int:
        return int(self.system.GetMyContextFromRoot(root_context).get_discrete_state(self.group).size())

    def read(self, root_context) -> np.ndarray:
        return self.system.GetMyContextFromRoot(root_context).get_discrete_state(self.group).CopyToVector()

    def write(self, root_context, z: np.ndarray) -> None:
        self.system.GetMyMutableContextFromRoot(root_context).get_mutable_discrete_state(self.group).SetFromVector(z)


class ContinuousStateBlock:
    """The continuous state of a system, as coordinates."""

    def __init__(self, system, label: str):
        self.system, self.label = system, label

    def size(self, root_context) -> int:
        return int(self.system.GetMyContextFromRoot(root_context).num_continuous_states())

    def read(self, root_context) -> np.ndarray:
        return self.system.GetMyContextFromRoot(root_context).get_continuous_state_vector().CopyToVector()

    def write(self, root_context, z: np.ndarray) -> None:
        self.system.GetMyMutableContextFromRoot(root_context).SetContinuousState(z)


class FloatingRobotBlock:
    """A floating-base robot in reduced coordinates: roll, pitch, z, joints, velocities (x, y, yaw dropped)."""

    def __init__(self, plant, instance, label: str = "robot"):
        self.plant, self.instance, self.label = plant, instance, label
        self._reference = None  # yaw, x, y of the base context

    def size(self, root_context) -> int:
        return 3 + (self.plant.num_positions(self.instance) - 7) + self.plant.num_velocities(self.instance)

    def read(self, root_context) -> np.ndarray:
        from pydrake.common.eigen_geometry import Quaternion
        from pydrake.math import RollPitchYaw

        ctx = self.plant.GetMyContextFromRoot(root_context)
        q, v = self.plant.GetPositions(ctx, self.instance), self.plant.GetVelocities(ctx, self.instance)
        rpy = RollPitchYaw(Quaternion(q[:4] / np.linalg.norm(q[:4]))).vector()
        if self._reference is None:
            self._reference = (rpy[2], q[4], q[5])
        return np.concatenate([rpy[:2], [q[6]], q[7:], v])

    def write(self, root_context, z: np.ndarray) -> None:
        from pydrake.math import RollPitchYaw

        yaw, x, y = self._reference
        quat = RollPitchYaw([z[0], z[1], yaw]).ToQuaternion()
        n_joints = self.plant.num_positions(self.instance) - 7
        q = np.concatenate([[quat.w(), quat.x(), quat.y(), quat.z()], [x, y, z[2]], z[3:3 + n_joints]])
        ctx = self.plant.GetMyMutableContextFromRoot(root_context)
        self.plant.SetPositions(ctx, self.instance, q)
        self.plant.SetVelocities(ctx, self.instance, z[3 + n_joints:])


@dataclass
class SampledMap:
    """z_k -> z_{k+1}: the chosen state coordinates after advancing `diagram` by `period` from `base_context`."""

    diagram: object
    base_context: object
    blocks: list
    period: float
    evaluations: int = field(default=0, init=False)

    def __post_init__(self):
        if not (math.isfinite(self.period) and self.period > 0):
            raise ValueError(f"period: must be a finite number > 0 s, got {self.period!r}")
        self.base_context = self.base_context.Clone()
        self.sizes = [b.size(self.base_context) for b in self.blocks]

    def labels(self) -> list[tuple[str, int]]:
        return [(b.label, n) for b, n in zip(self.blocks, self.sizes)]

    def read(self, root_context) -> np.ndarray:
        return np.concatenate([b.read(root_context) for b in self.blocks]) if self.blocks else np.zeros(0)

    def point(self) -> np.ndarray:
        """The coordinates of the base context."""
        return self.read(self.base_context)

    def __call__(self, z: np.ndarray) -> np.ndarray:
        from pydrake.systems.analysis import InitializeParams, Simulator

        context = self.base_context.Clone()
        start = 0
        for block, n in zip(self.blocks, self.sizes):
            block.write(context, np.asarray(z[start:start + n], float))
            start += n
        simulator = Simulator(self.diagram, context)
        simulator.Initialize(InitializeParams(suppress_initialization_events=True))
        simulator.AdvanceTo(context.get_time() + self.period)
        self.evaluations += 1
        return self.read(context)


def finite_difference_jacobian(f, z0: np.ndarray, epsilon: float = 1e-5, central: bool = True) -> np.ndarray:
    """dF/dz at z0 by (central) finite differences with step `epsilon` per coordinate."""
    if not (math.isfinite(epsilon) and epsilon > 0):
        raise ValueError(f"epsilon: must be a finite number > 0, got {epsilon!r}")
    z0 = np.asarray(z0, float)
    f0 = None if central else np.asarray(f(z0), float)
    columns = []
    for i in range(z0.size):
        dz = np.zeros_like(z0)
        dz[i] = epsilon
        if central:
            columns.append((np.asarray(f(z0 + dz)) - np.asarray(f(z0 - dz))) / (2 * epsilon))
        else:
            columns.append((np.asarray(f(z0 + dz)) - f0) / epsilon)
    return np.column_stack(columns) if columns else np.zeros((0, 0))


# --- the closed loop -----------------------------------------------------------------------------------
@dataclass
class ClosedLoopLinearisation:
    """What :func:`closed_loop_linearisation` found."""

    robot: str
    variant: str
    method: str
    """"finite_difference" or "drake_autodiff"."""
    systems_without_autodiff: list
    period: float
    """Seconds one step of the linearised map spans."""
    control_period: float
    blocks: list
    """(label, size) of the state coordinates."""
    A: np.ndarray
    summary: dict
    """eigen_summary of A (spectral radius per `period`)."""
    spectral_radius_per_control_period: float
    equilibrium_residual: float
    """max |F(z*) - z*| of the map at the linearisation point (0 at an exact equilibrium)."""
    base_height: float
    standing: bool
    epsilon: float
    evaluations: int
    neutral_modes: list = field(default_factory=lambda: ["base x", "base y", "base yaw"])
    """Cyclic coordinates left out: each contributes an eigenvalue 1 (neutral) of its own."""

    def as_dict(self) -> dict:
        eig = self.summary["eigenvalues"]
        return {"robot": self.robot, "variant": self.variant, "method": self.method,
                "systems_without_autodiff": self.systems_without_autodiff, "period": self.period,
                "control_period": self.control_period, "state_blocks": [list(b) for b in self.blocks],
                "state_dimension": int(self.A.shape[0]),
                "spectral_radius": self.summary["spectral_radius"],
                "spectral_radius_per_control_period": self.spectral_radius_per_control_period,
                "verdict": self.summary["verdict"], "tolerance": self.summary["tolerance"],
                "tolerance_per_control_period": self.summary.get("tolerance_per_control_period"),
                "slow_modes": self.summary.get("slow_modes"),
                "eigenvalues_real": eig.real.tolist(), "eigenvalues_imag": eig.imag.tolist(),
                "equilibrium_residual": self.equilibrium_residual, "base_height": self.base_height,
                "standing": self.standing, "epsilon": self.epsilon, "evaluations": self.evaluations,
                "neutral_modes": self.neutral_modes}


def lcm_period(a: float, b: float, resolution: float = 1e-6) -> float:
    """The least common multiple of two periods (on a `resolution` grid)."""
    ia, ib = round(a / resolution), round(b / resolution)
    return round(math.lcm(ia, ib) * resolution, 9)


def leaf_systems(diagram) -> list:
    out = []
    for s in diagram.GetSystems():
        out.extend(leaf_systems(s) if hasattr(s, "GetSystems") else [s])
    return out


def closed_loop_linearisation(networks, morphology, settle_seconds: float = 3.0, epsilon: float = 1e-5,
                              central: bool = True, tolerance: float = 1e-4) -> ClosedLoopLinearisation:
    """The closed loop of `networks` on `morphology`, standing on flat ground under a zero command, linearised.

    The verdict compares the spectral radius per control period with 1 +- `tolerance`
    (1e-4: a mode that close to the unit circle has a time constant over 100 s at
    100 Hz). Standing on friction contacts, a continuum of stances is in equilibrium,
    so a few modes sit at |lambda| = 1 to within the finite-difference error
    (about 2e-5 here): a robot that just stands is reported "marginal", with those
    modes counted as ``slow_modes``; "unstable" means a mode grows faster than that.
    """
    from pydrake.systems.analysis import Simulator

    from diagrams.closed_loop import make_closed_loop
    from diagrams.monitor import check_posture
    from models.kinematics import nominal_standing_height
    from systems.heightmap_sensor import HEIGHTMAP_NOISY, PENDING_NOISY, HeightmapSensorConfig
    from systems.variants import variant as get_variant
    from systems.velocity_command_source import CommandRanges

    if not (math.isfinite(settle_seconds) and settle_seconds >= 0):
        raise ValueError(f"settle_seconds: must be a finite number >= 0, got {settle_seconds!r}")
    v = get_variant(networks.variant_name)
    sensor = HeightmapSensorConfig(noise_scale_range=[0.0, 0.0], latency_range=[0.0, 0.0])
    loop = make_closed_loop(morphology, networks, v.name, command_ranges=CommandRanges(zero_fraction=1.0),
                            sensor_config=sensor)
    control_period = loop.sim.config.control_period
    period = lcm_period(control_period, sensor.scan_period) if v.actor_heightmap else control_period
    context = loop.diagram.CreateDefaultContext()
    loop.set_initial_state(context, seed=0)
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    settle = math.ceil(settle_seconds / period - 1e-9) * period
    simulator.AdvanceTo(settle)

    history = loop.controller.GetSubsystemByName("observation_history")
    policy = loop.controller.GetSubsystemByName("policy")
    blocks = [FloatingRobotBlock(loop.sim.plant, loop.sim.model_instance),
              DiscreteGroupBlock(history, 0, "observation history buffer"),
              DiscreteGroupBlock(policy, 0, "held target q_des")]
    if v.actor_heightmap:
        blocks += [DiscreteGroupBlock(loop.heightmap_sensor, HEIGHTMAP_NOISY, "published noisy scan Hn"),
                   DiscreteGroupBlock(loop.heightmap_sensor, PENDING_NOISY, "pending noisy scan")]
    step = SampledMap(loop.diagram, context, blocks, period)
    z0 = step.point()
    residual = float(np.max(np.abs(step(z0) - z0)))
    A = finite_difference_jacobian(step, z0, epsilon, central)
    if not (math.isfinite(tolerance) and 0 < tolerance < 1):
        raise ValueError(f"tolerance: must be in (0, 1), got {tolerance!r}")
    steps = period / control_period
    # The same per-control-period band, as a band on the radius of the `steps`-step map.
    summary = eigen_summary(A, discrete=True, tolerance=(1 + tolerance) ** steps - 1)
    summary["tolerance_per_control_period"] = tolerance
    x = loop.diagram.GetOutputPort("robot_state").Eval(context)
    ground = loop.sim.terrain.spawn_height()
    missing = sorted({s.get_name() for s in leaf_systems(loop.diagram) if s.ToAutoDiffXdMaybe() is None})
    return ClosedLoopLinearisation(
        robot=morphology.name, variant=v.name, method="finite_difference", systems_without_autodiff=missing,
        period=period, control_period=control_period, blocks=step.labels(), A=A, summary=summary,
        spectral_radius_per_control_period=float(summary["spectral_radius"] ** (control_period / period)),
        equilibrium_residual=residual, base_height=float(x[6] - ground),
        standing=not check_posture(x, ground, nominal_standing_height(morphology)), epsilon=epsilon,
        evaluations=step.evaluations)
