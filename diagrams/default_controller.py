"""Which controller networks a command runs when none is named: one rule for `ppal simulate` and `ppal deploy`.

Order: an explicit ``--checkpoint``; else the shipped ``checkpoints/<variant>/policy.pt``
of the repository when it exists; else freshly initialised (untrained) networks of
the seed, with a warning on stderr, so nobody mistakes them for a trained policy.
"""

from __future__ import annotations

import sys
from pathlib import Path

DEFAULT_VARIANT = "moral_plus"  # blind actor: deploys without a height scanner
CHECKPOINTS_DIR = Path(__file__).resolve().parents[1] / "checkpoints"


TERRAIN_SUFFIX = "_terrain"
"""A variant's controller trained on the terrain mix ships beside its flat one, in
``checkpoints/<variant>_terrain/``; the flat ``checkpoints/<variant>/`` stays the default, because it
tracks the demo's commands best on the flat ground the demo walks on (docs/training.md)."""

POSE_SUFFIX = "_pose"
"""A variant's controller trained with the stand pose randomised (``robot_curriculum.sampling.nominal_hfe``
/ ``nominal_kfe``, for robots that stand unlike the training references, such as the unseen Laikago)
ships beside its flat one, in ``checkpoints/<variant>_pose/``; it is not the default, because it does a
little worse than the flat one on the training references (docs/training.md)."""

SHIPPED_SUFFIXES = ("", TERRAIN_SUFFIX, POSE_SUFFIX)
"""The directories a variant's shipped controllers may have, ``checkpoints/<variant><suffix>/``, in the
order `ppal compare` lists them."""


def shipped_checkpoint(variant_name: str) -> Path:
    return CHECKPOINTS_DIR / variant_name / "policy.pt"


def resolved_checkpoint(variant_name: str, checkpoint=None, use_shipped: bool = True):
    """The checkpoint the rule picks: `checkpoint`, else the shipped one where it exists (and
    `use_shipped`), else None (fresh networks)."""
    if checkpoint is None and use_shipped and shipped_checkpoint(variant_name).exists():
        return shipped_checkpoint(variant_name)
    return checkpoint


def trained_time_step(checkpoint=None) -> float:
    """The physics step (s) to run `checkpoint`'s controller at: the one it trained at (its config's
    env.simulation.time_step), else SimulationConfig's default (no checkpoint, or one that records none).
    One rule for `ppal simulate`, `ppal evaluate` and `ppal export --evaluate`."""
    from diagrams.simulation import SimulationConfig
    from systems.checkpoint import checkpoint_time_step

    step = checkpoint_time_step(checkpoint) if checkpoint is not None else None
    return SimulationConfig().time_step if step is None else step


def resolve_networks(variant_name: str, checkpoint=None, seed: int = 0, command: str = "ppal",
                     use_shipped: bool = True):
    """(networks, description) for `variant_name`: see the module docstring for the order.

    `use_shipped=False` skips the shipped checkpoint (`ppal simulate --variant` without
    `--checkpoint` keeps meaning "fresh networks of --seed").
    """
    from systems.checkpoint import load_checkpoint
    from systems.networks import make_networks
    from systems.variants import variant

    variant(variant_name)  # unknown names list the known ones
    checkpoint = resolved_checkpoint(variant_name, checkpoint, use_shipped)
    if checkpoint is None:
        print(f"{command}: no --checkpoint: {variant_name} runs freshly initialised (untrained) networks "
              f"(seed {seed})", file=sys.stderr)
        return make_networks(variant_name, seed), f"{variant_name}_untrained"
    networks, _, _ = load_checkpoint(checkpoint, expected_variant=variant_name)
    return networks, f"{variant_name}:{checkpoint}"
