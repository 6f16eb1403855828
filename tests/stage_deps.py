"""The static import graph of the stage scripts: which files of `src/lvla` and `pipeline/` a stage runs.

A stage's code is its script plus the transitive closure of the project modules it imports, found by
reading the source (``ast``), imports inside functions included: a module imported lazily still runs
when the stage calls that function. Package ``__init__`` files are followed like any module (they run
on import) but are not deps themselves, since they hold only a docstring (checked by a test);
:data:`RESULT_NEUTRAL` modules are not followed, so what only they import is not the stage's.

``python tests/stage_deps.py`` prints every stage's code deps, to paste into dvc.yaml.
"""

from __future__ import annotations

import ast
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
PIPELINE = ROOT / "pipeline"

# Modules that run in a stage but change none of its outputs, each with the test that shows it.
RESULT_NEUTRAL = {
    "src/lvla/config.py": "tests/test_config.py::test_loaded_params_are_the_file_values_unchanged "
    "(no defaults, no transformed value: a stage sees exactly params.yaml, which DVC tracks)",
    "src/lvla/tracking.py": "tests/test_tracking.py::test_stage_outputs_do_not_depend_on_tracking "
    "(a stage writes the same bytes with tracking on and off)",
    "src/lvla/parallel.py": "tests/e2e/test_reliability.py::test_data_stages_are_byte_identical_across_runs_runners_"
    "workers_and_dask (the same bytes for every runner and worker count)",
    "src/lvla/prefect_server.py": "tests/e2e/test_reliability.py::test_data_stages_are_byte_identical_across_runs_"
    "runners_workers_and_dask (the Prefect server only hosts the fan-out's flow runs)",
}


def module_file(name: str) -> Path | None:
    """The file of a dotted ``lvla`` module or package, or None when ``name`` is not one (an attribute)."""
    path = SRC.joinpath(*name.split("."))
    if (path / "__init__.py").is_file():
        return path / "__init__.py"
    if path.with_suffix(".py").is_file():
        return path.with_suffix(".py")
    return None


def _runtime_nodes(tree: ast.AST) -> list[ast.AST]:
    """Every node of ``tree`` outside ``if TYPE_CHECKING:`` blocks (imports for annotations never run)."""
    out, todo = [], [tree]
    while todo:
        node = todo.pop()
        out.append(node)
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            todo.extend(node.orelse)
            continue
        todo.extend(ast.iter_child_nodes(node))
    return out


def _imported_names(path: Path) -> set[str]:
    """Every dotted name an import statement of ``path`` mentions (``from a import b`` gives a and a.b)."""
    names: set[str] = set()
    for node in _runtime_nodes(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                raise AssertionError(f"{path}: relative import; the import graph expects absolute imports")
            names.add(node.module or "")
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def _files_of(name: str) -> list[Path]:
    """The files importing ``name`` runs: each package ``__init__`` on the way, then the module itself."""
    if name == "_common":  # the stage scripts put pipeline/ on sys.path
        return [PIPELINE / "_common.py"]
    if name.split(".")[0] != "lvla":
        return []
    parts, out = name.split("."), []
    for i in range(1, len(parts) + 1):
        found = module_file(".".join(parts[:i]))
        if found is None:
            break
        out.append(found)
    return out


def closure(script: Path) -> set[str]:
    """Project files (relative to the repository root) that running ``script`` imports, itself included."""
    seen: set[Path] = set()
    todo = [script]
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        if _relative(path) in RESULT_NEUTRAL:
            continue
        for name in _imported_names(path):
            todo.extend(_files_of(name))
    # Package __init__ files run on import but hold no code (tests/test_stage_deps.py checks it).
    return {_relative(p) for p in seen if p.name != "__init__.py"} - set(RESULT_NEUTRAL)


def _relative(path: Path) -> str:
    return str(path.resolve().relative_to(ROOT))


def stage_scripts() -> dict[str, tuple[Path, list[str]]]:
    """dvc.yaml's stages (a foreach group under its own name): (script of the cmd, listed deps)."""
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    out = {}
    for name, stage in stages.items():
        body = stage.get("do", stage)
        words = body["cmd"].split()
        script = next(w for w in words if w.endswith(".py"))
        out[name] = (ROOT / script, [str(d) for d in body.get("deps", [])])
    return out


def covered(deps: list[str]) -> set[str]:
    """The .py files of ``src/`` and ``pipeline/`` that the listed deps (files or folders) cover."""
    files: set[str] = set()
    for dep in deps:
        if not dep.startswith(("src/", "pipeline/")):
            continue
        path = ROOT / dep
        if path.is_dir():
            files.update(_relative(p) for p in path.rglob("*.py") if "__pycache__" not in p.parts)
        else:
            files.add(dep)
    return files


def expected_deps(script: Path) -> list[str]:
    """The code deps a stage should list, sorted: its import closure."""
    return sorted(closure(script))


if __name__ == "__main__":  # print every stage's closure, to paste into dvc.yaml
    for stage, (path, _) in stage_scripts().items():
        print(f"{stage}:")
        for dep in expected_deps(path):
            print(f"      - {dep}")
