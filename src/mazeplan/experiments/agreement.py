"""Where our numbers agree with the paper's claims and where they do not: a row per claim, the
verdict computed from the numbers of the other sections (their ``data``)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

from mazeplan.experiments import verdicts as rule
from mazeplan.experiments.numbers import fmt, ratio
from mazeplan.experiments.policies import split
from mazeplan.experiments.report import Section, Table
from mazeplan.tune.outcome import SUCCESS_TOL

PAPER_MEAN, PAPER_PEAK = 1.48, 1.82
#: A value difference below this is no difference (the solvers' tolerance is far below).
SAME_VALUES = 1e-4
Row = list[Any]


def _maze_claims(d: dict[str, Any]) -> list[Row]:
    simple = d["simple"]
    hits, n = simple["tradeoff_seeds"], simple["seeds"]
    return [["Figure 2: the challenge is a closer lane with more speed bumps against a farther lane with fewer",
             "seeds whose multi-lane maze has that trade-off", "yes", f"{hits} of {n}",
             rule.by_construction("the multi-lane generator draws that trade-off", rule.share(hits, n))]]


def _policy_claims(d: dict[str, Any]) -> list[Row]:
    runs, faster, best = d["runs"], d["faster"], d["best_path"]
    pairs = list(zip(runs[0::2], runs[1::2]))  # (low, high) of one maze, seed and gamma
    differ = [(lo, hi) for lo, hi in pairs if lo["differs"]]
    fewer = sum(hi["obstacles"] < lo["obstacles"] for lo, hi in differ)
    r, g = faster["random"], faster["goal-directed"]
    gap = [x for x in (abs(hi["reference reward"] - lo["reference reward"]) for lo, hi in differ) if x > 0]
    suboptimal = len(gap)
    converged = sum(x["converged"] for x in runs)
    reached = sum(x["reached"] for x in runs)
    return [
        ["Figures 6-8: the low- and high-penalty policies take different paths", "maze/seed/gamma cases where "
         "the paths differ", "yes", f"{len(differ)} of {len(pairs)}", rule.occurs(len(differ))],
        ["Section IV: the high-penalty policy's path encounters fewer obstacles", "cases with different paths where "
         "the high-penalty path hits fewer obstacles", "yes", f"{fewer} of {len(differ)}",
         rule.share(fewer, len(differ))],
        ["Section IV: the high-penalty policy finds the optimal path more quickly; the low-penalty one may take "
         "longer to converge", "'more quickly' is time, so the work to converge: policy-iteration evaluation sweeps "
         "(each visits every state; the wall time follows them) from the paper's random start, low against high "
         "penalty, sign test; improvement steps and our goal-directed start beside", "high faster",
         f"random start, sweeps: {split(r['sweeps'])}; improvement steps: {split(r['iterations'])}; goal-directed "
         f"start, improvement steps: {split(g['iterations'])}",
         rule.claimed_fewer(r["sweeps"]["high_fewer"], r["sweeps"]["low_fewer"])],
        ["Figure 8: the best path is the one with the highest reward and the fewest steps", f"multi-modal seeds "
         f"(of {best['seeds']}) with different paths where the path of higher reward under a neutral judge "
         "(penalties halfway between the two presets) is also the shorter", "yes",
         f"{best['best_is_shortest']} of {best['paths_differ']}", rule.share(best["best_is_shortest"],
                                                                             best["paths_differ"])],
        ["Section IV: wrong penalties or discount lead to a suboptimal solution, or none at all",
         "cases where the two paths differ in judge reward (one of them is suboptimal); solves that did not converge",
         "may happen", (f"{suboptimal} of {len(pairs)} suboptimal ({fmt(min(gap))} to {fmt(max(gap))} judge reward "
                        "apart); " if gap else "no differing paths; ") + f"{len(runs) - converged} of {len(runs)} "
         "did not converge", rule.seen({"suboptimal": suboptimal, "non-convergence": len(runs) - converged})],
        ["Section II: a robot trained by policy iteration finds the goal in a high percentage of trials",
         "planned paths that reach the goal (deterministic moves)", "high", f"{reached} of {len(runs)}",
         rule.by_construction("a converged plan with deterministic moves reaches a goal it can reach",
                              rule.share(reached, len(runs)))],
        ["Section IV: the low-penalty policy explores more of the maze", "-", "yes",
         "policy iteration evaluates every state at every sweep whatever the rewards; there is no exploration to "
         "count", "not measurable"],
    ]


def _convergence_claims(d: dict[str, Any]) -> list[Row]:
    gap, scaling = d["max_value_gap_to_exact"], d["scaling"]
    paper_gap = gap["PI (paper: iterative evaluation)"]
    vi_gap = max(v for k, v in gap.items() if k.startswith("VI"))
    k = scaling.get("work exponent", scaling["exponent"])
    return [
        ["Section II-B: policy evaluation can be solved directly as |S| linear equations",
         "largest |V| difference between exact (linear solve) and iterative evaluation, over the gammas", "yes",
         f"{paper_gap:.1e}", rule.below(paper_gap, SAME_VALUES)],
        ["Section II-C: greedy improvement may converge to a local maximum, missing the global one",
         "largest |V| difference between policy iteration and value iteration (the Bellman optimum)", "may happen",
         f"{max(paper_gap, vi_gap):.1e}: the same optimum at every gamma",
         rule.occurs(int(max(paper_gap, vi_gap) >= SAME_VALUES))],
        ["Section II: the cost of policy iteration scales quadratically with the design space", "reading the design "
         "space as the states: exponent k of cost ~ states^k, the cost the work (sweeps x states; wall time beside), "
         f"the paper's policy iteration on {len(scaling['states'])} multi-modal mazes of {scaling['states'][0]}-"
         f"{scaling['states'][-1]} states", "k = 2",
         f"k = {k:.2f}" + (f" (sweeps {', '.join(map(str, scaling['sweeps']))}; by wall time k = "
                           f"{scaling['exponent']:.2f})" if "sweeps" in scaling else ""),
         rule.exponent(k, 2.0)],
    ]


def _scores(v: dict[str, Any]) -> dict[str, list[float]]:
    """Per discount, one score per reward policy, higher is better (reward, or minus cost)."""
    if "reward" in v:
        return {g: list(map(float, xs)) for g, xs in v["reward"].items()}
    return {g: [-float(x) for x in xs] for g, xs in v["cost"].items()}


def _panel_stats(v: dict[str, Any]) -> dict[str, Any]:
    """One panel's (maze's) numbers behind the Figure 9 rows, for one tuner seed."""
    scores = _scores(v)
    lo, hi = scores.values()
    best = v.get("best") or {g: f"R{xs.index(max(xs))}" for g, xs in scores.items()}  # ties: the lower R
    # a reward difference below what a success probability of 1e-3 is worth (the outcome order's
    # tolerance) is no difference; without a goal reward, a relative 1e-9
    tol = SUCCESS_TOL * float(v["goal_reward"]) if "goal_reward" in v else 1e-9 * max(
        1.0, *(abs(x) for xs in scores.values() for x in xs))
    return {"best": best, "untied": {g: sum(x >= max(xs) - tol for x in xs) == 1 for g, xs in scores.items()},
            "spread": max(rule.relative_spread(xs) for xs in scores.values()),
            "direction": "low" if max(lo) > max(hi) + tol else "high" if max(hi) > max(lo) + tol else "tie",
            "low_all": all(a > b + tol for a, b in zip(lo, hi)),
            "changed": sum(abs(a - b) > tol for a, b in zip(lo, hi)), "pairs": len(lo),
            "policies": len(v["policies"])}


def _seed_panels(d: dict[str, Any]) -> list[dict[str, dict[str, Any]]]:
    """Per tuner seed, the panels by maze (a section without ``per_seed`` is one seed: its own panels)."""
    if "per_seed" in d:
        return list(d["per_seed"].values())
    return [{k: v for k, v in d.items() if isinstance(v, dict) and ("cost" in v or "reward" in v)}]


def _range(xs: Sequence[int]) -> str:
    return f"{min(xs)}" if min(xs) == max(xs) else f"{min(xs)}-{max(xs)}"


def _gamma_claims(d: dict[str, Any]) -> list[Row]:
    seeds = [{k: _panel_stats(v) for k, v in panels.items()} for panels in _seed_panels(d)]
    if not seeds or not seeds[0]:
        return []
    mazes, k = list(seeds[0]), len(seeds)
    n = len(mazes)
    over = f" over {k} tuner seeds" if k > 1 else ""
    gammas = list(seeds[0][mazes[0]]["best"])
    # per seed: distinct and untied winners at each gamma; per maze: the cases that hold in a majority of seeds
    distinct = [{g: len({st[m]["best"][g] for m in mazes}) for g in gammas} for st in seeds]
    untied = [{g: len({st[m]["best"][g] for m in mazes if st[m]["untied"][g]}) for g in gammas} for st in seeds]
    top = {g: Counter(seeds[0][m]["best"][g] for m in mazes).most_common(1)[0] for g in gammas}
    winner_verdicts = [rule.winners_differ(list(dd.values()), list(u.values())) for dd, u in zip(distinct, untied)]
    direction = {m: rule.seed_majority([st[m]["direction"] for st in seeds], tie="tie") for m in mazes}
    low_better = sum(x == "low" for x in direction.values())
    high_better = sum(x == "high" for x in direction.values())
    per_seed_dir = [(sum(st[m]["direction"] == "low" for m in mazes), sum(st[m]["direction"] == "high" for m in mazes))
                    for st in seeds]
    low_all = sum(rule.seed_majority([st[m]["low_all"] for st in seeds], tie=False) for m in mazes)
    varied = sum(rule.seed_majority([st[m]["spread"] >= rule.VARIED_SHARE for st in seeds], tie=False) for m in mazes)
    spreads = [st[m]["spread"] for st in seeds for m in mazes]
    changed = [sum(st[m]["changed"] for m in mazes) for st in seeds]
    pairs = [sum(st[m]["pairs"] for m in mazes) for st in seeds]
    n_policies = sorted({st[m]["policies"] for st in seeds for m in mazes})
    return [
        ["Section V: eight large mazes of the same size; the auto-tuner's top 12 reward policies R0-R11",
         "mazes; reward policies per maze", "8; 12", f"{n}; {', '.join(map(str, n_policies))}",
         rule.by_construction("set by the configuration", rule.share(int(n == 8) + int(n_policies == [12]), 2))],
        ["Section V: the reward policy with the highest accumulated reward differs from maze to maze",
         "distinct winners (the largest reference reward, Figure 9's table) over the mazes at each gamma, and how "
         "many of them win without a tie, per tuner seed; the verdict of the majority of seeds", "yes",
         "; ".join(f"{g}: {_range([x[g] for x in distinct])} distinct, {_range([x[g] for x in untied])} untied, "
                   f"the most frequent {top[g][0]} on {top[g][1]} of {n}" for g in gammas)
         + (f"{over} (the most frequent: the first seed's)" if k > 1 else ""),
         rule.over_seeds(winner_verdicts)],
        ["Section V: the accumulated rewards varied significantly across reward policies and mazes",
         "panels of Figure 9 whose policies spread (largest - smallest reward) over at least "
         f"{100 * rule.VARIED_SHARE:g} % of the panel's best, at either gamma, in a majority of seeds", "all",
         f"{varied} of {n} (spreads {100 * min(spreads):.2g}-{100 * max(spreads):.3g} %{over})", rule.share(varied, n)],
        ["Section V: better at low gamma on some mazes, at high gamma on others", "mazes where the best policy "
         "scores higher at low / at high gamma (by more than 1e-3 of the goal reward) in a majority of seeds",
         "both occur", f"low {low_better}, high {high_better}, tied or split {n - low_better - high_better} of {n}"
         + (f" (per seed: low {_range([a for a, _ in per_seed_dir])}, high {_range([b for _, b in per_seed_dir])})"
            if k > 1 else ""),
         rule.both_directions(low_better, high_better)],
        ["Section V: certain mazes score higher across all policies at low gamma (which the paper reads as "
         "far-sighted policies winning, though a low gamma is near-sighted)", "mazes where every policy scores "
         "higher at low gamma, in a majority of seeds", "some", f"{low_all} of {n}", rule.occurs(low_all)],
        ["Section V: the choice of discount factor has a significant impact", "(maze, policy) pairs whose score "
         "changes between the two gammas, per seed; the verdict of the majority of seeds", "yes",
         ", ".join(f"{c} of {p}" for c, p in zip(changed, pairs)) + over,
         rule.over_seeds([rule.majority(c, p) for c, p in zip(changed, pairs)])],
    ]


def _over(test: dict[str, Any], what: str) -> dict[str, float]:
    """'baseline group eps' -> the ordinal tuner's speedup ``what`` (geomean or peak) over that baseline."""
    return {f"{k.split('_vs_')[1]} {group} {eps}": float(v[what])
            for group, by in test.items() for k, e in by.items() if k.startswith("ordinal_vs_")
            for eps, v in e.items()}


