"""The `lvla` command: params checks, profiles, benchmarks, diagnostics, figures, experiments, timings and the
demo. Each command group is a module of :mod:`lvla.commands` that registers its own sub-commands."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from lvla.commands import bench, demo, diagnose, experiments, figure, params, timings
from lvla.errors import LvlaError

GROUPS = (params, bench, figure, diagnose, experiments, demo, timings)  # in `lvla --help` order


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="lvla", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    for group in GROUPS:
        group.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except LvlaError as err:  # its message says what is wrong and how to fix it: no traceback
        print(err, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
