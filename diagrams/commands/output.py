"""Shared output helpers for subcommands: `--json` prints one object and nothing else."""

from __future__ import annotations

import json
import math
import sys

import numpy as np


def to_plain(value):
    """JSON-ready data: numpy scalars and arrays become Python numbers and lists, NaN and inf
    become None (strict JSON has no NaN), dict keys become strings."""
    if isinstance(value, dict):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist())
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def emit(result: dict, as_json: bool, human: str) -> None:
    """Print `result` as one JSON object (stdout) with --json, else the human text."""
    if as_json:
        sys.stdout.write(json.dumps(to_plain(result)) + "\n")
    else:
        print(human)


def comma_names(text: str) -> list[str]:
    """The names of a comma-separated flag value (`--robots a1,anymal_c`), blanks dropped."""
    return [v.strip() for v in text.split(",") if v.strip()]


def comma_floats(text: str) -> list[float]:
    """The numbers of a comma-separated flag value (`--payloads 0,6`), blanks dropped."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"expected comma-separated numbers, got {text!r}") from None


def add_json_flag(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout and nothing else")
