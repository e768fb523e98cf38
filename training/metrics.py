"""Progress metrics the runner derives from a batch of rollouts, beyond the losses and reward terms.

- ``tracking/planar_speed_ratio``, ``tracking/yaw_rate_ratio`` (:func:`speed_ratios`): how much of
  the commanded motion is achieved; the number that says a policy walks.
  Also per reference robot (``.../<robot>``, :func:`robot_groups`) and, on two terrain kinds or more,
  per kind (``.../<kind>``, :func:`terrain_groups`).
- ``estimator/velocity_rmse_{x,y,z}`` (:func:`estimator_errors`): how far the v* the actor read was
  from the true base velocity; the actor's only velocity feedback.
- ``reward/alive_return`` (:func:`alive_return`): what staying alive is worth at the current
  per-step reward, against the one-off termination penalty.
- ``policy/action_std`` and, for an actor that reads the scan (ppal), ``policy/scan_weight_rms`` /
  ``policy/other_weight_rms`` (:func:`network_stats`): whether the actor reads its scan at all.
"""

import math

import torch

from training.controller_policy import CRITIC_VELOCITY

MIN_RATIO_COMMAND = 0.1
"""Commands (m/s or rad/s) below this are left out of the speed ratios: their ratio is noise."""


def speed_ratios(actor: torch.Tensor, critic: torch.Tensor, variant_name: str,
                 groups: dict[str, torch.Tensor] | None = None) -> dict:
    """How much of the commanded motion the robots achieve, unconfounded by which commands were drawn.

    ``tracking/planar_speed_ratio``: mean of (v_xy . c_xy) / |c_xy|^2 over steps whose planar command
    is at least MIN_RATIO_COMMAND; ``tracking/yaw_rate_ratio``: mean of omega_z c_omega / c_omega^2
    likewise. 0 for a robot that stands still, 1 for perfect tracking. The command and omega_B come from
    o^h in the actor observation, the true base velocity from the critic's. ``groups`` (name -> bool
    mask of the leading dimensions, e.g. the steps of each reference robot) adds both ratios per group,
    ``tracking/planar_speed_ratio/<name>``."""
    from systems.observation_history import OBS_ANGULAR_VELOCITY, OBS_COMMAND
    from systems.policy import actor_observation_layout

    o = actor_observation_layout(variant_name)["observation"].start
    command = actor[..., o + OBS_COMMAND.start:o + OBS_COMMAND.stop].reshape(-1, 3)
    omega = actor[..., o + OBS_ANGULAR_VELOCITY.start:o + OBS_ANGULAR_VELOCITY.stop].reshape(-1, 3)
    v = critic[..., CRITIC_VELOCITY].reshape(-1, 3)
    out = {}
    planar = command[:, :2].norm(dim=1)
    for suffix, rows in [("", None)] + [(f"/{name}", mask.reshape(-1)) for name, mask in (groups or {}).items()]:
        keep = planar >= MIN_RATIO_COMMAND
        keep = keep if rows is None else keep & rows
        if keep.any():
            out["tracking/planar_speed_ratio" + suffix] = float(
                ((v[keep, :2] * command[keep, :2]).sum(1) / planar[keep] ** 2).mean())
        keep = command[:, 2].abs() >= MIN_RATIO_COMMAND
        keep = keep if rows is None else keep & rows
        if keep.any():
            out["tracking/yaw_rate_ratio" + suffix] = float((omega[keep, 2] / command[keep, 2]).mean())
    return out


def estimator_errors(actor: torch.Tensor, critic: torch.Tensor, variant_name: str) -> dict:
    """RMS error of the velocity estimate v* the actor read (its o^a) against the true base velocity
    v (o^v) over every step of the batch, per base-frame axis, m/s."""
    from systems.policy import actor_observation_layout

    estimate = actor[..., actor_observation_layout(variant_name)["velocity_estimate"]].reshape(-1, 3)
    rmse = (estimate - critic[..., CRITIC_VELOCITY].reshape(-1, 3)).pow(2).mean(0).sqrt()
    return {f"estimator/velocity_rmse_{axis}": float(e) for axis, e in zip("xyz", rmse)}


def robot_groups(robot_ids: torch.Tensor, snapshot: dict) -> dict[str, torch.Tensor]:
    """Reference robot -> mask of the steps whose robot configuration (id) belongs to it, from a
    curriculum snapshot: the groups of the per-robot speed ratios (which of them has started to walk)."""
    return {robot: torch.isin(robot_ids, torch.tensor([i for i, _ in configs]))
            for robot, configs in snapshot["robots"].items()}


def terrain_groups(terrain_ids: torch.Tensor, snapshot: dict) -> dict[str, torch.Tensor]:
    """Terrain kind -> mask of the steps whose terrain configuration (id) is of that kind, from a
    curriculum snapshot, when it draws two kinds or more (none for one: the batch's own ratio): the groups
    of the per-kind speed ratios, which say whether a controller is slow everywhere or only off flat
    ground. Terrain ids are unique over robots and kinds (training/curriculum/terrains.py)."""
    kinds: dict[str, list[int]] = {}
    for per_kind in snapshot["terrains"].values():
        for kind, configs in per_kind.items():
            kinds.setdefault(kind, []).extend(int(i) for i, _ in configs)
    if len(kinds) < 2:
        return {}
    return {kind: torch.isin(terrain_ids, torch.tensor(ids)) for kind, ids in kinds.items()}


def alive_return(reward_per_step: float, gamma: float) -> float:
    """The discounted return of staying alive forever at `reward_per_step`: r / (1 - gamma).

    Compared with the one-off termination penalty (-0.2): when it is lower, ending the episode early
    is the better deal for the policy. That happens with the per-step reward unclipped
    (``rewards.only_positive_rewards: false``) once the penalties outweigh the tracking terms; the
    exploration noise alone costs action smoothness, joint acceleration and foot slip. Seen in
    training: with action std 0.4 and k_c 0.6, -0.004 per step (alive return -1.5) and 80-90 % of
    episodes ending in a fall within 50 iterations.
    """
    return float(reward_per_step) / (1.0 - float(gamma)) if gamma < 1 else math.copysign(math.inf, reward_per_step)


def network_stats(networks, variant_name: str) -> dict:
    """The action noise, and for an actor that reads the noisy scan Hn (ppal) the rms of its first layer's
    weights on the Hn inputs against those on every other input (both normalised, so the two compare):
    a warm start by ``runner.init_widen_actor`` begins with the Hn weights at 0, and weights whose gradient
    is only noise drift about lr x sqrt(minibatch steps) (docs/training.md, "On terrain"): growth well
    beyond that drift is the actor learning to read its scan."""
    from systems.policy import actor_observation_layout

    out = {"policy/action_std": float(networks.actor.noise_std().mean())}
    scan = actor_observation_layout(variant_name).get("heightmap_noisy")
    if scan is not None:
        weight = networks.actor.mlp.linear_layers()[0].weight.detach()
        others = torch.ones(weight.shape[1], dtype=torch.bool)
        others[scan] = False
        out["policy/scan_weight_rms"] = float(weight[:, scan].pow(2).mean().sqrt())
        out["policy/other_weight_rms"] = float(weight[:, others].pow(2).mean().sqrt())
    return out
