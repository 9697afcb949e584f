"""What of the paper this report does not reproduce, and why: a section of its own, so that nothing is
left out without a word."""

from __future__ import annotations

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.report import Section, Table

#: (what, what the paper shows, why it is not reproduced) for each part of the paper left out.
NOT_REPRODUCED = [
    ("Figure 1", "a flowchart of the method (the auto-tuner proposes a reward policy and discount, policy "
                 "iteration plans with it, the outcome goes back to the tuner)",
     "a diagram, not a result: there is nothing to measure. The loop it draws is what `mazeplan tune` runs; the "
     "design space and scoring world are in 'Our choices'"),
    ("Table I", "the paper's list of symbols and parameters (states, actions, rewards, the discount factor gamma, "
                "the threshold theta), with no values",
     "a glossary, not a measurement: it gives no numbers to compare. Our values for each symbol are in 'Our "
     "choices'; the one statement it settles (gamma is the discount factor of Equations 1-2, not a learning rate) "
     "is a row of the agreement table"),
    ("Section VI's comparison with flexible policy iteration (Gao et al.)", "a claim of faster convergence with "
     "fewer resources", "we have no implementation of Gao et al.'s method to run; the agreement table marks the "
     "claim 'not measurable'"),
]


def not_reproduced(config: PaperConfig) -> Section:
    """The parts of the paper this report does not reproduce, each with why."""
    table = Table(["part of the paper", "what it shows", "why not reproduced"], [list(r) for r in NOT_REPRODUCED],
                  "Left out, and why")
    return Section("not_reproduced", "Not reproduced", "Every figure and claim of the paper not listed here has a "
                   "section or an agreement row above; these parts are left out on purpose.", tables=[table],
                   data={"rows": [list(r) for r in NOT_REPRODUCED]})
