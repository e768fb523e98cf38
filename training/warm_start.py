"""Start a perceptive actor from a blind one: PPAL's networks from MorAL+ (or MorAL) networks.

The variants differ only in the actor's input (``systems/variants.py``): PPAL's
o^a = v* (3), o^h (45), q^n (12), **Hn (108)**, o_m* (17) against the blind
v*, o^h, q^n, o_m* (77). MorAL+ and MorAL already have PPAL's estimator and
critic (the critic reads the noise-free scan H). So a blind checkpoint becomes
PPAL's networks by widening the actor's first layer, function-preserving as in
Net2Net (Chen et al., 2016):

- the weights of the 108 new Hn inputs are zero, every other weight and bias is
  the blind actor's: the widened actor computes the blind actor's action exactly,
  whatever the scan, and PPO starts from a controller that already walks. The
  new weights still get gradients (d loss / d W_Hn = delta x_Hn^T, nonzero), so
  the actor learns to use the scan from its first update;
- the Hn entries of the actor's normaliser start from the critic's statistics of
  H (the same 12 x 9 heights, without the sensor noise), with the actor
  normaliser's sample count, so the new inputs are normalised sensibly from the
  first step instead of dividing raw heights by a std of 1;
- estimator, critic and their normalisers are copied unchanged.

Only blind-actor, perceptive-critic sources qualify: a blind critic
(MorAL_blind) has no statistics of H to start the new inputs from.

A critic of another input (MorAL_blind's reads no scan) cannot be carried over
this way: with ``runner.init_fresh_critic`` a run takes only the actor, the
estimator and their normalisers (:func:`copy_actor_and_estimator`; any variant
with the same actor input: MorAL+ or MorAL for MorAL_blind) and keeps its own
freshly initialised critic, which ``runner.critic_warmup_iterations`` fits
before it steers the actor. Two terrain stages from one flat checkpoint that
differ only in the critic are then the paper's critic ablation with everything
else held equal.

Variants whose networks are the same (:func:`shares_networks`: MorAL and MorAL+,
which differ only in the robots they train on) start each other's runs as they
are, with no option: a MorAL checkpoint trained on A1 starts a MorAL+ run over
the four references as a robot curriculum would.
"""

from __future__ import annotations

from pathlib import Path

import torch

from systems.checkpoint import checkpoint_variant, load_checkpoint
from systems.networks import ControllerNetworks, make_networks
from systems.policy import actor_observation_layout
from systems.variants import HEIGHTMAP_SIZE, VARIANTS
from systems.variants import variant as lookup_variant


def shares_networks(source_variant: str, target_variant: str) -> bool:
    """Whether `source_variant`'s networks are `target_variant`'s: the same actor and critic inputs
    (the variants may differ in their training robots); a variant shares its own."""
    s, t = lookup_variant(source_variant), lookup_variant(target_variant)
    return s.actor_heightmap == t.actor_heightmap and s.critic_heightmap == t.critic_heightmap


def shares_actor(source_variant: str, target_variant: str) -> bool:
    """Whether `source_variant`'s actor and estimator read `target_variant`'s inputs (the critics may differ)."""
    return lookup_variant(source_variant).actor_heightmap == lookup_variant(target_variant).actor_heightmap


def copy_actor_and_estimator(source: ControllerNetworks, target: ControllerNetworks) -> None:
    """Load `source`'s actor (action std included), estimator and their normalisers into `target`,
    leaving `target`'s critic and critic normaliser as they are; raises ValueError naming the variants
    where the actors' inputs differ."""
    if not shares_actor(source.variant_name, target.variant_name):
        allowed = ", ".join(f"{s} -> {t}" for s in VARIANTS for t in VARIANTS if s != t and shares_actor(s, t))
        raise ValueError(f"runner.init_fresh_critic: {source.variant_name!r} actors read another input than "
                         f"{target.variant_name!r} actors; it applies between variants with the same actor: {allowed}")
    for name in ("actor", "estimator", "actor_normalizer", "estimator_normalizer"):
        getattr(target, name).load_state_dict(getattr(source, name).state_dict())


