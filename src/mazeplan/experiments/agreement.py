"""Where our numbers agree with the paper's claims and where they do not: a row per claim, the
verdict computed from the numbers of the other sections (their ``data``)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import Any

from mazeplan.experiments.numbers import fmt
from mazeplan.experiments.report import Section, Table
from mazeplan.tune.outcome import SUCCESS_TOL

PAPER_MEAN, PAPER_PEAK = 1.48, 1.82
#: Verdicts; a measured factor within this relative distance of the paper's counts as agreeing.
AGREE_WITHIN = 0.1
Row = list[Any]


def factor_verdict(ours: float, paper: float) -> str:
    """'agrees' within :data:`AGREE_WITHIN` of the paper's factor, else which is higher.

    Example:
        >>> factor_verdict(2.13, 1.48), factor_verdict(1.5, 1.48), factor_verdict(0.9, 1.48)
        ('ours is higher', 'agrees', 'ours is lower')
    """
    if abs(ours - paper) <= AGREE_WITHIN * paper:
        return "agrees"
    return "ours is higher" if ours > paper else "ours is lower"


def share_verdict(hits: int, cases: int) -> str:
    """'agrees' when the claim holds in every case, 'partly' in some, 'disagrees' in none.

    Example:
        >>> share_verdict(5, 5), share_verdict(2, 5), share_verdict(0, 5), share_verdict(0, 0)
        ('agrees', 'partly', 'disagrees', 'not measurable')
    """
    if cases == 0:
        return "not measurable"
    return "agrees" if hits == cases else "partly" if hits else "disagrees"


def _maze_claims(d: dict[str, Any]) -> list[Row]:
    simple = d["simple"]
    hits, n = simple["tradeoff_seeds"], simple["seeds"]
    return [["Figure 2: the challenge is a closer lane with more speed bumps against a farther lane with fewer",
             "seeds whose multi-lane maze has that trade-off", "yes", f"{hits} of {n}", share_verdict(hits, n)]]


def _policy_claims(d: dict[str, Any]) -> list[Row]:
    runs, faster, best = d["runs"], d["faster"], d["best_path"]
    pairs = list(zip(runs[0::2], runs[1::2]))  # (low, high) of one maze, seed and gamma
    differ = [(lo, hi) for lo, hi in pairs if lo["differs"]]
    fewer = sum(hi["obstacles"] < lo["obstacles"] for lo, hi in differ)
    never_more = all(hi["obstacles"] <= lo["obstacles"] for lo, hi in pairs)
    g, r = faster["goal-directed"], faster["random"]
    loss = [hi["reference reward"] - lo["reference reward"] for lo, hi in differ]
    converged = sum(x["converged"] for x in runs)
    reached = sum(x["reached"] for x in runs)
    return [
        ["Figures 6-8: the low- and high-penalty policies take different paths", "maze/seed/gamma cases where "
         "the paths differ", "yes", f"{len(differ)} of {len(pairs)}", "agrees" if differ else "disagrees"],
        ["Section IV: the high-penalty policy's path encounters fewer obstacles", "cases with different paths where "
         "the high-penalty path hits fewer obstacles (never more in any case)", "yes",
         f"{fewer} of {len(differ)}" + ("" if never_more else "; more in some case"),
         share_verdict(fewer, len(differ)) if never_more else "partly"],
        ["Section IV: the high-penalty policy finds the optimal path more quickly; the low-penalty one may take "
         "longer to converge", "policy-iteration improvement steps, low against high penalty (median)", "high faster",
         f"goal-directed start: {fmt(g['low']['median'])} against {fmt(g['high']['median'])}, high fewer in "
         f"{g['high_fewer']} of {g['cases']}; random start: {fmt(r['low']['median'])} against "
         f"{fmt(r['high']['median'])}, high fewer in {r['high_fewer']} of {r['cases']}",
         "disagrees (contradiction: low penalty converges faster)"
         if g["low_fewer"] + r["low_fewer"] > g["high_fewer"] + r["high_fewer"] else
         share_verdict(g["high_fewer"] + r["high_fewer"], g["cases"] + r["cases"])],
        ["Figure 8: the best path is the one with the highest reward and the fewest steps", "multi-modal seeds "
         "with different paths where the path of higher reference reward is also the shorter", "yes",
         f"{best['best_is_shortest']} of {best['paths_differ']}", share_verdict(best["best_is_shortest"],
                                                                               best["paths_differ"])],
        ["Section IV: wrong penalties or discount lead to a suboptimal solution, or none at all",
         "reference reward lost by the low-penalty path where the paths differ; solves that converged",
         "may happen", (f"{fmt(min(loss))} to {fmt(max(loss))} lost; " if loss else "no differing paths; ")
         + f"{converged} of {len(runs)} converged", "partly: suboptimal yes, non-convergence never seen"
         if loss and converged == len(runs) else "partly" if loss else "disagrees"],
        ["Section II: a robot trained by policy iteration finds the goal in a high percentage of trials",
         "planned paths that reach the goal (deterministic moves)", "high", f"{reached} of {len(runs)}",
         share_verdict(reached, len(runs))],
        ["Section IV: the low-penalty policy explores more of the maze", "-", "yes",
         "policy iteration evaluates every state at every sweep whatever the rewards; there is no exploration to "
         "count", "not measurable"],
    ]


def _convergence_claims(d: dict[str, Any]) -> list[Row]:
    gap, scaling = d["max_value_gap_to_exact"], d["scaling"]
    paper_gap = gap["PI (paper: iterative evaluation)"]
    vi_gap = max(v for k, v in gap.items() if k.startswith("VI"))
    k = scaling["exponent"]
    return [
        ["Section II-B: policy evaluation can be solved directly as |S| linear equations",
         "largest |V| difference between exact (linear solve) and iterative evaluation, over the gammas", "yes",
         f"{paper_gap:.1e}", "agrees" if paper_gap < 1e-4 else "disagrees"],
        ["Section II-C: greedy improvement may converge to a local maximum, missing the global one",
         "largest |V| difference between policy iteration and value iteration (the Bellman optimum)", "may happen",
         f"{max(paper_gap, vi_gap):.1e}: the same optimum at every gamma",
         "disagrees" if max(paper_gap, vi_gap) < 1e-4 else "agrees"],
        ["Section II: the cost of policy iteration scales quadratically with the design space", "reading the design "
         "space as the states: exponent k of time ~ states^k, the paper's "
         f"policy iteration on {len(scaling['states'])} multi-modal mazes of {scaling['states'][0]}-"
         f"{scaling['states'][-1]} states", "k = 2", f"k = {k:.2f}",
         "agrees" if abs(k - 2) <= 0.3 else "ours is lower" if k < 2 else "ours is higher"],
    ]


def _scores(v: dict[str, Any]) -> dict[str, list[float]]:
    """Per discount, one score per reward policy, higher is better (reward, or minus cost)."""
    if "reward" in v:
        return {g: list(map(float, xs)) for g, xs in v["reward"].items()}
    return {g: [-float(x) for x in xs] for g, xs in v["cost"].items()}


def _gamma_claims(d: dict[str, Any]) -> list[Row]:
    panels = {k: v for k, v in d.items() if isinstance(v, dict) and ("cost" in v or "reward" in v)}
    if not panels:
        return []
    n = len(panels)
    winners: dict[str, list[str]] = {}
    untied_winners: dict[str, set[str]] = {}
    flat = low_all = 0
    low_better = high_better = changed = pairs = 0
    for v in panels.values():
        scores = _scores(v)
        lo, hi = scores.values()
        best = v.get("best") or {g: f"R{xs.index(max(xs))}" for g, xs in scores.items()}  # ties: the lower R
        # a reward difference below what a success probability of 1e-3 is worth (the outcome order's
        # tolerance) is no difference; without a goal reward, a relative 1e-9
        tol = SUCCESS_TOL * float(v["goal_reward"]) if "goal_reward" in v else 1e-9 * max(
            1.0, *(abs(x) for xs in scores.values() for x in xs))
        for g, xs in scores.items():
            w = best[g]
            winners.setdefault(g, []).append(w)
            if sum(x >= max(xs) - tol for x in xs) == 1:
                untied_winners.setdefault(g, set()).add(w)
        flat += all(max(xs) - min(xs) <= tol for xs in scores.values())
        low_all += all(a > b + tol for a, b in zip(lo, hi))
        low_better += max(lo) > max(hi) + tol
        high_better += max(hi) > max(lo) + tol
        changed += sum(abs(a - b) > tol for a, b in zip(lo, hi))
        pairs += len(lo)
    distinct = {g: len(set(w)) for g, w in winners.items()}
    untied = {g: len(untied_winners.get(g, set())) for g in winners}
    top = {g: Counter(w).most_common(1)[0] for g, w in winners.items()}
    n_policies = {len(v["policies"]) for v in panels.values()}
    return [
        ["Section V: eight large mazes of the same size; the auto-tuner's top 12 reward policies R0-R11",
         "mazes; reward policies per maze", "8; 12", f"{n}; {', '.join(map(str, sorted(n_policies)))}",
         "agrees" if n == 8 and n_policies == {12} else "partly"],
        ["Section V: the reward policy with the highest accumulated reward differs from maze to maze",
         "distinct winners (the largest reference reward, Figure 9's table) over the mazes at each gamma, and how "
         "many of them win without a tie", "yes",
         "; ".join(f"{g}: {distinct[g]} distinct, {untied[g]} untied, the most frequent {top[g][0]} on {top[g][1]} "
                   f"of {n}" for g in distinct),
         "agrees" if all(u > 1 for u in untied.values()) else "partly: some winners are decided by ties"
         if any(x > 1 for x in distinct.values()) else "disagrees"],
        ["Section V: the accumulated rewards varied significantly across reward policies and mazes",
         "panels of Figure 9 in which all 12 policies score the same at both gammas", "none",
         f"{flat} of {n} flat", "agrees" if flat == 0 else "partly" if flat < n else "disagrees"],
        ["Section V: better at low gamma on some mazes, at high gamma on others", "mazes where the best policy "
         "scores higher at low / at high gamma (by more than 1e-3 of the goal reward)", "both occur",
         f"low {low_better}, high {high_better}, tied {n - low_better - high_better} of {n}",
         "agrees" if low_better and high_better else "partly: one discount never wins" if low_better or high_better
         else "disagrees"],
        ["Section V: certain mazes score higher across all policies at low gamma (which the paper reads as "
         "far-sighted policies winning, though a low gamma is near-sighted)", "mazes where every policy scores "
         "higher at low gamma", "some", f"{low_all} of {n}", "agrees" if low_all else "disagrees"],
        ["Section V: the choice of discount factor has a significant impact", "(maze, policy) pairs whose score "
         "changes between the two gammas", "yes", f"{changed} of {pairs}",
         "agrees" if changed * 2 > pairs else "partly" if changed else "disagrees"],
    ]


def _speedup_claims(d: dict[str, Any]) -> list[Row]:
    test = d["summary"]["speedup"]["test"]
    main = test["ordinal_vs_random"]["0.01"]
    others = ", ".join(f"{fmt(test[k]['0.01']['geomean'])}x over {k.split('_vs_')[1].upper()}"
                       for k in ("ordinal_vs_tpe",) if k in test)
    oracle = test.get("oracle_vs_random", {}).get("0.01")
    ceiling = f"; the oracle's ceiling over random: {fmt(oracle['geomean'])}x" if oracle else ""
    metric = ("evaluations to reach a design within 1 % of the exhaustive best, random search / ordinal (geometric "
              "mean over the held-out mazes)")
    rows = [
        ["Abstract, Sections I and VII: 1.48x average speedup of design-space exploration over heuristics", metric,
         f"{PAPER_MEAN}x", f"{fmt(main['geomean'])}x over random" + (f", {others}" if others else "") + ceiling,
         factor_verdict(main["geomean"], PAPER_MEAN)],
        ["Abstract: 1.82x peak speedup", metric.replace("geometric mean over", "largest of"), f"{PAPER_PEAK}x",
         f"{fmt(main['peak'])}x over random", factor_verdict(main["peak"], PAPER_PEAK)],
    ]
    if "ordinal_vs_grid" in test:
        grid = test["ordinal_vs_grid"]["0.01"]["geomean"]
        rows.append(["Section I: a brute-force search yields non-optimal solutions, prone to local minima",
                     "exhaustive grid search: evaluations to the target against the ordinal tuner's", "yes",
                     f"grid finds the exact best when run to the end, after {fmt(grid)}x more evaluations",
                     "partly: slower, never non-optimal"])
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
    """Compare the claims of the paper with the numbers of the other sections."""
    by_key = {s.key: s for s in sections}
    table = Table(["claim of the paper", "metric", "paper", "ours", "verdict"], [],
                  "The paper's claims against our measurements")
    missing = []
    for key, rows in CLAIMS.items():
        s = by_key.get(key)
        if s is None or s.error:
            missing.append(key)
            continue
        table.rows += rows(s.data)
    table.rows += UNMEASURABLE
    verdicts = Counter(row[-1].split(" (")[0].split(":")[0] for row in table.rows)
    text = ("Each row is a claim of the paper (where it makes it), what we measure, the paper's number, ours, and a "
            "verdict that follows from the two: 'agrees', 'partly', 'disagrees', 'ours is higher' or 'ours is "
            "lower' for a number, 'not measurable'. The paper gives no absolute rewards, sizes or timings for its "
            "figures, so most claims are qualitative. In all: " + ", ".join(f"{n} {v}" for v, n in verdicts.items())
            + ".")
    if missing:
        text += f" Not checked because the experiment failed or did not run: {', '.join(missing)}."
    return Section("agreement", "Where we agree with the paper, and where not", text, tables=[table],
                   data={"rows": table.rows, "verdicts": dict(verdicts), "missing": missing})
