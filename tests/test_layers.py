"""mazeplan's import layers, written once (:data:`LAYERS`): every import points down the list, none is a cycle,
no module reaches into another package's private modules or names, docs/architecture.md shows this order, and the
test folders mirror the source packages both ways (each test folder names a package, each package has its folder)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

import mazeplan

SRC = Path(mazeplan.__file__).resolve().parent
ROOT = Path(__file__).resolve().parents[1]

#: Bottom first. A module belongs to the layer of its longest matching prefix; it may import its own layer
#: and the layers below. Within a layer the imports must not form a cycle either.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("foundation", ("mazeplan.errors", "mazeplan.frozen", "mazeplan.jitcache",
                    "mazeplan.provenance", "mazeplan.limits", "mazeplan.files", "mazeplan.jsonfile",
                    "mazeplan.jupyter", "mazeplan.values")),
    ("kernels", ("mazeplan._kernels",)),
    ("grid", ("mazeplan.terrain", "mazeplan.maze", "mazeplan.distances", "mazeplan.dynamics", "mazeplan.rewards",
              "mazeplan.inflation", "mazeplan.palette")),
    ("maps", ("mazeplan.formats", "mazeplan.generate")),
    ("models", ("mazeplan.mdp",)),
    ("results", ("mazeplan.solve.solution",)),
    ("engine", ("mazeplan.solve._engine",)),
    ("solvers", ("mazeplan.solve",)),
    ("plans", ("mazeplan.rollout", "mazeplan.planning")),
    ("replanning", ("mazeplan.replanning",)),
    ("reports", ("mazeplan.plan_summary",)),
    ("uses", ("mazeplan.gym",)),
    ("tuner terms", ("mazeplan.tune.outcome", "mazeplan.tune.scenario", "mazeplan.tune.space")),
    ("tuner wings", ("mazeplan.tune.engines", "mazeplan.tune.store", "mazeplan.tune.strategies")),
    ("ordinal model", ("mazeplan.tune.ordinal",)),
    ("tuner", ("mazeplan.tune",)),
    ("checks", ("mazeplan.testing",)),
    ("pictures", ("mazeplan.plot",)),
    ("studies", ("mazeplan.bench", "mazeplan.experiments")),
    ("command line", ("mazeplan.cli",)),
    ("package", ("mazeplan",)),
)

#: The tuner's wings of one layer (:data:`LAYERS`, "tuner wings") import none of one another: each stands on the
#: tuner's terms alone, so a new engine, storage backend or strategy touches its own wing only.
TUNER_WINGS = ("mazeplan.tune.engines", "mazeplan.tune.store", "mazeplan.tune.strategies")

#: The one import that runs up the layers: a Jupyter repr is drawn by plot/notebook (see mazeplan/jupyter.py).
UPWARD = {("mazeplan.jupyter", "mazeplan.plot.notebook")}


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        parts = path.relative_to(SRC.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> list[tuple[str, int]]:
    """(imported module or ``module.name``, line) of every mazeplan import in the file, deferred ones included."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found += [(a.name, node.lineno) for a in node.names if a.name.split(".")[0] == "mazeplan"]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            if base.split(".")[0] == "mazeplan":
                found += [(f"{base}.{a.name}", node.lineno) for a in node.names]
    return found


def _target(imported: str) -> str:
    """The module an import reaches: ``module.name`` is ``module`` unless ``name`` is itself a module."""
    return imported if imported in MODULES else imported.rpartition(".")[0]


def _layer(module: str) -> int:
    best, level = -1, -1
    for i, (_, prefixes) in enumerate(LAYERS):
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and len(p) > best:
                best, level = len(p), i
    return level


EDGES = {name: {(_target(imp), line) for imp, line in _imports(name, path)}
         for name, path in MODULES.items()}


def test_every_module_has_a_layer():
    assert [m for m in MODULES if _layer(m) < 0] == []


def test_every_import_points_down():
    upward = [f"{m}:{line} imports {t} ({LAYERS[_layer(t)][0]} is above {LAYERS[_layer(m)][0]})"
              for m, edges in EDGES.items() for t, line in edges
              if t != m and _layer(t) > _layer(m) and (m, t) not in UPWARD]
    assert upward == []


def test_no_import_cycle():
    graph = {m: {t for t, _ in edges if t != m and (m, t) not in UPWARD} for m, edges in EDGES.items()}
    state: dict[str, int] = {}
    cycles = []

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for t in sorted(graph[m]):
            if state.get(t) == 1:
                cycles.append(" -> ".join(stack[stack.index(t):] + [t]))
            elif t not in state:
                visit(t, stack + [t])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert cycles == []


def test_the_tuner_wings_stand_apart():
    def wing(module: str) -> str | None:
        return next((w for w in TUNER_WINGS if module == w or module.startswith(w + ".")), None)

    across = [f"{m}:{line} imports {t}" for m, edges in EDGES.items() for t, line in edges
              if wing(m) and wing(t) and wing(m) != wing(t)]
    assert across == []


def test_no_module_reaches_into_another_packages_private_parts():
    """``pkg._x`` (a private module or name) is imported only from inside ``pkg``, the Python convention: a
    private package of ``mazeplan`` itself (``mazeplan._kernels``) serves every package of mazeplan, a private
    module of a package (``mazeplan.solve._engine``) only that package, and each private part of a dotted name
    counts (``mazeplan._kernels.bellman._backup`` stays inside ``mazeplan._kernels.bellman``)."""
    crossing = []
    for m, path in MODULES.items():
        for imported, line in _imports(m, path):
            parts = imported.split(".")
            owners = [".".join(parts[:i]) for i, p in enumerate(parts) if p.startswith("_") and not p.startswith("__")]
            if any(not (m == owner or m.startswith(owner + ".")) for owner in owners):
                crossing.append(f"{m}:{line} imports {imported}")
    assert crossing == []


def test_the_upward_exception_is_still_needed():
    """The allowed upward import exists (else drop it from :data:`UPWARD`)."""
    for m, t in UPWARD:
        assert t in {target for target, _ in EDGES[m]}


def test_architecture_page_shows_the_layers_in_this_order():
    page = (ROOT / "docs" / "architecture.md").read_text()
    rows = re.findall(r"^\| (\d+) \| ([a-z ]+) \| (.+?) \|", page, flags=re.M)
    assert [(int(n), name, tuple(re.findall(r"`([\w.]+)`", mods))) for n, name, mods in rows] == \
        [(i + 1, name, prefixes) for i, (name, prefixes) in enumerate(LAYERS)]


@pytest.mark.parametrize("folder", sorted(p for p in (ROOT / "tests").iterdir()
                                          if p.is_dir() and p.name not in ("data", "__pycache__")))
def test_test_folders_mirror_the_source_layout(folder: Path):
    for sub in [folder, *(p for p in folder.rglob("*") if p.is_dir() and p.name != "__pycache__")]:
        assert (SRC / sub.relative_to(ROOT / "tests")).is_dir(), f"tests/{sub.relative_to(ROOT / 'tests')} has no " \
                                                                  "source package of that name"


def _source_packages() -> list[str]:
    return sorted(str(p.parent.relative_to(SRC)) for p in SRC.rglob("__init__.py") if p.parent != SRC)


@pytest.mark.parametrize("package", _source_packages())
def test_every_source_package_has_a_mirrored_test_folder(package: str):
    assert (ROOT / "tests" / package).is_dir(), f"src/mazeplan/{package} has no tests/{package} folder"
