"""Train the actuator network (Hwangbo et al. 2019) on SEA-simulator data or a logged CSV.

    python -m training.train_actuator_net [--csv LOG.csv] [--out models/data/actuator_net.pt]
                                          [--seconds N] [--seed S] [--epochs E] [--json]

Without ``--csv`` the data come from ``models/actuator_sea.py`` (``--seconds`` of
logs, seeded). A CSV needs a header with the columns q_des, q, qd, tau (rad, rad,
rad/s, N m), rows ``--sample-period`` apart (default 0.01 s, the net's history
spacing or an integer fraction of it), and may have an integer ``episode``
column separating independent logs. The last 15 % of every episode is held out
for validation. Writes the checkpoint atomically and a ``.json`` sidecar beside
it (config, seed, data size, RMSEs).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from pathlib import Path

import numpy as np

from models.actuator_sea import DATASET_COLUMNS, generate_sea_dataset
from systems.actuator_net_model import DEFAULT_CHECKPOINT, ActuatorNetConfig, build_torch_module, save_actuator_net

VALIDATION_FRACTION = 0.15


def load_dataset_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Read a logged CSV; a missing column or a non-numeric cell raises ValueError naming it."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        header = [h.strip() for h in (reader.fieldnames or [])]
        missing = [c for c in DATASET_COLUMNS if c not in header]
        if missing:
            raise ValueError(f"{path}: missing column(s) {missing}; need {list(DATASET_COLUMNS)}, found {header}")
        columns = list(DATASET_COLUMNS) + (["episode"] if "episode" in header else [])
        values = {c: [] for c in columns}
        for line, row in enumerate(reader, start=2):
            row = {k.strip(): v for k, v in row.items() if k is not None}
            for c in columns:
                try:
                    values[c].append(float(row[c]))
                except (TypeError, ValueError):
                    raise ValueError(f"{path}:{line}: column {c!r} is not a number: {row.get(c)!r}") from None
    data = {c: np.asarray(v) for c, v in values.items()}
    if not all(np.all(np.isfinite(v)) for v in data.values()):
        raise ValueError(f"{path}: every value must be finite")
    if "episode" not in data:
        data["episode"] = np.zeros(len(data["tau"]))
    return data


def make_windows(data: dict[str, np.ndarray], config: ActuatorNetConfig, sample_period: float):
    """Features (N, 2H) and targets (N,) for train and validation; windows stay inside an episode."""
    stride = round(config.history_spacing / sample_period)
    if stride < 1 or abs(stride * sample_period - config.history_spacing) > 1e-9:
        raise ValueError(f"sample_period {sample_period} must divide the history spacing {config.history_spacing}")
    error = data["q_des"] - data["q"]
    span = (config.history_length - 1) * stride
    split = {"train": ([], []), "validation": ([], [])}
    episodes = data["episode"]
    boundaries = np.flatnonzero(np.diff(episodes) != 0) + 1
    for start, stop in zip(np.r_[0, boundaries], np.r_[boundaries, len(episodes)]):
        idx = np.arange(start + span, stop)
        if idx.size == 0:
            continue
        lags = idx[:, None] - stride * np.arange(config.history_length)[None, :]
        x = np.concatenate([error[lags], data["qd"][lags]], axis=1)
        y = data["tau"][idx]
        cut = round(len(idx) * (1 - VALIDATION_FRACTION))
        split["train"][0].append(x[:cut]); split["train"][1].append(y[:cut])
        split["validation"][0].append(x[cut:]); split["validation"][1].append(y[cut:])
    out = {}
    for name, (xs, ys) in split.items():
        if not xs or sum(len(y) for y in ys) == 0:
            raise ValueError(f"not enough samples for a {name} set (need more than {span + 1} rows per episode)")
        out[name] = (np.concatenate(xs), np.concatenate(ys))
    return out


def train(windows, config: ActuatorNetConfig, seed: int, epochs: int, batch_size: int = 1024):
    """Adam on the MSE of normalised torques; returns (module, mean, std, scale, rmse dict)."""
    import torch

    torch.manual_seed(seed)
    x_train, y_train = windows["train"]
    mean, std = x_train.mean(axis=0), x_train.std(axis=0) + 1e-6
    scale = float(y_train.std() + 1e-6)

    def tensors(x, y):
        return (torch.as_tensor((x - mean) / std, dtype=torch.float32),
                torch.as_tensor(y / scale, dtype=torch.float32)[:, None])

    xt, yt = tensors(x_train, y_train)
    xv, yv = tensors(*windows["validation"])
    module = build_torch_module(config)
    optimizer = torch.optim.Adam(module.parameters(), lr=3e-3)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimizer, T_max=max(1, epochs))
    generator = torch.Generator().manual_seed(seed)
    for _ in range(epochs):
        order = torch.randperm(len(xt), generator=generator)
        for i in range(0, len(xt), batch_size):
            b = order[i:i + batch_size]
            optimizer.zero_grad()
            loss = torch.nn.functional.mse_loss(module(xt[b]), yt[b])
            loss.backward()
            optimizer.step()
        schedule.step()
    with torch.no_grad():
        rmse = {name: float(torch.sqrt(torch.mean((module(x) - y) ** 2))) * scale
                for name, (x, y) in (("train", (xt, yt)), ("validation", (xv, yv)))}
    return module, mean, std, scale, rmse


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m training.train_actuator_net", description=__doc__.split("\n")[0])
    parser.add_argument("--csv", help="logged CSV with columns q_des, q, qd, tau [, episode]; default: SEA simulator")
    parser.add_argument("--out", default=str(DEFAULT_CHECKPOINT), help="checkpoint path (.pt); a .json sidecar goes beside it")
    parser.add_argument("--seconds", type=float, default=3000.0, help="seconds of simulated SEA logs (default 3000)")
    parser.add_argument("--sample-period", type=float, default=0.01, help="CSV row spacing, s (default 0.01)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--epochs", type=int, default=40)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    args = parser.parse_args(argv)

    config = ActuatorNetConfig()
    try:
        if args.csv:
            data = load_dataset_csv(args.csv)
            source, sample_period = f"csv:{args.csv}", args.sample_period
        else:
            if not args.seconds > 0:
                raise ValueError(f"--seconds: must be > 0, got {args.seconds}")
            data = generate_sea_dataset(args.seconds, seed=args.seed, sample_period=config.history_spacing)
            source, sample_period = "sea_simulator", config.history_spacing
        windows = make_windows(data, config, sample_period)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    import torch

    # A net this small trains ~30x faster on one thread than on two here (thread sync dominates).
    torch.set_num_threads(1)
    module, mean, std, scale, rmse = train(windows, config, args.seed, args.epochs)
    summary = {
        "config": config.to_dict(),
        "source": source,
        "seed": args.seed,
        "epochs": args.epochs,
        "sample_period": sample_period,
        "rows": len(data["tau"]),
        "train_samples": len(windows["train"][1]),
        "validation_samples": len(windows["validation"][1]),
        "train_rmse_nm": rmse["train"],
        "validation_rmse_nm": rmse["validation"],
        "parameters": int(sum(p.numel() for p in module.parameters())),
    }
    if not args.csv:
        summary["seconds"] = args.seconds
    out = Path(args.out)
    save_actuator_net(out, module, config, mean, std, scale, summary)
    sidecar = out.with_suffix(".json")
    tmp = sidecar.with_name(f".{sidecar.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(summary, indent=2) + "\n")
    tmp.replace(sidecar)
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"actuator net: {summary['parameters']} parameters, {summary['train_samples']} train / "
              f"{summary['validation_samples']} validation samples")
        print(f"RMSE train {rmse['train']:.3f} N m, validation {rmse['validation']:.3f} N m -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
