"""Our choices: every number the experiments need that the paper does not give, in one table,
read from the code that uses it (so the table cannot drift from what ran)."""

from __future__ import annotations

from mazeplan.dynamics import Dynamics
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.convergence import OIL_SLIP, SOLVERS
from mazeplan.experiments.gamma_study import PER_MAZE, study_mazes
from mazeplan.experiments.numbers import fmt
from mazeplan.experiments.paper_mazes import PAPER_GAMMA, PAPER_SOLVER, paper_mazes
from mazeplan.experiments.policies import JUDGE, TABLE_GAMMAS
from mazeplan.experiments.report import Section, Table
from mazeplan.plot.style import VALUE_CMAP
from mazeplan.rewards import RewardPolicy
from mazeplan.tune import default_space
from mazeplan.tune.outcome import SUCCESS_TOL
from mazeplan.tune.scenario import Scenario

#: The rules for "best" in this report: Figure 9 (and the agreement rows built on it), and the tuner.
BEST_RULE = ("Figure 9 and its agreement rows: the largest reference reward (the maze's true costs plus a goal "
             "reward for arriving within the deadline, G = the deadline in moves x the dearest single move), ties "
             "to the lower R number; the tuner and the speedup benchmark: the highest success probability within "
             f"the deadline (in steps of {SUCCESS_TOL:g}), then the lowest expected true cost")


def describe_rewards(r: RewardPolicy) -> str:
    """One line: step, goal, wall bump and terrain penalties.

    Example:
        >>> describe_rewards(RewardPolicy.high_penalty())
        'step -1 per unit length, goal +200, wall bump -1, speed_bump -10, oil -5'
    """
    terrain = ", ".join(f"{k} {fmt(v)}" for k, v in r.penalty.items())
    return f"step {fmt(r.step)} per unit length, goal {r.goal:+g}, wall bump {fmt(r.wall_bump)}" + (
        f", {terrain}" if terrain else "")


def describe_dynamics(d: Dynamics) -> str:
    """One line: connectivity and slip.

    Example:
        >>> describe_dynamics(Dynamics(slip={"oil": 0.3}))
        '4-connected; a move started on oil slips with probability 0.3 (sideways)'
    """
    slips = ", ".join(f"on {k} slips with probability {fmt(p)}" for k, p in d.slip.items() if p > 0)
    return f"{d.connectivity}-connected; " + (f"a move started {slips} ({d.slip_model})" if slips else "no slip")


def describe_space() -> str:
    """The tuner's default design space: each knob and its levels."""
    space = default_space()
    parts = []
    for k in space.knobs:
        levels = "{" + ", ".join(fmt(v) for v in k.levels) + "}" if k.levels else f"[{fmt(k.low)}, {fmt(k.high)}]"  # type: ignore[arg-type]
        parts.append(f"{k.name} {levels}")
    return f"{space.size} points: " + "; ".join(parts)


def _span(xs: list[float], unit: str = "") -> str:
    lo, hi = min(xs), max(xs)
    return f"{fmt(lo)}{unit}" if lo == hi else f"{fmt(lo)}-{fmt(hi)}{unit}"


def describe_sites(config: PaperConfig) -> str:
    """The true worlds of Figure 9's mazes, read from the scenarios that ran (each maze has its own site)."""
    worlds = [sc for _, sc in study_mazes(config)]
    models = sorted({sc.true_dynamics.slip_model for sc in worlds})
    slips = [sc.true_dynamics.slip.get("oil", 0.0) for sc in worlds]
    bumps = [-sc.reference.penalty.get("speed_bump", 0.0) for sc in worlds]
    walls = [-sc.reference.wall_bump for sc in worlds]
    steps = [abs(sc.reference.step) for sc in worlds]
    return (f"each of the {len(worlds)} mazes its own site: {worlds[0].true_dynamics.connectivity}-connected moves, "
            f"a move started on oil slips with probability {_span(slips)} ({', '.join(models)}); true costs: "
            f"{_span(steps)} a move, {_span(bumps)} more on entering a speed bump, {_span(walls)} more for a wall "
            f"bump; deadline {_span([float(sc.horizon) for sc in worlds])} moves (per maze: "
            + ", ".join(f"slip {fmt(p)}, bump {fmt(b)}, {sc.horizon} moves" for p, b, sc in zip(slips, bumps, worlds))
            + "); the speedup benchmark's test mazes are these and more, each with its own site")


