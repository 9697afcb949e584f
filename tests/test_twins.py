"""Every compiled (numba) function called from outside its module has a numpy twin of the same name in the
module's ``NAME_np`` beside it (what small problems run on, and what the kernel tests run beside it), and every
compiled module lives on the one kernel floor, ``mazeplan._kernels``, whose picker knows it."""

from __future__ import annotations

import ast
from pathlib import Path

import mazeplan
from mazeplan._kernels import KERNELS

SRC = Path(mazeplan.__file__).resolve().parent


def _functions(path: Path, compiled: bool) -> set[str]:
    tree = ast.parse(path.read_text())
    return {f.name for f in tree.body if isinstance(f, ast.FunctionDef)
            and (not compiled or any("njit" in ast.unparse(d) for d in f.decorator_list))}


def test_every_public_compiled_function_has_a_numpy_twin():
    compiled = {p: _functions(p, True) for p in SRC.rglob("*.py") if p.name != "jitcache.py"}
    compiled = {p: {f for f in names if not f.startswith("_")} for p, names in compiled.items() if names}
    missing = [f"{p.relative_to(SRC)}: {f}" for p, names in compiled.items() for f in sorted(names)
               if not p.with_name(p.stem + "_np.py").exists()
               or f not in _functions(p.with_name(p.stem + "_np.py"), False)]
    assert sum(len(n) for n in compiled.values()) >= 18 and missing == []


def test_every_compiled_module_is_on_the_kernel_floor_and_named_to_the_picker():
    compiled = {p for p in SRC.rglob("*.py") if p.name != "jitcache.py" and _functions(p, True)}
    assert {p.parent for p in compiled} == {SRC / "_kernels"}
    assert sorted(p.stem for p in compiled) == sorted(KERNELS)
