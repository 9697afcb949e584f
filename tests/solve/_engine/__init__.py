"""The solver engine's internals (columns, structured and factored evaluation, threads) tested directly."""
