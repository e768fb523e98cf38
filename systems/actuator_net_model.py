"""The actuator MLP of Hwangbo et al. 2019: its feature layout, torch definition and numpy inference.

Features of one joint at time t (history of H samples ``history_spacing`` apart,
most recent first):

    [e(t), e(t - s), ..., e(t - (H-1) s),  qdot(t), qdot(t - s), ..., qdot(t - (H-1) s)]

with e = q_des - q. Hwangbo et al. use H = 3, s = 0.01 s, three hidden layers of
32 softsign units; the same net is applied to every joint. Inputs are normalised
with the training set's mean/std; the output is de-normalised by a torque scale.

Torch is imported only to build, train and load the net; the LeafSystem runs the
numpy evaluator (:class:`NumpyActuatorNet`), batch 12.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

CHECKPOINT_FORMAT = "ppal_actuator_net/1"


@dataclass(frozen=True, kw_only=True)
class ActuatorNetConfig:
    history_length: int = 3
    """Samples per signal (t, t - s, t - 2 s)."""
    history_spacing: float = 0.01
    """Spacing s of the history samples, s."""
    hidden_sizes: tuple[int, ...] = (32, 32, 32)
    """Hidden layer widths (softsign activations)."""

    @property
    def num_features(self) -> int:
        return 2 * self.history_length

    def to_dict(self) -> dict:
        d = asdict(self)
        d["hidden_sizes"] = list(self.hidden_sizes)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> ActuatorNetConfig:
        return cls(history_length=int(d["history_length"]), history_spacing=float(d["history_spacing"]),
                   hidden_sizes=tuple(int(h) for h in d["hidden_sizes"]))


def features(position_errors: np.ndarray, velocities: np.ndarray) -> np.ndarray:
    """(..., H) errors and (..., H) velocities, most recent first -> (..., 2H) net inputs."""
    return np.concatenate([position_errors, velocities], axis=-1)


def _softsign(x: np.ndarray) -> np.ndarray:
    return x / (1.0 + np.abs(x))


class NumpyActuatorNet:
    """The trained MLP as numpy arrays: features (B, 2H) -> torques (B,)."""

    def __init__(self, config: ActuatorNetConfig, weights: list[np.ndarray], biases: list[np.ndarray],
                 input_mean: np.ndarray, input_std: np.ndarray, output_scale: float, metadata: dict | None = None):
        self.config = config
        self.weights = [np.asarray(w, float) for w in weights]  # (out, in), torch layout
        self.biases = [np.asarray(b, float) for b in biases]
        self.input_mean = np.asarray(input_mean, float)
        self.input_std = np.asarray(input_std, float)
        self.output_scale = float(output_scale)
        self.metadata = dict(metadata or {})
        if self.weights[0].shape[1] != config.num_features or self.input_mean.shape != (config.num_features,):
            raise ValueError(f"actuator net: expected {config.num_features} inputs, weights have {self.weights[0].shape[1]}")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        h = (np.asarray(x, float) - self.input_mean) / self.input_std
        for w, b in zip(self.weights[:-1], self.biases[:-1]):
            h = _softsign(h @ w.T + b)
        return (h @ self.weights[-1].T + self.biases[-1])[..., 0] * self.output_scale


def build_torch_module(config: ActuatorNetConfig):
    """The torch MLP (Linear + Softsign layers, one output)."""
    import torch

    layers, width = [], config.num_features
    for hidden in config.hidden_sizes:
        layers += [torch.nn.Linear(width, hidden), torch.nn.Softsign()]
        width = hidden
    layers.append(torch.nn.Linear(width, 1))
    return torch.nn.Sequential(*layers)


def save_actuator_net(path: str | Path, module, config: ActuatorNetConfig, input_mean, input_std,
                      output_scale: float, metadata: dict) -> None:
    """Write the checkpoint atomically (temp file in the same folder, then rename)."""
    import torch

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "format": CHECKPOINT_FORMAT,
        "config": config.to_dict(),
        "state_dict": {k: v.detach().clone() for k, v in module.state_dict().items()},
        "input_mean": torch.as_tensor(np.asarray(input_mean), dtype=torch.float32),
        "input_std": torch.as_tensor(np.asarray(input_std), dtype=torch.float32),
        "output_scale": float(output_scale),
        "metadata_json": json.dumps(metadata),
    }
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    torch.save(payload, tmp)
    tmp.replace(path)


def load_actuator_net(path: str | Path) -> NumpyActuatorNet:
    """Load a checkpoint written by :func:`save_actuator_net` (tensors only: weights_only=True)."""
    import torch

    payload = torch.load(Path(path), map_location="cpu", weights_only=True)
    if payload.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not an actuator-net checkpoint (format {payload.get('format')!r})")
    config = ActuatorNetConfig.from_dict(payload["config"])
    sd = payload["state_dict"]
    linear = sorted({int(k.split(".")[0]) for k in sd})
    weights = [sd[f"{i}.weight"].double().numpy() for i in linear]
    biases = [sd[f"{i}.bias"].double().numpy() for i in linear]
    return NumpyActuatorNet(config, weights, biases, payload["input_mean"].double().numpy(),
                            payload["input_std"].double().numpy(), payload["output_scale"],
                            json.loads(payload["metadata_json"]))


DEFAULT_CHECKPOINT = Path(__file__).resolve().parents[1] / "models" / "data" / "actuator_net.pt"
"""The shipped net, trained on the SEA simulator (models/actuator_sea.py)."""
