"""Benchmarks: mazeplan's solvers side by side with peer libraries and the search lower bound.

Run with ``mazeplan bench solvers`` (``make bench``). Peers are an optional extra
(``pip install mazeplan[bench]``); a missing peer is reported as such, never an error.
"""
