"""Controller checkpoints on disk, and numpy copies of the networks for batch-1 inference.

A checkpoint is one ``torch.save`` file of plain data (loadable with
``weights_only=True``: no pickled code runs on load). Its keys:

- ``format`` (``"ppal-drake-controller"``) and ``format_version`` (1)
- ``variant``: the variant name (``systems/variants.py``)
- ``layer_sizes``: ``{"estimator" | "actor" | "critic": [input, *hidden, output]}``
- ``activation``: ``{"name": "leaky_relu", "negative_slope": 0.01}``
- ``action_std``: the 12 action stds (also inside the state dict)
- ``network_config``: the :class:`systems.networks.NetworkConfig` fields
- ``state_dict``: weights and normaliser statistics (mean, var, std, count)
- ``config``: the resolved run config (plain data), ``extra``: anything else
  plain (iteration, curriculum state, ...), ``torch_version``

Files are written atomically: a temporary file in the same directory is
fsynced and ``os.replace``d over the target, so a crash during a save leaves
the previous checkpoint (or none) and never a truncated one.

Batch-1 inference inside a LeafSystem runs on :class:`NumpyMLP` /
:class:`NumpyNormalizer` copies. The MLPs run in float32
(:data:`INFERENCE_DTYPE`): ``benchmarks/network_latency.py`` measured, on the
2-core VM, actor p50 22 us numpy float32 vs 53 us torch float32 vs 50 us numpy
float64 (the float64 weights, 2 MB, no longer fit the cache). float32 numpy
stays within 3e-7 (norm-relative) of a float64 evaluation, closer than torch's
own float32 path.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import tempfile
from pathlib import Path

import numpy as np
import torch
from torch import nn

from systems.networks import (
    LEAKY_RELU_SLOPE,
    MLP,
    ControllerNetworks,
    EmpiricalNormalizer,
    NetworkConfig,
    expected_layer_sizes,
    make_networks,
)
from systems.variants import VARIANTS

FORMAT = "ppal-drake-controller"
FORMAT_VERSION = 1
_NETWORKS = ("estimator", "actor", "critic")
INFERENCE_DTYPE = np.float32  # see the module docstring: half the latency of float64 or torch


class CheckpointError(ValueError):
    """A checkpoint file is unreadable, malformed, or does not match what was asked for."""


# --- saving -------------------------------------------------------------------------------------
def save_checkpoint(path, networks: ControllerNetworks, config: dict, extra: dict | None = None) -> Path:
    """Write `networks` with the resolved run `config` (and `extra`) to `path`, atomically."""
    path = Path(path)
    for name, value in (("config", config), ("extra", extra or {})):
        try:
            json.dumps(value)  # plain data only, so weights_only loading can read it back
        except (TypeError, ValueError) as error:
            raise CheckpointError(f"checkpoint {name} must be plain data (dict/list/str/number/bool/None): {error}")
    payload = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "variant": networks.variant_name,
        "layer_sizes": networks.layer_sizes(),
        "activation": {"name": "leaky_relu", "negative_slope": LEAKY_RELU_SLOPE},
        "action_std": networks.actor.std.detach().cpu().tolist(),
        "network_config": dataclasses.asdict(networks.config),
        "state_dict": {k: v.detach().cpu().clone() for k, v in networks.state_dict().items()},
        "config": config,
        "extra": extra or {},
        "torch_version": str(torch.__version__),  # TorchVersion is not plain data
    }
    return atomic_torch_save(payload, path)


def atomic_torch_save(payload, path) -> Path:
    """``torch.save(payload)`` to `path` atomically: a same-directory temporary file, fsynced, then
    ``os.replace``d over `path`, so a crash leaves the old file (or none), never a truncated one."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save(payload, f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; a checkpoint is an ordinary shared file
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    _fsync_directory(path.parent)  # make the rename itself durable
    return path


def _fsync_directory(directory: Path) -> None:
    with contextlib.suppress(OSError):  # not every filesystem lets a directory be opened
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


