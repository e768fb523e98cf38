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

Variants whose networks are the same (:func:`shares_networks`: MorAL and MorAL+,
which differ only in the robots they train on) start each other's runs as they
are, with no option: a MorAL checkpoint trained on A1 starts a MorAL+ run over
the four references as a robot curriculum would.
"""

from __future__ import annotations

import torch

from systems.networks import ControllerNetworks, make_networks
from systems.policy import actor_observation_layout
from systems.variants import HEIGHTMAP_SIZE, VARIANTS
from systems.variants import variant as lookup_variant


def shares_networks(source_variant: str, target_variant: str) -> bool:
    """Whether `source_variant`'s networks are `target_variant`'s: the same actor and critic inputs
    (the variants may differ in their training robots); a variant shares its own."""
    s, t = lookup_variant(source_variant), lookup_variant(target_variant)
    return s.actor_heightmap == t.actor_heightmap and s.critic_heightmap == t.critic_heightmap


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