def can_widen(source_variant: str, target_variant: str) -> bool:
    """Whether :func:`widen_actor_for_heightmap` turns `source_variant` networks into `target_variant`'s."""
    s, t = lookup_variant(source_variant), lookup_variant(target_variant)
    return (not s.actor_heightmap and t.actor_heightmap and s.critic_heightmap and t.critic_heightmap
            and s.critic_obs_size == t.critic_obs_size)


def widen_actor_for_heightmap(source: ControllerNetworks, target_variant: str) -> ControllerNetworks:
    """`target_variant`'s networks (in train mode) holding `source`'s, the actor widened for Hn (module
    docstring); raises ValueError naming the variants where the widening does not apply."""
    if not can_widen(source.variant_name, target_variant):
        allowed = ", ".join(f"{s} -> {t}" for s in VARIANTS for t in VARIANTS if can_widen(s, t))
        raise ValueError(f"runner.init_widen_actor: cannot widen {source.variant_name!r} networks into "
                         f"{target_variant!r}; it applies to a blind actor with a perceptive critic: {allowed}")
    target = make_networks(target_variant, seed=0, config=source.config)
    for name in ("estimator", "critic", "estimator_normalizer", "critic_normalizer"):
        getattr(target, name).load_state_dict(getattr(source, name).state_dict())

    # Where each of the blind actor's inputs sits in the widened input (the layouts share every name but Hn's).
    source_layout = actor_observation_layout(source.variant_name)
    target_layout = actor_observation_layout(target_variant)
    blind = [i for name in source_layout for i in range(target_layout[name].start, target_layout[name].stop)]
    scan = target_layout["heightmap_noisy"]
    critic_scan = slice(source.critic.mlp.input_size - HEIGHTMAP_SIZE, source.critic.mlp.input_size)
    src_layers, dst_layers = source.actor.mlp.linear_layers(), target.actor.mlp.linear_layers()
    with torch.no_grad():
        first_src, first_dst = src_layers[0], dst_layers[0]
        first_dst.weight.zero_()
        first_dst.weight[:, blind] = first_src.weight
        first_dst.bias.copy_(first_src.bias)
        for s, d in zip(src_layers[1:], dst_layers[1:]):
            d.load_state_dict(s.state_dict())
        target.actor.std.copy_(source.actor.std)
        target.actor.std.requires_grad_(source.actor.std.requires_grad)

        a_src, a_dst, c_src = source.actor_normalizer, target.actor_normalizer, source.critic_normalizer
        for buffer in ("mean", "var", "std"):
            dst = getattr(a_dst, buffer)
            dst[blind] = getattr(a_src, buffer)
            dst[scan] = getattr(c_src, buffer)[critic_scan]
        a_dst.count.copy_(a_src.count)
    target.train()
    return target


def initialise_from_checkpoint(networks: ControllerNetworks, path, runner, log) -> None:
    """Load a new run's `networks` from the model checkpoint `path` as `runner` (RunnerConfig) says:
    the actor and estimator only (init_fresh_critic), the blind actor widened (init_widen_actor), or
    the whole networks of the same or a network-sharing variant; any other variant is refused. The
    action std is then the run's runner.action_std."""
    if not Path(path).is_file():
        raise ValueError(f"runner.init_checkpoint: no such file {path}")
    variant, stored = networks.variant_name, checkpoint_variant(path)
    if runner.init_fresh_critic:
        copy_actor_and_estimator(load_checkpoint(path)[0], networks)
        log(f"{stored} actor and estimator start this {variant} run; its critic is fresh")
    elif stored != variant and runner.init_widen_actor:
        networks.load_state_dict(widen_actor_for_heightmap(load_checkpoint(path)[0], variant).state_dict())
        log(f"{stored} actor widened to {variant}'s: Hn weights zero, normaliser from the critic's H")
    else:
        source = load_checkpoint(path, stored if shares_networks(stored, variant) else variant)[0]
        networks.load_state_dict(source.state_dict())
        if stored != variant:
            log(f"{stored} networks start this {variant} run (the same networks; the training robots differ)")
    # Exploration is this run's choice: the action std starts at runner.action_std, not the checkpoint's.
    previous = float(networks.actor.std.detach().mean())
    with torch.no_grad():
        networks.actor.std.fill_(runner.action_std)
    networks.train()
    log(f"networks initialised from {path} (action std {previous:g} -> {runner.action_std:g})")