def _factor_range(xs: dict[str, float]) -> str:
    lo, hi = min(xs, key=xs.__getitem__), max(xs, key=xs.__getitem__)
    return f"{ratio(xs[lo], digits=2)} ({lo}) to {ratio(xs[hi], digits=2)} ({hi})"


def _speedup_claims(d: dict[str, Any]) -> list[Row]:
    s = d["summary"]["speedup"]
    main = s["test"]["ordinal_vs_random"]["0.01"]
    means, peaks = _over(s, "geomean"), _over(s, "peak")
    where = (f"over {len(means)} (baseline, mazes, eps) settings: baselines "
             + ", ".join(sorted({k.split()[0] for k in means})) + "; held-out test and out-of-distribution mazes; "
             "eps " + ", ".join(sorted({k.split()[2] for k in means})))
    metric = ("evaluations to reach a design within eps of the exhaustive best, baseline / ordinal (geometric mean "
              "over the mazes), on our mazes against our baselines (the paper's heuristics and problem are not "
              "given)")
    rows = [
        ["Abstract, Sections I and VII: 1.48x average speedup of design-space exploration over heuristics", metric,
         f"{PAPER_MEAN}x", f"{ratio(main['geomean'], digits=2)} over random at eps 0.01 on the test mazes; range "
         f"{where}: {_factor_range(means)}", rule.direction(list(means.values()))],
        ["Abstract: 1.82x peak speedup", metric.replace("geometric mean over", "largest of"), f"{PAPER_PEAK}x",
         f"{ratio(main['peak'], digits=2)} over random; range: {_factor_range(peaks)}",
         rule.direction(list(peaks.values()))],
    ]
    grid = s["test"].get("ordinal_vs_grid")
    if grid:
        exact = [x for x in s["test"]["grid_vs_random"].get("0.0", {}).get("per_maze", []) if x > 0]
        n = len(main.get("per_maze", exact))
        slower = {eps: float(v["geomean"]) for eps, v in grid.items()}
        rows.append(["Section I: a brute-force search yields non-optimal solutions, prone to local minima",
                     "test mazes where exhaustive grid search reaches the exact best (eps 0); its evaluations "
                     "against the ordinal tuner's", "yes",
                     f"{len(exact)} of {n}; slower by "
                     + ", ".join(f"{ratio(x)} at eps {e}" for e, x in sorted(slower.items())),
                     rule.by_construction("grid search enumerates the space that defines the best",
                                          rule.brute_force(len(exact), n, list(slower.values())))])
    return rows


