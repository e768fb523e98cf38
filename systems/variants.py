"""The four controller architectures the paper compares, and their observation sizes.

==============  ==========================  =============  ==============
variant         references                  actor input    critic input
==============  ==========================  =============  ==============
``moral``       A1 only                     blind (77)     perceptive H (221)
``moral_blind`` A1, Aliengo, ANYmal B, C    blind (77)     blind (113)
``moral_plus``  A1, Aliengo, ANYmal B, C    blind (77)     perceptive H (221)
``ppal``        A1, Aliengo, ANYmal B, C    noisy Hn (185) perceptive H (221)
==============  ==========================  =============  ==============

Actor input o^a = v* (3), o^h (45), q^n (12), [Hn (108)], o_m* (17).
Critic input o^v = v (3), o^h (45), q^n (12), o_m (17), foot contacts (4), foot
friction (4), foot heights in base frame (4), k_PD (24), [H (108)].
Estimator input o^H = 6 x o^h (270) -> v* (3) + o_m* (17).
"""

from __future__ import annotations

from dataclasses import dataclass

PROPRIO_OBS_SIZE = 45  # o^h
HISTORY_LENGTH = 6
HISTORY_OBS_SIZE = HISTORY_LENGTH * PROPRIO_OBS_SIZE  # o^H = 270
HEIGHTMAP_SIZE = 108  # 12 x 9
DESCRIPTOR_SIZE = 17
VELOCITY_SIZE = 3
ACTION_SIZE = 12
ACTION_SCALE = 0.6  # q_des = q^n + 0.6 a
ESTIMATOR_OUTPUT_SIZE = VELOCITY_SIZE + DESCRIPTOR_SIZE  # 20
PRIVILEGED_EXTRA_SIZE = 4 + 4 + 4 + 24  # contacts, friction, foot heights, k_PD


@dataclass(frozen=True)
class Variant:
    name: str
    references: tuple[str, ...]
    actor_heightmap: bool  # actor reads the noisy scan Hn
    critic_heightmap: bool  # critic reads the noise-free scan H

    @property
    def actor_obs_size(self) -> int:
        return VELOCITY_SIZE + PROPRIO_OBS_SIZE + ACTION_SIZE + DESCRIPTOR_SIZE + (
            HEIGHTMAP_SIZE if self.actor_heightmap else 0)

    @property
    def critic_obs_size(self) -> int:
        return VELOCITY_SIZE + PROPRIO_OBS_SIZE + ACTION_SIZE + DESCRIPTOR_SIZE + PRIVILEGED_EXTRA_SIZE + (
            HEIGHTMAP_SIZE if self.critic_heightmap else 0)


_FOUR = ("a1", "aliengo", "anymal_b", "anymal_c")
VARIANTS: dict[str, Variant] = {
    v.name: v
    for v in (
        Variant("moral", ("a1",), actor_heightmap=False, critic_heightmap=True),
        Variant("moral_blind", _FOUR, actor_heightmap=False, critic_heightmap=False),
        Variant("moral_plus", _FOUR, actor_heightmap=False, critic_heightmap=True),
        Variant("ppal", _FOUR, actor_heightmap=True, critic_heightmap=True),
    )
}


def variant(name: str) -> Variant:
    if name not in VARIANTS:
        raise KeyError(f"unknown variant {name!r}; known variants: {', '.join(VARIANTS)}")
    return VARIANTS[name]
