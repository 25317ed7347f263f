"""The ``pipeline`` console script: thin, parses flags and calls the library API.

Verbs are discovered from :mod:`animallift.commands`; every :class:`AnimalLiftError` becomes one line on
stderr and exit code 2.
"""
from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from animallift import __version__
from animallift.errors import AnimalLiftError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pipeline", description="AnimalLift: photo of a quadruped -> rigged USD asset")
    parser.add_argument("--version", action="version", version=f"animallift {__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB")
    import animallift.commands as commands

    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"animallift.commands.{info.name}")
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 1
    try:
        return int(args.func(args) or 0)
    except AnimalLiftError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
