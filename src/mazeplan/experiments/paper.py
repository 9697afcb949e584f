"""Run every experiment of the paper and write the report; a failed experiment is reported, the
others still run."""

from __future__ import annotations

import platform
import time
import traceback
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import Any

from tqdm import tqdm

from mazeplan.experiments.agreement import agreement
from mazeplan.experiments.autotuner import autotuner
from mazeplan.experiments.choices import choices
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.convergence import convergence
from mazeplan.experiments.gamma_study import gamma_study
from mazeplan.experiments.not_reproduced import not_reproduced
from mazeplan.experiments.paper_mazes import maze_kinds, value_heatmaps
from mazeplan.experiments.policies import policy_comparison
from mazeplan.experiments.report import Section, kept_section, write_report
from mazeplan.experiments.report_folder import earlier_sections, report_folder
from mazeplan.experiments.speedup import speedup
from mazeplan.provenance import commit_on_main, source_commit, source_tree

Experiment = Callable[[PaperConfig], Section]

#: The experiments in report order.
EXPERIMENTS: dict[str, Experiment] = {
    "maze_kinds": maze_kinds,
    "value_heatmaps": value_heatmaps,
    "policies": policy_comparison,
    "gamma_study": gamma_study,
    "convergence": convergence,
    "speedup": speedup,
    "choices": choices,
    "autotuner": autotuner,
    "not_reproduced": not_reproduced,
}


def banner(config: PaperConfig, sections: list[Section], kept: list[str] | None = None,
           not_run: list[str] | None = None) -> str | None:
    """What a reader must know first: a partial (interrupted) run, a quick run, which sections this run kept
    from the earlier report in its folder, and which were not measured by this run."""
    parts = []
    if not_run:
        parts.append("Partial report: the run was interrupted (Ctrl-C or SIGTERM) before "
                     + ", ".join(not_run) + " finished; those sections are missing"
                     + (" or kept from the earlier report" if kept else "") + ".")
    if config.quick_mode:
        (sr, sc), (cr, cc), (tr, tc) = config.simple_shape, config.complex_shape, config.study_shape
        parts.append(f"Quick run (mazeplan paper --quick): small mazes ({sr} x {sc}, {cr} x {cc}, Figure 9's "
                     f"{tr} x {tc}), {config.seeds} maze seeds, {config.repeats} timed runs per time, a tuner budget "
                     f"of {config.tuner_budget}. The full run is 'mazeplan paper'.")
    if kept:
        parts.append("Kept from the earlier report in this folder, not rerun by this run: " + ", ".join(kept) + ".")
    recorded = [s.title for s in sections if s.recorded]
    if recorded:
        parts.append("Not measured by this run (numbers from a recorded run, source under each title): "
                     + "; ".join(recorded) + ".")
    return " ".join(parts) or None


def versions() -> dict[str, str]:
    """Versions of Python and the libraries the numbers depend on."""
    import matplotlib
    import numba
    import numpy
    import optuna
    import scipy
    import sklearn

    return {"python": platform.python_version(), "mazeplan": metadata.version("mazeplan"), "numpy": numpy.__version__,
            "scipy": scipy.__version__, "numba": numba.__version__, "scikit-learn": sklearn.__version__,
            "optuna": optuna.__version__, "matplotlib": matplotlib.__version__}


def on_main(commit: str, tree: str) -> str:
    """The commit of main that holds this run's source, or why there is none (yet)."""
    if commit.endswith("+dirty"):
        return "none: the source had uncommitted changes"
    found = commit_on_main(tree) if tree != "unknown" else None
    return found or "none yet (the source tree resolves to its commit once it is on main)"


def _kept(earlier: dict[str, dict[str, Any]], names: list[str]) -> list[Section]:
    """The earlier report's sections that this run does not rerun, each saying which run made it."""
    out = []
    for key in EXPERIMENTS:
        if key in earlier and key not in names:
            meta = earlier[key]["meta"]
            out.append(kept_section(key, earlier[key], f"not rerun by this run; made by '{meta.get('command')}' "
                                                       f"at commit {meta.get('commit')}"))
    return out


def run_paper(config: PaperConfig, out: Path, only: list[str] | None = None,
              progress: bool = True, command: str | None = None) -> tuple[list[Section], dict[str, Path]]:
    """Run the experiments (all, or those named in ``only``) and write the report to ``out`` as one unit
    (:func:`~mazeplan.experiments.report_folder.report_folder`: locked, staged beside, moved in whole). A run of
    some experiments keeps the earlier report's other sections (each marked as kept). Ctrl-C or SIGTERM writes
    the experiments that finished (the report says it is partial) and then raises :class:`KeyboardInterrupt`."""
    import matplotlib

    matplotlib.use("Agg")
    names = only or list(EXPERIMENTS)
    command = command or "mazeplan paper" + (" --quick" if config.quick_mode else "") + (
        " --only " + " ".join(only) if only else "")
    with report_folder(out) as stage:
        earlier = earlier_sections(out)
        ran: dict[str, Section] = {}
        interrupted: BaseException | None = None
        t0 = time.perf_counter()
        bar = tqdm(names, desc="paper", unit="experiment", disable=not progress)
        for name in bar:
            bar.set_postfix_str(name)
            started = time.perf_counter()
            try:
                section = EXPERIMENTS[name](config)
            except KeyboardInterrupt as err:  # Ctrl-C, SIGTERM: keep what finished
                interrupted = err
                break
            except Exception as err:  # noqa: BLE001 - one failed experiment must not stop the others
                section = Section(name, name.replace("_", " "), error=f"{type(err).__name__}: {err}")
                section.data["traceback"] = traceback.format_exc()
            section.data["seconds"] = round(time.perf_counter() - started, 3)
            ran[name] = section
        bar.close()
        kept = {s.key: s for s in _kept(earlier, list(ran))}
        sections = [ran.get(k) or kept[k] for k in EXPERIMENTS if k in ran or k in kept]
        sections.append(agreement(sections))
        commit, tree = source_commit(), source_tree()
        not_run = [n for n in names if n not in ran]
        meta = {"command": command, "seed": config.seed, "commit": commit, "source tree": tree,
                "commit on main": on_main(commit, tree), **versions(), "config": config.__dict__,
                "partial": bool(interrupted), "not run (interrupted)": not_run, "kept sections": list(kept)}
        files = write_report(sections, stage, "mazeplan: Path Planning using Reinforcement Learning, reproduced",
                             meta, banner(config, sections, kept=[s.title for s in kept.values()],
                                          not_run=not_run if interrupted else []),
                             started=t0, earlier=out if kept else None)
    files = {k: out / v.relative_to(stage) for k, v in files.items()}
    if interrupted is not None:
        raise interrupted
    return sections, files
