"""Sensitivity of the actor to heightmap noise: d a / d Hn, and the action change per cm of scan noise.

Operating points are the closed loop's own states: the loop runs ``seconds``
under seeded random commands on flat ground, and every ``sample_period`` the
actor observation o^a the Policy would act on is taken from the Context.

At each point:

- the Jacobian J = d a / d Hn (12 x 108) of the normalised actor (torch
  autograd; exactly zero, by structure, for a blind actor: o^a has no Hn);
- through the Diagram: the published noisy scan in the HeightmapSensor's Context
  state is perturbed by the sensor's own noise model (i.i.d. U(-s, s) per point)
  and the action recomputed from what the Policy then reads — for a blind actor
  nothing it reads changes, and the change is exactly 0.

Numbers, comparable across variants (same robot, commands, seed and noise model):
``rms_action_per_cm`` = 0.01 ||J||_F / sqrt(3) (the RMS of |J delta| for 1 cm uniform
noise), ``worst_action_per_cm`` = 0.01 ||J||_2 (a 1 cm-norm perturbation in the worst
direction), ``offset_action_per_cm`` (all points 1 cm higher), and the Monte-Carlo
mean |a(Hn + delta) - a(Hn)| at 1 cm and at the paper's 10 cm noise; q_des moves by
0.6 times the action.
"""

from __future__ import annotations

import math

import numpy as np

NOISE_LEVELS = (0.01, 0.1)


def actor_heightmap_jacobian(networks, observation: np.ndarray, double_networks=None) -> np.ndarray:
    """d(actor mean)/d(Hn) at o^a (12 x 108), in float64; zeros for an actor without Hn.

    `double_networks`: a float64 copy of `networks` to reuse across calls (made when None).
    """
    import copy

    import torch

    from systems.policy import actor_observation_layout
    from systems.variants import ACTION_SIZE, HEIGHTMAP_SIZE

    layout = actor_observation_layout(networks.variant_name)
    if "heightmap_noisy" not in layout:
        return np.zeros((ACTION_SIZE, HEIGHTMAP_SIZE))
    nets = copy.deepcopy(networks).double() if double_networks is None else double_networks
    x = torch.tensor(np.asarray(observation, float), dtype=torch.float64)
    J = torch.autograd.functional.jacobian(lambda o: nets.actor(nets.actor_normalizer(o)), x)
    return J[:, layout["heightmap_noisy"]].detach().numpy()


def heightmap_sensitivity(networks, morphology, seconds: float = 2.0, sample_period: float = 0.1,
                          draws: int = 16, seed: int = 0) -> dict:
    """Sensitivity numbers of `networks`' actor on `morphology` (see the module docstring)."""
    import copy

    import torch
    from pydrake.systems.analysis import Simulator

    from diagrams.closed_loop import make_closed_loop
    from systems.heightmap_sensor import HEIGHTMAP_NOISY
    from systems.variants import ACTION_SCALE
    from systems.variants import variant as get_variant

    if not (math.isfinite(seconds) and seconds > 0):
        raise ValueError(f"seconds: must be a finite number > 0, got {seconds!r}")
    if not (math.isfinite(sample_period) and 0 < sample_period <= seconds):
        raise ValueError(f"sample_period: must be in (0, seconds], got {sample_period!r}")
    if not (isinstance(draws, int) and draws >= 1):
        raise ValueError(f"draws: must be an integer >= 1, got {draws!r}")
    v = get_variant(networks.variant_name)
    loop = make_closed_loop(morphology, networks, v.name, seed=seed)
    context = loop.diagram.CreateDefaultContext()
    loop.set_initial_state(context, seed=seed)
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    policy = loop.controller.GetSubsystemByName("policy")
    sensor = loop.heightmap_sensor
    rng = np.random.default_rng([seed, 0x5E45])
    double = copy.deepcopy(networks).double() if v.actor_heightmap else None

    def act(o):
        with torch.no_grad():
            return networks.actor_mean(torch.as_tensor(o, dtype=torch.float32)).numpy().astype(float)

    frob, spectral, offset, mc = [], [], [], {s: [] for s in NOISE_LEVELS}
    diagram_change, max_abs = 0.0, 0.0
    importance = np.zeros(sensor.scan_points().shape[0])
    times = np.arange(sample_period, seconds + 1e-9, sample_period)
    for t in times:
        simulator.AdvanceTo(float(t))
        policy_context = policy.GetMyContextFromRoot(context)
        sensor_context = sensor.GetMyMutableContextFromRoot(context)
        scan = sensor_context.get_discrete_state(HEIGHTMAP_NOISY).CopyToVector()
        o = policy.ActorObservation(policy_context)
        a = act(o)
        J = actor_heightmap_jacobian(networks, o, double)
        max_abs = max(max_abs, float(np.max(np.abs(J))))
        frob.append(float(np.linalg.norm(J)))
        spectral.append(float(np.linalg.norm(J, 2)))
        offset.append(float(np.linalg.norm(J @ np.full(J.shape[1], 0.01))))
        importance += np.linalg.norm(J, axis=0)
        for s in NOISE_LEVELS:
            for _ in range(draws):
                sensor_context.get_mutable_discrete_state(HEIGHTMAP_NOISY).SetFromVector(
                    scan + rng.uniform(-s, s, scan.shape))
                change = float(np.linalg.norm(act(policy.ActorObservation(policy_context)) - a))
                mc[s].append(change)
                if s == NOISE_LEVELS[0]:
                    diagram_change = max(diagram_change, change)
        sensor_context.get_mutable_discrete_state(HEIGHTMAP_NOISY).SetFromVector(scan)
    rms_per_cm = 0.01 * float(np.mean(frob)) / math.sqrt(3.0)
    return {
        "robot": morphology.name, "variant": v.name, "actor_reads_heightmap": v.actor_heightmap,
        "operating_points": len(times), "seconds": seconds, "seed": seed, "draws_per_point": draws,
        "jacobian_frobenius_mean": float(np.mean(frob)), "jacobian_spectral_mean": float(np.mean(spectral)),
        "jacobian_max_abs": max_abs,
        "rms_action_per_cm": rms_per_cm, "rms_q_des_per_cm": ACTION_SCALE * rms_per_cm,
        "worst_action_per_cm": 0.01 * float(np.mean(spectral)), "offset_action_per_cm": float(np.mean(offset)),
        "mc_action_change_1cm": float(np.mean(mc[0.01])), "mc_action_change_10cm": float(np.mean(mc[0.1])),
        "diagram_max_action_change_1cm": diagram_change,
        "scan_point_importance": (importance / max(len(times), 1)).tolist(),
    }


def plot_importance(result: dict, scan_points: np.ndarray, path) -> str:
    """PNG of the mean column norm |d a / d H_i| over the scan grid (base frame, x forward)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    values = np.asarray(result["scan_point_importance"])
    fig, ax = plt.subplots(figsize=(4.2, 3.4))
    art = ax.scatter(scan_points[:, 0], scan_points[:, 1], c=values, s=60, marker="s", cmap="magma",
                     vmin=0, vmax=max(float(values.max()), 1e-12))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, base frame)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{result['variant']} on {result['robot']}: |∂a/∂Hⁿ_i|", fontsize=9)
    fig.colorbar(art, ax=ax)
    fig.savefig(path, dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return str(path)
