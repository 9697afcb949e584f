"""The figures of one stored study (``mazeplan study plot``): Optuna's optimization history, parallel
coordinates over the knobs and parameter importances (``optuna.visualization.matplotlib``), beside
the spider plot of its top design points R0..R11."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazeplan.plot.radar import plot_radar, radar_data
from mazeplan.tune.outcome import FAILURE_LEVEL
from mazeplan.tune.store.storage import StudyInfo, StudyStorage
from mazeplan.tune.study import FrozenTrial, frozen_trials, top_trials


@dataclass(frozen=True)
class Drawn:
    """The files written, and the figures not drawn with the reason."""

    files: tuple[Path, ...]
    skipped: tuple[str, ...]


def _optuna_figures() -> dict[str, Callable[[Any], Any]]:
    from optuna.visualization import matplotlib as vis

    return {"history": vis.plot_optimization_history, "parallel": vis.plot_parallel_coordinate,
            "importances": vis.plot_param_importances}


def spider(trials: list[FrozenTrial], title: str, n: int = 12) -> Any:
    """The spider plot of the ``n`` best distinct design points: expected true reward of R0..R(n-1),
    a point that never arrives an X on the inner ring.

    Example:
        >>> from mazeplan.tune.outcome import Outcome
        >>> ts = [FrozenTrial(i, {"gamma": g}, Outcome(1.0, -c, c, {}, 5, True, 1, 2, 0.0), False, 0.0)
        ...       for i, (g, c) in enumerate([(0.9, 7.0), (0.99, 6.0), (0.5, 9.0)])]
        >>> [round(float(v), 1) for v in spider(ts, "m").lines[0].get_ydata()]
        [-6.0, -7.0, -9.0, -6.0]
    """
    top = top_trials(trials, n)
    labels = [f"R{k}" for k in range(len(top))]
    series = {"expected true reward": [t.outcome.expected_true_return for t in top]}
    failed = {"expected true reward": [t.outcome.success_probability <= FAILURE_LEVEL for t in top]}
    return plot_radar(radar_data(labels, series), title=title, failed=failed)


def draw_study(storage: StudyStorage, study_id: int, info: StudyInfo, prefix: Path) -> Drawn:
    """Write ``{prefix}_history.png``, ``_parallel.png``, ``_importances.png`` and ``_spider.png``; a
    figure Optuna cannot draw for this study (importances of a study with one trial) is skipped, saying why."""
    import matplotlib.pyplot as plt
    from optuna.exceptions import ExperimentalWarning

    study = storage.load(info)
    files, skipped = [], []
    for name, draw in _optuna_figures().items():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ExperimentalWarning)  # the matplotlib backend is "experimental"
                warnings.filterwarnings("ignore", "Attempting to set identical", UserWarning)  # a knob not varied
                ax = draw(study)
        except (ValueError, RuntimeError) as err:
            skipped.append(f"{name} ({err})")
            continue
        fig = ax.figure if not hasattr(ax, "shape") else ax.flat[0].figure
        path = prefix.with_name(f"{prefix.name}_{name}.png")
        fig.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(fig)
        files.append(path)
    trials = frozen_trials(storage, study_id)
    ax = spider(trials, f"{info.maze}: R0..R{min(12, len(trials)) - 1}, {info.strategy} seed {info.seed}")
    path = prefix.with_name(f"{prefix.name}_spider.png")
    ax.figure.savefig(path, dpi=100, bbox_inches="tight")
    files.append(path)
    return Drawn(tuple(files), tuple(skipped))
