"""The agreement table's rules: each verdict is a function of the numbers it judges, stated here
once (and tested on small tables), so that no verdict is a hand-written string.

The words: 'agrees', 'partly', 'disagrees', 'not supported' (no significant difference where the
paper claims one), 'ours is higher' / 'ours is lower' (a factor), 'direction reproduced, magnitude
not comparable' (a speedup on another problem against other baselines), 'not measurable'.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TypeVar

from scipy.stats import binomtest

T = TypeVar("T")

#: How every verdict starts (what follows a colon or a parenthesis says why).
WORDS = ("agrees", "partly", "disagrees", "not supported", "ours is higher", "ours is lower",
         "direction reproduced, magnitude not comparable", "not measurable", "by construction")
#: The verdict of a row whose claim holds by construction; such rows count in no total.
BY_CONSTRUCTION = "by construction"
#: A measured factor within this relative distance of the paper's agrees with it.
AGREE_WITHIN = 0.1
#: Significance level of the sign tests.
ALPHA = 0.05
#: "Varied significantly": a panel whose policies' scores spread over at least this share of the
#: panel's best (largest minus smallest, over the largest's magnitude) varies.
VARIED_SHARE = 0.05


def share(hits: int, cases: int) -> str:
    """'agrees' when the claim holds in every case, 'partly' in some, 'disagrees' in none.

    Example:
        >>> share(5, 5), share(2, 5), share(0, 5), share(0, 0)
        ('agrees', 'partly', 'disagrees', 'not measurable')
    """
    if cases == 0:
        return "not measurable"
    return "agrees" if hits == cases else "partly" if hits else "disagrees"


def factor(ours: float, paper: float) -> str:
    """'agrees' within :data:`AGREE_WITHIN` of the paper's factor, else which is higher.

    Example:
        >>> factor(2.13, 1.48), factor(1.5, 1.48), factor(0.9, 1.48)
        ('ours is higher', 'agrees', 'ours is lower')
    """
    if abs(ours - paper) <= AGREE_WITHIN * paper:
        return "agrees"
    return "ours is higher" if ours > paper else "ours is lower"


def both_directions(first: int, second: int) -> str:
    """A claim that both of two outcomes occur ("better at low gamma on some mazes, at high on others"):
    'agrees' when both are seen, 'disagrees' when only one direction (or neither) is.

    Example:
        >>> both_directions(2, 3), both_directions(0, 5), both_directions(0, 0)
        ('agrees', 'disagrees: only one direction seen', 'disagrees: neither seen')
    """
    if first and second:
        return "agrees"
    return "disagrees: only one direction seen" if first or second else "disagrees: neither seen"


def sign_test(wins: int, losses: int) -> float:
    """Two-sided sign test of ``wins`` against ``losses`` (ties left out): the p-value of a split at
    least this uneven if each untied case were a fair coin (scipy's ``binomtest``).

    Example:
        >>> round(sign_test(12, 6), 3), round(sign_test(4, 16), 3), sign_test(0, 0)
        (0.238, 0.012, 1.0)
    """
    n = wins + losses
    return float(binomtest(wins, n, 0.5).pvalue) if n else 1.0


def claimed_fewer(claimed: int, other: int) -> str:
    """The paper claims one arm needs fewer steps: it 'agrees' when that arm needs fewer in significantly
    more cases (sign test at :data:`ALPHA`), 'disagrees' when the other arm does, else 'not supported'.

    Example:
        >>> claimed_fewer(16, 4), claimed_fewer(4, 16)
        ('agrees (sign test p = 0.012)', 'disagrees: the other arm needs fewer (sign test p = 0.012)')
        >>> claimed_fewer(6, 12)
        'not supported: no significant difference (sign test p = 0.24)'
    """
    p = sign_test(claimed, other)
    tail = f"sign test p = {p:.2g}"
    if p < ALPHA:
        return f"agrees ({tail})" if claimed > other else f"disagrees: the other arm needs fewer ({tail})"
    return f"not supported: no significant difference ({tail})"


def relative_spread(scores: Sequence[float]) -> float:
    """(largest - smallest) / |largest| of one panel's scores (0 when the largest is 0 and all are equal).

    Example:
        >>> relative_spread([100.0, 90.0, 95.0]), relative_spread([5.0, 5.0])
        (0.1, 0.0)
    """
    hi, lo = max(scores), min(scores)
    return (hi - lo) / abs(hi) if hi else (0.0 if hi == lo else float("inf"))


def varied(spreads: Sequence[float], threshold: float = VARIED_SHARE) -> str:
    """'Varied significantly': 'agrees' when every panel's relative spread reaches ``threshold``, 'partly'
    when some do, 'disagrees' when none does.

    Example:
        >>> varied([0.2, 0.06]), varied([0.2, 0.01]), varied([0.01, 0.0]), varied([])
        ('agrees', 'partly', 'disagrees', 'not measurable')
    """
    return share(sum(s >= threshold for s in spreads), len(spreads))


def below(x: float, limit: float) -> str:
    """'agrees' when ``x`` is below ``limit`` (e.g. a value gap that should be zero).

    Example:
        >>> below(1e-9, 1e-4), below(0.1, 1e-4)
        ('agrees', 'disagrees')
    """
    return "agrees" if x < limit else "disagrees"


def exponent(k: float, paper: float, within: float = 0.3) -> str:
    """A scaling exponent against the paper's: 'agrees' within ``within``, else which is higher.

    Example:
        >>> exponent(1.9, 2.0), exponent(0.76, 2.0), exponent(2.5, 2.0)
        ('agrees', 'ours is lower', 'ours is higher')
    """
    if abs(k - paper) <= within:
        return "agrees"
    return "ours is lower" if k < paper else "ours is higher"


def direction(speedups: Sequence[float]) -> str:
    """A speedup claim measured on another problem against other baselines: the direction is reproduced
    when every measured speedup exceeds 1x, partly when some do; the magnitudes are never comparable.

    Example:
        >>> direction([8.1, 1.4]), direction([8.1, 0.61])
        ('direction reproduced, magnitude not comparable', 'partly: direction in 1 of 2, magnitude not comparable')
        >>> direction([0.5])
        'disagrees: never faster'
    """
    faster = sum(s > 1 for s in speedups)
    if not speedups:
        return "not measurable"
    if faster == len(speedups):
        return "direction reproduced, magnitude not comparable"
    return f"partly: direction in {faster} of {len(speedups)}, magnitude not comparable" if faster else \
        "disagrees: never faster"


def brute_force(reached_exact: int, mazes: int, slower: Sequence[float]) -> str:
    """"Brute force yields non-optimal solutions": exhaustive search reaching the exact best on every maze
    contradicts it ('disagrees'), whatever its speed; missing it on some maze 'agrees' (on all) or 'partly'.

    Example:
        >>> brute_force(8, 8, [17.6, 24.5]), brute_force(6, 8, [3.0]), brute_force(0, 8, [2.0])
        ('disagrees: always exact, only slower', 'partly', 'agrees')
    """
    if mazes == 0:
        return "not measurable"
    if reached_exact == mazes:
        return "disagrees: always exact, only slower" if all(s > 1 for s in slower) else "disagrees"
    return "agrees" if reached_exact == 0 else "partly"


def occurs(cases: int) -> str:
    """A claim that something happens (on some maze): 'agrees' when it is seen at least once.

    Example:
        >>> occurs(3), occurs(0)
        ('agrees', 'disagrees')
    """
    return "agrees" if cases else "disagrees"


def majority(hits: int, cases: int) -> str:
    """'agrees' when the claim holds in more than half the cases, 'partly' in some, 'disagrees' in none.

    Example:
        >>> majority(6, 10), majority(5, 10), majority(0, 10), majority(0, 0)
        ('agrees', 'partly', 'disagrees', 'not measurable')
    """
    if cases == 0:
        return "not measurable"
    return "agrees" if 2 * hits > cases else "partly" if hits else "disagrees"


def seen(counts: dict[str, int]) -> str:
    """A claim that any of several things may happen: 'agrees' when all are seen, 'partly' naming those
    seen, 'disagrees' when none is.

    Example:
        >>> seen({"suboptimal": 4, "non-convergence": 0})
        'partly: suboptimal seen, non-convergence never'
    """
    yes = [k for k, n in counts.items() if n]
    no = [k for k, n in counts.items() if not n]
    if not no:
        return "agrees"
    return f"partly: {', '.join(yes)} seen, {', '.join(no)} never" if yes else "disagrees"


def winners_differ(distinct: Sequence[int], untied: Sequence[int]) -> str:
    """"The best policy differs from maze to maze", per discount: 'agrees' when at every discount more than
    one policy wins without a tie, 'partly' when winners differ only through ties, else 'disagrees'.

    Example:
        >>> winners_differ([3, 4], [2, 2]), winners_differ([3, 1], [0, 0]), winners_differ([1, 1], [1, 1])
        ('agrees', 'partly: some winners are decided by ties', 'disagrees')
    """
    if all(u > 1 for u in untied):
        return "agrees"
    return "partly: some winners are decided by ties" if any(d > 1 for d in distinct) else "disagrees"


def by_construction(why: str, verdict: str) -> str:
    """A claim that holds by construction (the configuration, a generator or a definition makes it so): said
    so, with why and what the rule would have said; such rows count in no agreement total.

    Example:
        >>> by_construction("set by the configuration", "agrees")
        'by construction (set by the configuration; the rule would say: agrees)'
    """
    return f"{BY_CONSTRUCTION} ({why}; the rule would say: {verdict})"


def seed_majority(cases: Sequence[T], tie: T) -> T:
    """What holds in a strict majority of the tuner seeds, else ``tie``: the rule, written before the runs, for a
    case judged per seed (a maze counts for an arm when it wins in a majority of seeds).

    Example:
        >>> seed_majority(["low", "low", "high"], "tie"), seed_majority(["low", "high"], "tie")
        ('low', 'tie')
        >>> seed_majority([True, False, True], False)
        True
    """
    best = max(set(cases), key=list(cases).count) if cases else tie
    return best if 2 * list(cases).count(best) > len(cases) else tie


def over_seeds(verdicts: Sequence[str]) -> str:
    """A verdict reached per tuner seed: the one of a strict majority of seeds, else 'partly: the seeds
    disagree' naming each.

    Example:
        >>> over_seeds(["agrees", "agrees", "disagrees"]), over_seeds(["agrees"])
        ('agrees', 'agrees')
        >>> over_seeds(["agrees", "disagrees"])
        'partly: the seeds disagree (agrees, disagrees)'
    """
    top = seed_majority(verdicts, None)
    return str(top) if top is not None else f"partly: the seeds disagree ({', '.join(verdicts)})"