UNMEASURABLE: list[Row] = [
    ["Section II: gamma is a learning rate, the rate at which errors propagate between iterations", "-", "-",
     "gamma is the discount factor of Equations 1-2 (as the paper's Table I says); nothing to measure",
     "not measurable"],
    ["Section VI: our approach converges faster to an optimal policy than flexible policy iteration (Gao et al.), "
     "with far fewer resources", "-", "yes", "no implementation of Gao et al. to compare with", "not measurable"],
]

#: Section key -> the function that turns its data into rows.
CLAIMS: dict[str, Callable[[dict[str, Any]], list[Row]]] = {
    "maze_kinds": _maze_claims, "policies": _policy_claims, "convergence": _convergence_claims,
    "gamma_study": _gamma_claims, "speedup": _speedup_claims,
}


def agreement(sections: list[Section]) -> Section:
    """Compare the claims of the paper with the numbers of the other sections; each row says whether its
    numbers were measured by this run or come from a recorded one."""
    by_key = {s.key: s for s in sections}
    table = Table(["claim of the paper", "metric", "paper", "ours", "numbers from", "verdict"], [],
                  "The paper's claims against our measurements ('-': nothing to measure)")
    missing = []
    for key, rows in CLAIMS.items():
        s = by_key.get(key)
        if s is None or s.error:
            missing.append(key)
            continue
        source = "recorded run (see its section)" if s.recorded else "this run"
        table.rows += [[*row[:-1], "-" if row[-1] == "not measurable" else source, row[-1]] for row in rows(s.data)]
    table.rows += [[*row[:-1], "-", row[-1]] for row in UNMEASURABLE]
    verdicts = Counter(row[-1].split(" (")[0].split(":")[0] for row in table.rows)
    built = verdicts.pop(rule.BY_CONSTRUCTION, 0)
    text = ("Each row is a claim of the paper (where it makes it), what we measure, the paper's number, ours, where "
            "our numbers come from, and a verdict computed from the numbers by a stated rule "
            "(mazeplan.experiments.verdicts): 'agrees' / 'partly' / 'disagrees' by the share of cases where the "
            "claim holds (all, some, none); a claim that two things both occur disagrees when only one direction is "
            f"seen; 'fewer steps' claims by a two-sided sign test at p < {rule.ALPHA:g} ('not supported' when not "
            f"significant); 'varied significantly' as a spread of at least {100 * rule.VARIED_SHARE:g} % of the "
            f"panel's best; a factor agrees within {100 * rule.AGREE_WITHIN:g} % of the paper's, else 'ours is "
            "higher' or 'lower'; a speedup measured on other mazes against other baselines reproduces at most the "
            "direction (every setting above 1x), never the magnitude. The paper gives no absolute rewards, sizes "
            "or timings for its figures, so most claims are qualitative. Figure 9's rows are judged over every "
            "tuner seed: a maze counts for a case when the case holds in a strict majority of the seeds, a per-seed "
            "verdict stands when a strict majority of seeds reach it, and the spread over the seeds is shown. Rows "
            f"whose claim holds by construction (the configuration, a generator or a definition makes it so) say "
            f"'{rule.BY_CONSTRUCTION}' and count in no total. In all: "
            + ", ".join(f"{n} {v}" for v, n in verdicts.items())
            + (f"; {built} {rule.BY_CONSTRUCTION}, left out" if built else "") + ".")
    if missing:
        text += f" Not checked because the experiment failed or did not run: {', '.join(missing)}."
    return Section("agreement", "Where we agree with the paper, and where not", text, tables=[table],
                   data={"rows": table.rows, "verdicts": dict(verdicts), "by construction": built,
                         "missing": missing})