# --- loading ------------------------------------------------------------------------------------
def _read_payload(path: Path) -> dict:
    """The checkpoint's dict, with its format, version and variant checked."""
    if not Path(path).is_file():  # a CheckpointError (a ValueError), so the CLI names the file, no traceback
        raise CheckpointError(f"{path}: no such checkpoint file")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:
        raise CheckpointError(f"{path}: not a readable checkpoint ({type(error).__name__}: {error})") from error
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path}: not a {FORMAT} checkpoint")
    if payload.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(f"{path}: format version {payload.get('format_version')!r}, "
                              f"this code reads version {FORMAT_VERSION}")
    stored = payload.get("variant")
    if stored not in VARIANTS:
        raise CheckpointError(f"{path}: unknown variant {stored!r}; known variants: {', '.join(VARIANTS)}")
    return payload


def checkpoint_variant(path) -> str:
    """The variant a checkpoint was trained as (format checked, networks not built)."""
    return _read_payload(Path(path))["variant"]


def checkpoint_time_step(path) -> float | None:
    """The physics step (s) a checkpoint's controller trained at, its config's
    ``env.simulation.time_step``; None where its config does not record one (a checkpoint saved
    outside a training run). `ppal simulate`, `ppal evaluate` and `ppal export --evaluate` run a
    controller at this step unless told otherwise: a gait can depend on it (the 5 ms gaits of
    benchmarks/time_step_convergence.py do not walk at 1 ms)."""
    config = _read_payload(Path(path)).get("config") or {}
    step = ((config.get("env") or {}).get("simulation") or {}).get("time_step")
    return None if step is None else float(step)


def load_checkpoint(path, expected_variant: str | None = None) -> tuple[ControllerNetworks, dict, dict]:
    """(networks in eval mode, config, extra) from `path`; refuses a checkpoint that does not fit.

    Refused, with a message naming what differs: a variant other than
    `expected_variant`, layer sizes other than the variant implies, another
    activation, or tensors whose names or shapes do not match the networks.
    """
    path = Path(path)
    payload = _read_payload(path)
    stored = payload["variant"]
    stored_sizes = payload.get("layer_sizes", {})
    if expected_variant is not None and expected_variant != stored:
        differences = describe_size_differences(stored_sizes, expected_layer_sizes(expected_variant))
        raise CheckpointError(f"{path}: checkpoint variant {stored!r} but {expected_variant!r} was asked for"
                              + "".join(f"; {d}" for d in differences))
    differences = describe_size_differences(stored_sizes, expected_layer_sizes(stored))
    if differences:
        raise CheckpointError(f"{path}: layer sizes differ from what variant {stored!r} implies: "
                              + "; ".join(differences))
    activation = payload.get("activation")
    if activation != {"name": "leaky_relu", "negative_slope": LEAKY_RELU_SLOPE}:
        raise CheckpointError(f"{path}: activation {activation!r}, these networks use leaky_relu "
                              f"with negative_slope {LEAKY_RELU_SLOPE}")
    try:
        network_config = NetworkConfig(**payload.get("network_config", {}))
    except TypeError as error:
        raise CheckpointError(f"{path}: bad network_config: {error}") from error

    networks = make_networks(stored, seed=0, config=network_config)
    state = payload.get("state_dict", {})
    differences = _describe_state_differences(state, networks.state_dict())
    if differences:
        raise CheckpointError(f"{path}: tensors do not match variant {stored!r}: " + "; ".join(differences))
    networks.load_state_dict(state, strict=True)
    networks.eval()  # frozen normalisers: a trainer that resumes calls train() itself
    return networks, payload.get("config", {}), payload.get("extra", {})


