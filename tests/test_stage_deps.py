"""Every stage's code deps in dvc.yaml are exactly the project modules its script imports, transitively."""

from __future__ import annotations

import ast

import pytest

from tests.stage_deps import RESULT_NEUTRAL, ROOT, SRC, closure, covered, stage_scripts

STAGES = stage_scripts()


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_dvc_deps_cover_exactly_the_import_closure(stage):
    script, deps = STAGES[stage]
    imported, listed = closure(script), covered(deps)
    missing, unused = sorted(imported - listed), sorted(listed - imported)
    assert not missing, f"stage {stage}: imports {missing} but dvc.yaml does not list them as deps"
    assert not unused, f"stage {stage}: dvc.yaml lists {unused} as deps but the stage never imports them"


def test_package_inits_hold_only_a_docstring():
    """An __init__ runs whenever any module of its package is imported; with no code it changes nothing."""
    for init in sorted(SRC.rglob("__init__.py")):
        body = ast.parse(init.read_text()).body
        code = [n for n in body if not (isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant))]
        code = [n for n in code if not (isinstance(n, ast.Assign) and isinstance(n.value, ast.Constant))]
        assert not code, f"{init.relative_to(ROOT)} has code (line {code[0].lineno}); move it to a module"


def test_result_neutral_modules_exist_and_are_in_no_stage_deps():
    for module in RESULT_NEUTRAL:
        assert (ROOT / module).is_file(), module
    for stage, (_, deps) in STAGES.items():
        assert not set(RESULT_NEUTRAL) & covered(deps), f"stage {stage} lists a result-neutral module"


def test_each_result_neutral_module_names_the_test_that_shows_it():
    for module, proof in RESULT_NEUTRAL.items():
        path, _, rest = proof.partition("::")
        name = rest.split()[0]
        tree = ast.parse((ROOT / path).read_text())
        assert name in {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}, f"{module}: no test {proof}"
