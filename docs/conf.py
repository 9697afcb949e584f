"""Sphinx configuration: the API pages from the docstrings, the CLI reference from the argparse parser,
the guides from the README's sections, the example notebook with its stored outputs."""

from __future__ import annotations

import importlib
import inspect
import shutil
import sys
from pathlib import Path

import mazeplan

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))  # _cli.py: the parser for the CLI reference
ROOT = HERE.parent
GENERATED = HERE / "_generated"

project = "mazeplan"
author = "the mazeplan authors"
release = version = mazeplan.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.viewcode", "sphinxarg.ext", "myst_nb"]
source_suffix = {".md": "myst-nb", ".ipynb": "myst-nb", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "*.png", "**/.ipynb_checkpoints", "_cli.py"]
html_theme = "furo"
html_title = f"mazeplan {release}"
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3
nb_execution_mode = "off"  # the committed notebook holds its outputs; the test suite executes it
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_ivar = True
autodoc_member_order = "bysource"
autodoc_typehints = "description"
# scikit-learn's generated metadata-routing methods carry docstrings that refer to its own glossary
autodoc_default_options = {"members": True, "exclude-members": "set_fit_request,set_score_request,"
                           "set_predict_request,set_params,get_params,get_metadata_routing"}


#: The public API a user calls: the top-level package, then the public subpackages and modules (the tuner's
#: wings by their curated ``__init__``). Everything else (the solver engine and kernels, the tuner wings' private
#: modules, the CLI handlers, the benchmarks, the experiments) is internal; its
#: docstrings are for contributors (docs/architecture.md shows where each part lives).
PUBLIC = ("mazeplan.solve", "mazeplan.mdp", "mazeplan.rollout", "mazeplan.replanning", "mazeplan.plan_summary",
          "mazeplan.formats", "mazeplan.generate", "mazeplan.plot", "mazeplan.tune", "mazeplan.tune.strategies",
          "mazeplan.tune.ordinal", "mazeplan.tune.engines", "mazeplan.tune.store", "mazeplan.gym", "mazeplan.testing")


def _public_home(name: str) -> str | None:
    """The public page that documents a top-level name, if it is a re-export of one."""
    return next((page for page in PUBLIC if name in getattr(importlib.import_module(page), "__all__", ())), None)


def _top_level_page() -> str:
    own = "".join(f"\n.. auto{'function' if inspect.isfunction(getattr(mazeplan, n)) else 'class'}:: mazeplan.{n}\n"
                  for n in mazeplan.__all__ if _public_home(n) is None)
    again = "\n".join(f"- :obj:`~{_public_home(n)}.{n}`" for n in mazeplan.__all__ if _public_home(n) is not None)
    return ("mazeplan\n========\n\n.. automodule:: mazeplan\n   :no-members:\n" + own +
            "\nAlso importable from the top level\n----------------------------------\n\n" + again + "\n")


def _api_pages() -> None:
    """The API reference: one page per public package or module, showing its exports."""
    api = GENERATED / "api"
    shutil.rmtree(api, ignore_errors=True)  # pages of modules renamed or removed since the last build go
    api.mkdir(parents=True)
    (api / "mazeplan.rst").write_text(_top_level_page())
    for name in PUBLIC:
        (api / f"{name}.rst").write_text(f"{name}\n{'=' * len(name)}\n\n.. automodule:: {name}\n   :members:\n")
    toc = "\n".join(f"   {name}" for name in ("mazeplan", *PUBLIC))
    (api / "index.rst").write_text("API reference\n=============\n\nThe public API, from its docstrings; "
                                   "the examples in them are doctests that the test suite runs.\n\n"
                                   ".. toctree::\n   :maxdepth: 1\n\n" + toc + "\n")


def _copy_notebook() -> None:
    shutil.copyfile(ROOT / "examples" / "notebook.ipynb", GENERATED / "notebook.ipynb")


def setup(app: object) -> None:
    """Generate the API pages and copy the notebook before the build reads its sources."""
    GENERATED.mkdir(exist_ok=True)
    _api_pages()
    _copy_notebook()
