"""`ppal`: the command line of PPAL-Drake.

Subcommands are registered through the ``ppal.commands`` entry-point group
(see pyproject.toml); each entry is a ``register(subparsers)`` function that
adds its parser and sets ``func``. So each layer owns its commands and this
dispatcher imports none of them directly. Every subcommand takes ``--json``
(one JSON object on stdout, nothing else there) and ``--help``.
"""

from __future__ import annotations

import argparse
import sys
from importlib.metadata import entry_points


class UserError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ppal", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for ep in sorted(entry_points(group="ppal.commands"), key=lambda e: e.name):
        try:
            register = ep.load()
        except ImportError as error:
            # One broken layer must not take the other commands down with it; say so, loudly.
            print(f"ppal: command {ep.name!r} is unavailable ({ep.value}: {error})", file=sys.stderr)
            continue
        register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return int(args.func(args) or 0)
    except (UserError, KeyError, ValueError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"ppal {args.command}: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