def choices(config: PaperConfig) -> Section:
    """The table of our choices."""
    low, high = RewardPolicy.low_penalty(), RewardPolicy.high_penalty()
    world = Scenario.default(paper_mazes(config)["complex"])
    (sr, sc), (cr, cc), (tr, tc) = config.simple_shape, config.complex_shape, config.study_shape
    rows = [
        ["low-penalty rewards", "'does not penalize obstacles heavily'; no numbers", describe_rewards(low)],
        ["high-penalty rewards", "'heavily penalizes obstacles'; no numbers", describe_rewards(high)],
        ["theta (evaluation threshold)", "'our threshold to halt computation'; no value",
         f"{PAPER_SOLVER.theta:g} in Figures 4-8; "
         f"{SOLVERS['PI (paper: iterative evaluation)'].theta:g} in the convergence study"],  # type: ignore[union-attr]
        ["gamma of Figures 4-8", "not given", f"{PAPER_GAMMA}; the policy table also {TABLE_GAMMAS[0]}"],
        ["low and high gamma of Figure 9", "'low' and 'high'", f"{config.low_gamma} and {config.high_gamma}"],
        ["gammas of the convergence study", "no such study", ", ".join(f"{g:g}" for g in config.gammas)],
        ["moves", "'actions'", f"Figures 2-8: {describe_dynamics(Dynamics.deterministic())}; convergence study: "
         f"{describe_dynamics(Dynamics(slip={'oil': OIL_SLIP}))}"],
        ["start policy of policy iteration", "'an initial, randomly generated policy'",
         "goal-directed (a shortest-path tree to the goal) for the figures; the convergence verdict (high against "
         "low penalty) is from a random start, as the paper's, with the goal-directed start beside it"],
        ["Algorithm 1's loop", "printed as 'while Delta < theta'", "sweep until Delta < theta (as printed the loop "
         "would never run)"],
        ["Algorithm 1's sweep direction", "one forward pass over the states per sweep", "sweeps alternate forward "
         "and backward over the states (Gauss-Seidel in both directions: values flow both ways along a corridor "
         "in one pair of sweeps)"],
        ["walled-off cells (pockets that reach no goal)", "not discussed: Algorithm 1 sweeps every state",
         "solved apart first, exactly (exact policy iteration on the pocket alone: its values do not depend on the "
         "rest), then the sweeps and improvement steps run over the cells that reach the goal; otherwise a pocket, "
         "which settles only at rate gamma, would set every sweep count near gamma 1. No arm of the convergence "
         "study runs Algorithm 1 exactly as printed (forward sweeps over every state)"],
        ["Algorithm 2's stop", "returns inside the loop over states", "after a full pass in which no state changed "
         "its action (an action is kept unless another is better by more than 1e-9, relative)"],
        ["mazes of Figures 2-8", "pictures, no sizes", f"multi-lane {sr} x {sc}, multi-modal {cr} x {cc} (our "
         f"generators), seeds {config.seed}-{config.seed + config.seeds - 1}; figures from seed {config.seed}"],
        ["mazes of Figure 9", "'eight large mazes of the same size'", f"{config.study_mazes} mazes of {tr} x {tc}"],
        ["design space of the tuner", "'reward policy and discount factor'", describe_space()],
        ["scoring worlds of Figure 9 and the speedup benchmark (the 'accumulated reward')", "not given",
         describe_sites(config)],
        ["default scoring world (`mazeplan tune` without a scenario file)", "not given",
         f"true moves: {describe_dynamics(world.true_dynamics)}; true costs: {describe_rewards(world.reference)}; "
         f"horizon: {world.horizon} moves on the {cr} x {cc} maze"],
        ["best reward policy", "'the highest accumulated reward'", BEST_RULE],
        ["heuristic baseline of the speedup", "'heuristics', 'the previous state of the art' (unnamed)",
         "random search (also grid search and Optuna's TPE), to reach a design within eps of the exhaustive best"],
        ["tuner budget per maze in Figure 9", "not given", f"{config.tuner_budget} evaluations per maze and "
         f"discount; {config.study_seeds} tuner seeds, each with its own pool and R0..R11 (the figure shows the "
         "first; the agreement rows are judged over all)"],
        ["Figure 9's pool", "'the top 12 reward policies'", f"each discount tuned alone (gamma fixed), the "
         f"{PER_MAZE} best distinct reward policies of each (maze, discount) search; R0..R11 the best mean rank"],
        ["judge of the low- and high-penalty paths (Figures 6-8)", "'the highest reward'",
         describe_rewards(JUDGE) + " (neither arm's rewards)"],
        ["colours", "'the darker the color, the higher the value'; 'the best path ... in red'",
         f"values: the {VALUE_CMAP} colormap (dark = high, as the paper); cells that cannot reach the goal grey; "
         "Figure 8: the path of the higher judge reward red; the one path of Figures 6 and 7 white with a black "
         "outline (red would not read on every value colour)"],
    ]
    table = Table(["what", "the paper", "we chose"], rows, "The paper does not give these numbers; we chose them")
    text = ("The paper describes its experiments in words; every number below is ours. Where the paper does say "
            "something, its words are quoted.")
    return Section("choices", "Our choices (not the paper's)", text, tables=[table],
                   data={"rows": rows, "best_rule": BEST_RULE})
