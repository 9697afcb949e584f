"""The tuner benchmark (``mazeplan bench tuner``, ``mazeplan bench tuner-ask``), on the drawn suites
of ``benchmarks/tuner/RULES.md``; the first rule's suites and runs are kept as data.

Bottom first:

- :mod:`~mazeplan.bench.tuner.suites`: the candidate mazes and their sites (true worlds);
- :mod:`~mazeplan.bench.tuner.truth`: ground-truth tables, their cache and difficulty figures, the evaluator
  that answers from them;
- :mod:`~mazeplan.bench.tuner.drawn`: the drawn suites' rule (every maze kept) and their strata;
- :mod:`~mazeplan.bench.tuner.first_rule`: the first rule's suites, read back from their data;
- :mod:`~mazeplan.bench.tuner.smac_peer`: SMAC3 as a peer strategy (an optional install);
- :mod:`~mazeplan.bench.tuner.runs`: one strategy's run on one maze, every strategy and seed on one maze, the
  oracle;
- :mod:`~mazeplan.bench.tuner.stats`: bootstrap intervals, aRT, ECDFs, regret at a budget;
- :mod:`~mazeplan.bench.tuner.summary`: what the runs sum up to, per maze, suite and stratum, and its tables;
- :mod:`~mazeplan.bench.tuner.record`: the result as written and its compact record (shipped as package data);
- :mod:`~mazeplan.bench.tuner.benchmark`: the driver (``mazeplan bench tuner``);
- :mod:`~mazeplan.bench.tuner.ask`: the speed of one step of the ordinal tuner (``mazeplan bench tuner-ask``).
"""
