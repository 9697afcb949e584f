"""The tuner benchmark (``mazeplan bench tuner``, ``mazeplan bench tuner-ask``).

- :mod:`~mazeplan.bench.tuner.suites`: the candidate mazes and their sites (true worlds), by rule;
- :mod:`~mazeplan.bench.tuner.truth`: exhaustive ground-truth tables and the evaluator that answers from them;
- :mod:`~mazeplan.bench.tuner.select`: which candidates enter a suite, decided from ground truth alone;
- :mod:`~mazeplan.bench.tuner.runs`: one strategy's run on one maze, and the summaries over seeds;
- :mod:`~mazeplan.bench.tuner.record`: the recorded result, its tables and figures;
- :mod:`~mazeplan.bench.tuner.benchmark`: the driver; :mod:`~mazeplan.bench.tuner.ask`: the speed of one step.
"""
