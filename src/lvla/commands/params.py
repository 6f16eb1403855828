"""`lvla params check|apply`: validate params files and apply profiles."""

from __future__ import annotations

import argparse
from pathlib import Path

from lvla import config


def _params_check(args: argparse.Namespace) -> int:
    base = Path(args.base)
    target = Path(args.file) if args.file else base
    overlay = None if target.resolve() == base.resolve() else target
    params = config.load(base, overlay)
    shown = f"{base} + {overlay}" if overlay else str(base)
    print(f"{shown}: valid ({len(type(params).model_fields)} sections)")
    return 0


def _params_apply(args: argparse.Namespace) -> int:
    """Merge a profile onto the base file and write the result over it (validated first)."""
    from lvla.artifacts import atomic_path

    base, overlay = Path(args.base), Path(args.profile)
    merged = config.merge(config.read_yaml(base) or {}, config.read_yaml(overlay) or {})
    params = config.validate(merged, f"{base} + {overlay}")
    header = f"# {base} with profile {overlay} applied by `lvla params apply` (validated).\n"
    with atomic_path(base) as tmp:
        tmp.write_text(header + config.dump(params))
    print(f"{base}: profile {overlay} applied")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> None:
    params = sub.add_parser("params", help="validate params files and apply profiles").add_subparsers(
        dest="action", required=True
    )
    check = params.add_parser("check", help="validate params.yaml, or a profile overlaid on it")
    check.add_argument("file", nargs="?", help="params file or profile overlay (default: the base file)")
    check.add_argument("--base", default="params.yaml")
    check.set_defaults(func=_params_check)
    apply = params.add_parser("apply", help="merge a profile into params.yaml (rewrites it)")
    apply.add_argument("profile", help="e.g. profiles/tiny.yaml")
    apply.add_argument("--base", default="params.yaml")
    apply.set_defaults(func=_params_apply)
