"""Shared output helpers for subcommands: `--json` prints one object and nothing else."""

from __future__ import annotations

import json
import sys

import numpy as np


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


def emit(result: dict, as_json: bool, human: str) -> None:
    """Print `result` as one JSON object (stdout) with --json, else the human text."""
    if as_json:
        sys.stdout.write(json.dumps(_plain(result)) + "\n")
    else:
        print(human)


def add_json_flag(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout and nothing else")
