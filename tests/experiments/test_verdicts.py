"""The agreement table's rules, one test each on a small table of numbers (the p-values against a
binomial computed here by hand, not against scipy's own output)."""

from __future__ import annotations

from math import comb

import pytest

from mazeplan.experiments import verdicts as rule


def _two_sided_sign_p(wins: int, losses: int) -> float:
    """Two-sided exact sign test by hand: twice the smaller tail of Binomial(n, 1/2), at most 1."""
    n, k = wins + losses, min(wins, losses)
    return min(1.0, 2 * sum(comb(n, i) for i in range(k + 1)) / 2**n)


@pytest.mark.parametrize(("hits", "cases", "verdict"), [(5, 5, "agrees"), (3, 5, "partly"), (0, 5, "disagrees"),
                                                        (0, 0, "not measurable")])
def test_share_all_some_none(hits, cases, verdict):
    assert rule.share(hits, cases) == verdict


@pytest.mark.parametrize(("hits", "cases", "verdict"), [(6, 10, "agrees"), (5, 10, "partly"), (0, 10, "disagrees")])
def test_majority_needs_more_than_half(hits, cases, verdict):
    assert rule.majority(hits, cases) == verdict


def test_factor_within_ten_percent():
    table = {1.48: "agrees", 1.6: "agrees", 1.7: "ours is higher", 1.3: "ours is lower"}
    assert {x: rule.factor(x, 1.48) for x in table} == table


def test_both_directions_needs_both():
    # issue 19 item 5: "low 0, high 5" is one direction only
    assert rule.both_directions(0, 5) == "disagrees: only one direction seen"
    assert rule.both_directions(1, 5) == "agrees"
    assert rule.both_directions(0, 0) == "disagrees: neither seen"


@pytest.mark.parametrize(("wins", "losses"), [(12, 6), (4, 16), (5, 5), (9, 0), (0, 0)])
def test_sign_test_is_the_exact_binomial(wins, losses):
    expected = _two_sided_sign_p(wins, losses) if wins + losses else 1.0
    assert rule.sign_test(wins, losses) == pytest.approx(expected, rel=1e-9)


def test_claimed_fewer_by_the_sign_test():
    # the random-start numbers: 12 low fewer, 6 high fewer (p 0.24); sweeps 16 against 4 (p 0.012)
    assert rule.claimed_fewer(6, 12).startswith("not supported") and "p = 0.24" in rule.claimed_fewer(6, 12)
    assert rule.claimed_fewer(4, 16).startswith("disagrees") and "p = 0.012" in rule.claimed_fewer(4, 16)
    assert rule.claimed_fewer(16, 4).startswith("agrees")


def test_varied_is_a_spread_relative_to_the_best():
    panels = [[100.0, 90.0], [100.0, 99.0], [50.0, 50.0]]
    spreads = [rule.relative_spread(p) for p in panels]
    assert spreads == pytest.approx([0.1, 0.01, 0.0])
    assert rule.varied(spreads) == "partly"
    assert rule.varied(spreads[:1]) == "agrees" and rule.varied(spreads[1:]) == "disagrees"
    assert rule.relative_spread([-10.0, -20.0]) == pytest.approx(1.0)  # negative scores: over |best|


def test_below_and_occurs_and_exponent():
    assert (rule.below(3e-9, 1e-4), rule.below(2e-4, 1e-4)) == ("agrees", "disagrees")
    assert (rule.occurs(1), rule.occurs(0)) == ("agrees", "disagrees")
    assert [rule.exponent(k, 2.0) for k in (1.75, 2.25, 1.6, 2.4)] == ["agrees", "agrees", "ours is lower",
                                                                         "ours is higher"]


def test_direction_only_from_every_setting():
    # issue 19 item 4: 8.13x over random but 0.61x at eps 0 out of distribution
    assert rule.direction([8.13, 1.96, 1.43]) == "direction reproduced, magnitude not comparable"
    assert rule.direction([8.13, 1.96, 0.61]) == "partly: direction in 2 of 3, magnitude not comparable"
    assert rule.direction([0.9]) == "disagrees: never faster"
    assert rule.direction([]) == "not measurable"


def test_brute_force_from_how_often_it_is_exact():
    assert rule.brute_force(8, 8, [17.6, 24.5]) == "disagrees: always exact, only slower"
    assert rule.brute_force(8, 8, [0.5]) == "disagrees"
    assert rule.brute_force(3, 8, [17.6]) == "partly"
    assert rule.brute_force(0, 8, [17.6]) == "agrees"


def test_seen_names_what_was_seen():
    assert rule.seen({"suboptimal": 4, "non-convergence": 0}) == "partly: suboptimal seen, non-convergence never"
    assert rule.seen({"suboptimal": 4, "non-convergence": 1}) == "agrees"
    assert rule.seen({"suboptimal": 0, "non-convergence": 0}) == "disagrees"


def test_winners_differ_without_ties():
    assert rule.winners_differ([3, 4], [2, 2]) == "agrees"
    assert rule.winners_differ([3, 1], [1, 0]) == "partly: some winners are decided by ties"
    assert rule.winners_differ([1, 1], [1, 1]) == "disagrees"


def test_every_rule_answers_with_one_of_the_stated_words():
    answers = [rule.share(1, 2), rule.factor(2.0, 1.48), rule.both_directions(0, 1), rule.claimed_fewer(6, 12),
               rule.varied([0.1]), rule.below(1.0, 2.0), rule.exponent(1.0, 2.0), rule.direction([2.0, 0.5]),
               rule.brute_force(8, 8, [2.0]), rule.occurs(0), rule.majority(0, 0), rule.seen({"a": 1, "b": 0}),
               rule.winners_differ([2], [2]), rule.direction([2.0])]
    assert all(a.startswith(rule.WORDS) for a in answers), answers
