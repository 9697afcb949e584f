"""Run every experiment of the paper and write the report; a failed experiment is reported, the
others still run."""

from __future__ import annotations

import platform
import time
import traceback
from collections.abc import Callable
from pathlib import Path

from tqdm import tqdm

from mazeplan.experiments.agreement import agreement
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.convergence import convergence
from mazeplan.experiments.gamma_study import gamma_study
from mazeplan.experiments.mazes import maze_kinds, policy_comparison, value_heatmaps
from mazeplan.experiments.report import Section, write_report
from mazeplan.experiments.speedup import speedup

Experiment = Callable[[PaperConfig], Section]

#: The experiments in report order.
EXPERIMENTS: dict[str, Experiment] = {
    "maze_kinds": maze_kinds,
    "value_heatmaps": value_heatmaps,
    "policies": policy_comparison,
    "gamma_study": gamma_study,
    "convergence": convergence,
    "speedup": speedup,
}


def versions() -> dict[str, str]:
    """Versions of Python and the libraries the numbers depend on."""
    import matplotlib
    import numba
    import numpy
    import optuna
    import scipy
    import sklearn

    import mazeplan

    return {"python": platform.python_version(), "mazeplan": mazeplan.__version__, "numpy": numpy.__version__,
            "scipy": scipy.__version__, "numba": numba.__version__, "scikit-learn": sklearn.__version__,
            "optuna": optuna.__version__, "matplotlib": matplotlib.__version__}


def run_paper(config: PaperConfig, out: Path, only: list[str] | None = None,
              progress: bool = True) -> tuple[list[Section], dict[str, Path]]:
    """Run the experiments (all, or those named in ``only``) and write the report to ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    names = only or list(EXPERIMENTS)
    sections = []
    t0 = time.perf_counter()
    bar = tqdm(names, desc="paper", unit="experiment", disable=not progress)
    for name in bar:
        bar.set_postfix_str(name)
        started = time.perf_counter()
        try:
            section = EXPERIMENTS[name](config)
        except Exception as err:  # noqa: BLE001 - one failed experiment must not stop the others
            section = Section(name, name.replace("_", " "), error=f"{type(err).__name__}: {err}")
            section.data["traceback"] = traceback.format_exc()
        section.data["seconds"] = round(time.perf_counter() - started, 3)
        sections.append(section)
    sections.append(agreement(sections))
    meta = {"command": "mazeplan paper" + (" --quick" if config.simple_shape == PaperConfig.quick().simple_shape
                                           else ""), "seed": config.seed, "config": config.__dict__,
            "seconds": round(time.perf_counter() - t0, 1), **versions()}
    files = write_report(sections, out, "mazeplan: Path Planning using Reinforcement Learning, reproduced", meta)
    return sections, files
