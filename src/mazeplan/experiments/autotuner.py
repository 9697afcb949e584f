"""How our auto-tuner works, read from the shipped model and the ordinal strategy's settings
(so that the description is of what ran)."""

from __future__ import annotations

import inspect
from collections import Counter
from typing import Any

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import fmt
from mazeplan.experiments.report import Section, Table
from mazeplan.tune.ordinal.model import DEFAULT_MODEL_FILE, default_model
from mazeplan.tune.ordinal.search import OrdinalSearch

#: What each feature map of :func:`mazeplan.tune.ordinal.features.joint_features` holds.
MAPS = {"relative": "t, t squared, the products t_a t_b, and t x q (each design term times each maze feature)",
        "joint": "t, t squared, t_a t_b, t x q and t squared x q", "concat": "[q, t] side by side"}


def _defaults(cls: type) -> dict[str, Any]:
    return {k: p.default for k, p in inspect.signature(cls).parameters.items()
            if p.default is not inspect.Parameter.empty}


def _kinds(names: list[str]) -> str:
    """'11 multi_modal-25x25, 5 multi_lane-25x25' from maze names like 'multi_modal-25x25-s100'."""
    counts = Counter(name.rsplit("-s", 1)[0] for name in names)
    return ", ".join(f"{n} {kind}" for kind, n in counts.items())


def autotuner(config: PaperConfig) -> Section:
    """The tuner's features, training, partial rankings, C, exploration and shipped model."""
    model = default_model()
    info = model.info
    opts = _defaults(OrdinalSearch)
    context = model.to_dict()["context"]
    cv = info.get("cv_kendall_tau", {})
    levels = info.get("levels", "ranking")
    ranking = ("coarse regret levels: how close each design point comes to the maze's best outcome (bounds "
               + ", ".join(f"{100 * b:g} %" for b in info.get("regret_bounds", [])) + " of its true cost), "
               "failures lowest" if levels == "regret" else "the full partial ranking of the maze's outcomes")
    rows = [
        ["paper", "ordinal regression (a ranking SVM) on partial rankings P_1..P_n of training problems, "
                  "minimising 1/2 w'w + C/m' sum xi over the pairs (its equations after Cosenza et al.)"],
        ["features q of a maze", f"{len(model.q_mean)}: " + ", ".join(model.to_dict()["features"])],
        ["design encoding t", f"each knob of the design space on its own scale ({len(model.space.knobs)} knobs)"
         + (f", and {len(context)} terms relative to the true world: " + ", ".join(context) if context else "")],
        ["feature map Phi(q, t)", f"'{model.kind}': {MAPS.get(model.kind, '')}; {len(model.coef)} weights w"],
        ["training mazes", f"{len(info.get('mazes', []))}: {_kinds(list(info.get('mazes', [])))}; "
                           f"{info.get('points', '?')} evaluated design points"],
        ["partial rankings", f"per training maze: {ranking}; points of one level are incomparable, pairs only "
                             f"within a maze ({info.get('pairs', '?')} pairs in all)"],
        ["C", f"{fmt(model.C)}, " + ("fixed (chosen by search speed on the training suite; Kendall tau with whole "
                                     "mazes held out: " if info.get("c_choice") == "fixed" else
                                     "chosen by cross-validation with whole mazes held out, on Kendall tau: ")
              + ", ".join(f"C = {c}: {t}" for c, t in cv.items()) + (")" if info.get("c_choice") == "fixed" else "")],
        ["search on a new maze", f"the model's zero-shot portfolio first (points near-best on most training mazes); "
                                 "the score an ensemble of the global and per-training-maze rankers weighted by how "
                                 "well each ranks this maze's results (RGPE); then a share "
                                 f"{opts['explore']} of proposals at "
                                 "random (seeded), the rest the best-scored unevaluated point (a bonus for differing "
                                 f"from evaluated points); after {opts['refit_after']} results a per-maze ranking SVM "
                                 f"(C = {fmt(opts['local_c'])}) is refitted on the maze's own results"],
        ["batches", "the next q proposals of that rule at once, evaluated in one batched solve"
                    + ("; each model pick counts at once for the diversity bonus of the batch's later picks (no "
                       "near-copies in one batch)" if opts.get("spread_batch") else "")],
        ["exploration rate", f"{opts['explore']} while the model's picks rank clearly better on the maze than the "
                             f"random ones, growing to {opts['explore_unlike']} as that edge vanishes"],
        ["model used here", f"the one shipped in the package (mazeplan/data/{DEFAULT_MODEL_FILE}, trained by "
                            "`make bench-tuner`); this report does not retrain it"],
    ]
    table = Table(["", "ours"], rows, "The ordinal auto-tuner")
    text = ("The paper gives the optimisation problem of its auto-tuner but not its features, training problems or "
            f"settings. Ours, as used by Figure 9 (budget {config.tuner_budget} evaluations per maze) and the speedup "
            "section:")
    return Section("autotuner", "How our auto-tuner works", text, tables=[table],
                   data={"rows": rows, "C": model.C, "cv_kendall_tau": cv, "strategy": opts})