def describe_size_differences(stored: dict, expected: dict) -> list[str]:
    """Human-readable differences, as 'actor input 77 vs 185' (stored vs expected)."""
    out = []
    for net in _NETWORKS:
        s, e = stored.get(net), expected[net]
        if not isinstance(s, (list, tuple)) or len(s) < 2:
            out.append(f"{net} sizes missing")
            continue
        s = [int(x) for x in s]
        for part, a, b in (("input", s[0], e[0]), ("hidden", s[1:-1], e[1:-1]), ("output", s[-1], e[-1])):
            if a != b:
                out.append(f"{net} {part} {a} vs {b}")
    return out


def _describe_state_differences(state: dict, reference: dict) -> list[str]:
    out = [f"missing tensor {k}" for k in reference if k not in state]
    out += [f"unexpected tensor {k}" for k in state if k not in reference]
    for k, ref in reference.items():
        t = state.get(k)
        if t is not None and (not isinstance(t, torch.Tensor) or tuple(t.shape) != tuple(ref.shape)):
            shape = tuple(t.shape) if isinstance(t, torch.Tensor) else type(t).__name__
            out.append(f"{k} shape {shape} vs {tuple(ref.shape)}")
    return out


# --- numpy inference ----------------------------------------------------------------------------
class NumpyMLP:
    """A frozen numpy copy of an :class:`MLP` for fast batch-1 inference (or (N, in) batches)."""

    def __init__(self, weights: list[np.ndarray], biases: list[np.ndarray], negative_slope: float):
        self.weights = weights  # (out, in), C-contiguous: W @ x is one row-major gemv
        self.biases = biases
        self.negative_slope = float(negative_slope)
        self.dtype = weights[0].dtype

    @classmethod
    def from_torch(cls, mlp: MLP, dtype=np.float64) -> NumpyMLP:
        slopes = {_negative_slope(a) for a in mlp.activations()}
        if len(slopes) > 1:
            raise ValueError(f"NumpyMLP needs one activation throughout, got slopes {sorted(slopes)}")
        linear = mlp.linear_layers()
        weights = [np.ascontiguousarray(l.weight.detach().cpu().numpy(), dtype=dtype) for l in linear]
        biases = [np.ascontiguousarray(l.bias.detach().cpu().numpy(), dtype=dtype) for l in linear]
        return cls(weights, biases, slopes.pop() if slopes else 0.0)

    @property
    def input_size(self) -> int:
        return self.weights[0].shape[1]

    @property
    def output_size(self) -> int:
        return self.weights[-1].shape[0]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        h = np.asarray(x, dtype=self.dtype)
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            h = h @ w.T + b if h.ndim > 1 else w @ h + b
            if i < last:
                # max(h, s h) is leaky ReLU for 0 <= s <= 1, without a boolean mask.
                h = np.maximum(h, self.negative_slope * h)
        return h


def _negative_slope(activation: nn.Module) -> float:
    if isinstance(activation, nn.LeakyReLU):
        if not 0.0 <= activation.negative_slope <= 1.0:
            raise ValueError(f"NumpyMLP supports leaky ReLU slopes in [0, 1], got {activation.negative_slope}")
        return float(activation.negative_slope)
    if isinstance(activation, nn.ReLU):
        return 0.0
    raise ValueError(f"NumpyMLP supports LeakyReLU and ReLU, not {type(activation).__name__}")


class NumpyNormalizer:
    """A frozen numpy copy of an :class:`EmpiricalNormalizer`: (x - mean) / (std + epsilon), clipped."""

    def __init__(self, mean: np.ndarray, std: np.ndarray, epsilon: float, clip: float | None):
        self.mean = mean
        self.denominator = std + epsilon
        self.clip = clip

    @classmethod
    def from_torch(cls, normalizer: EmpiricalNormalizer, dtype=np.float64) -> NumpyNormalizer:
        def array(t):
            return np.ascontiguousarray(t.detach().cpu().numpy(), dtype=dtype)

        return cls(array(normalizer.mean), array(normalizer.std), normalizer.epsilon, normalizer.clip)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        y = (np.asarray(x, dtype=self.mean.dtype) - self.mean) / self.denominator
        return y if self.clip is None else np.clip(y, -self.clip, self.clip)
