"""Exact evaluation of successive policies on one state set by a sparse factorization kept across them.

Policy iteration on a maze whose cells loiter (a discount that hides the goal) meets one nearly
closed block of most of the states at every step, and factors it again each time. The systems
(I - gamma P_pi) v = r_pi of successive policies share more than their size:

- the sparsity pattern: every policy's rows lie inside the union over actions (zeros where the
  policy does not go), so a solver that separates analysis from factorization analyses it once
  (Intel MKL Pardiso, the optional ``mazeplan[pardiso]`` extra: one analysis, then about 0.12-0.16 s
  per factorization of 195,421 states against 0.33 s for SuperLU, measured on ``512-slip-g0.99``);
- most rows: late steps change the actions of a few states, k rows, and the Woodbury identity
  solves the new system with the last factorization and one solve with k + 1 right-hand sides,
  plus one step of iterative refinement (:data:`WOODBURY_MAX`).

Without the extra, or below :data:`PARDISO_MIN` states, SuperLU (SciPy) factors, with the same
reuse of factorizations. ``MAZEPLAN_FACTORIZATION=superlu`` (or ``pardiso``) chooses the solver.
"""

from __future__ import annotations

import glob
import importlib.util
import os
import sys
from typing import Any

import numpy as np

from mazeplan._kernels import blocks_np, pick

#: Below this many states SuperLU is used even where Pardiso is installed (its analysis costs
#: about 3 microseconds per state, once; a factorization by either is milliseconds here).
PARDISO_MIN = 20_000

#: The largest number of changed rows solved by a Woodbury update of the last factorization
#: instead of a new one, per solver (measured on 195,421 states, one thread: a SuperLU
#: factorization 0.33 s, a solve 16 ms; Pardiso 0.12-0.14 s and 9-20 ms; an update takes k + 2 solves).
WOODBURY_MAX = {"superlu": 12, "pardiso": 6}


def backend(n: int) -> str:
    """``"pardiso"`` or ``"superlu"``: the solver for ``n`` states (``MAZEPLAN_FACTORIZATION`` wins).

    Example:
        >>> backend(100)
        'superlu'
    """
    chosen = os.environ.get("MAZEPLAN_FACTORIZATION", "auto")
    if chosen in ("superlu", "pardiso"):
        return chosen
    if n < PARDISO_MIN or importlib.util.find_spec("pypardiso") is None:
        return "superlu"
    return "pardiso"


def _import_pardiso() -> Any:
    """pypardiso, pointed at the MKL runtime of this environment when it is there: otherwise its
    import searches every folder under the environment for it (0.5 s in ours)."""
    found = sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*")))
    if found:
        os.environ.setdefault("PYPARDISO_MKL_RT", found[0])
    import pypardiso

    return pypardiso


class FactoredPolicies:
    """Exact values of column ``k``'s successive policies on ``states``, reusing what carries over.

    Args:
        indptr, succ, prob: The compact MDP's outcome lists.
        states: The states solved (the others are boundary values, held fixed).  # [n] int64
        n_actions: Actions A.
        kind: ``"superlu"`` or ``"pardiso"``; default :func:`backend`.
    """

    def __init__(self, indptr: np.ndarray, succ: np.ndarray, prob: np.ndarray, states: np.ndarray,
                 n_actions: int, kind: str | None = None) -> None:
        self.indptr, self.succ, self.prob, self.states, self.n_actions = indptr, succ, prob, states, n_actions
        self.engaged = False  # set by the first solve: the caller may then skip cheaper ways
        self.chosen = kind
        self.kind = "superlu"
        self.factored: np.ndarray | None = None  # the data of the matrix last factored
        self._lu: Any = None
        self._order: np.ndarray | None = None  # SuperLU's fill-reducing order of the pattern (first factorization)
        self._permuted = False  # whether the kept SuperLU factors the matrix permuted by ``_order``
        self._pardiso: Any = None
        self.factorizations = 0
        self.updates = 0

    def _setup(self) -> None:
        """The union pattern (CSR, sorted indices) and where each outcome goes in it; on first use."""
        import scipy.sparse as sp

        indptr, succ, states, n_actions = self.indptr, self.succ, self.states, self.n_actions
        n_states = int(indptr.shape[0] - 1) // n_actions
        local = blocks_np.state_ids(n_states, n_states)
        local[states] = np.arange(states.size, dtype=local.dtype)
        rows, cols = pick("pattern", n_states).union_pattern(indptr, succ, states, local, n_actions)
        n = states.size
        union = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
        union.sum_duplicates()
        self.pattern = union
        self.kind = self.chosen or backend(n)
        local[states] = -1
        self.local = local  # scratch of -1 for blocks.block_system
        # a Woodbury update holds k + 1 columns of n values: at most 64 MB of them
        self.woodbury_max = min(WOODBURY_MAX[self.kind], 2**23 // max(n, 1) - 2)
        self.engaged = True

    def solve(self, reward: np.ndarray, gamma: np.ndarray, values: np.ndarray, policy: np.ndarray,
              k: int) -> np.ndarray:
        """Exact values on ``states`` of column ``k`` (``reward`` [S, A, K], ``gamma`` [K], ``values``
        and ``policy`` [S, K]; values off ``states`` are the boundary)."""
        if not self.engaged:
            self._setup()
        n_states = values.shape[0]
        blocks = pick("blocks", n_states)
        ptr, idx, vals, rhs, exit_mass = blocks.block_system(self.indptr, self.succ, self.prob, reward, gamma,
                                                              values, policy, k, self.states, self.local)
        data = np.zeros_like(self.pattern.data)
        pick("pattern", n_states).scatter(ptr, idx, vals, self.pattern.indptr, self.pattern.indices, data)
        if gamma[k] >= 1.0 and exit_mass <= 1e-12:  # closed: worth 0 if it earns nothing, else -inf
            return np.zeros(self.states.size) if not np.any(rhs) else np.full(self.states.size, -np.inf)
        if self.factored is not None:
            changed = np.flatnonzero(np.add.reduceat(data != self.factored, self.pattern.indptr[:-1]))
            if changed.size <= self.woodbury_max:
                self.updates += 1
                return self._woodbury(data, rhs, changed)
        self._factor(data)
        return self._solve(rhs[:, None])[:, 0]

    def close(self) -> None:
        """Free the factorization (Pardiso keeps it outside Python's memory until told)."""
        if self._pardiso is not None:
            self._pardiso.free_memory(everything=True)
            self._pardiso = None
        self._lu = self.factored = None

    def _factor(self, data: np.ndarray) -> None:
        self.factorizations += 1
        self.factored = data
        matrix = self.matrix(data)
        if self.kind == "superlu":
            import scipy.sparse.linalg as spla

            # an M-matrix needs no pivoting: diagonal pivots (measured on 512 x 512 with slip and loitering
            # cells, COLAMD with them beat COLAMD with partial pivoting, MMD on A'A and MMD on A' + A)
            if self._order is None:
                self._lu = spla.splu(matrix.tocsc(), diag_pivot_thresh=0.0)
                self._order = np.argsort(self._lu.perm_c)
                return
            # every matrix has the union pattern (zeros stored where a policy does not go), so the first
            # factorization's fill-reducing order serves the later ones: the matrix permuted by it, factored
            # in its own order (``512-slip-g0.99``: 0.25 s instead of 0.55 s, a fifth more fill)
            order = self._order
            self._lu = spla.splu(matrix[order][:, order].tocsc(), permc_spec="NATURAL", diag_pivot_thresh=0.0,
                                 options={"SymmetricMode": True})
            self._permuted = True
            return
        if self._pardiso is None:
            self._pardiso = _pardiso_solver(matrix)
        self._pardiso.set_phase(22)  # numerical factorization, on the analysis of the first call
        self._pardiso._call_pardiso(matrix, np.zeros((matrix.shape[0], 1)))

    def _solve(self, rhs: np.ndarray) -> np.ndarray:
        """The last factorization's solution for [n, m] right-hand sides."""
        if self.kind == "superlu" and self._permuted:
            out = np.empty_like(rhs, dtype=np.float64)
            out[self._order] = self._lu.solve(np.asfortranarray(rhs[self._order]))
            return out
        if self.kind == "superlu":
            return np.asarray(self._lu.solve(np.asfortranarray(rhs)))
        assert self.factored is not None
        self._pardiso.set_phase(33)
        return np.asarray(self._pardiso._call_pardiso(self.matrix(self.factored), np.asfortranarray(rhs)))

    def matrix(self, data: np.ndarray) -> Any:
        """The system matrix with ``data`` on the pattern (CSR)."""
        import scipy.sparse as sp

        return sp.csr_matrix((data, self.pattern.indices, self.pattern.indptr), shape=self.pattern.shape)

    def _woodbury(self, data: np.ndarray, rhs: np.ndarray, changed: np.ndarray) -> np.ndarray:
        """Solve A x = rhs where A differs from the factored A0 in the ``changed`` rows:
        x = y - Z (I + D Z)^-1 D y, y = A0^-1 rhs, Z = A0^-1 E, D = (A - A0)[changed] (E: their unit
        columns); then one step of iterative refinement with the same pieces."""
        assert self.factored is not None
        n, k = self.states.size, changed.size
        matrix = self.matrix(data)
        delta = (matrix - self.matrix(self.factored))[changed]
        unit = np.zeros((n, k + 1))
        unit[changed, np.arange(k)] = 1.0
        unit[:, k] = rhs
        solved = np.column_stack([self._solve(unit[:, j:j + 1]) for j in range(k + 1)])  # one at a time: faster
        z, y = solved[:, :k], solved[:, k]
        cap = np.eye(k) + delta @ z

        def correct(y: np.ndarray) -> np.ndarray:
            return y - z @ np.linalg.solve(cap, delta @ y) if k else y

        x = correct(y)
        return x + correct(self._solve((rhs - matrix @ x)[:, None])[:, 0])


#: Pardiso's settings (1-based, as its documentation numbers them; the others 0): our own values
#: (1), nested dissection (METIS, 2), pivots perturbed below 1e-13 (13), and no scaling (11) or
#: weighted matching (13), which an M-matrix with its dominant diagonal does not need. Measured on
#: the 195,421 states of ``512-slip-g0.99``: the same fill and accuracy as the defaults, a solve
#: 9-20 ms instead of 36 ms.
PARDISO_IPARM = {1: 1, 2: 2, 10: 13, 11: 0, 13: 0}


def _pardiso_solver(matrix: Any) -> Any:
    """A Pardiso solver (real nonsymmetric, :data:`PARDISO_IPARM`) with ``matrix``'s pattern
    analysed, on one thread: measured on ``512-slip-g0.99`` (2 cores), a whole solve took 3.3 s
    with one MKL thread and 4.1-4.5 s with two (its factorizations do not split well)."""
    import ctypes

    solver = _import_pardiso().PyPardisoSolver(mtype=11)
    for i, value in PARDISO_IPARM.items():
        solver.set_iparm(i, value)
    solver.libmkl.MKL_Set_Num_Threads(ctypes.c_int(1))
    solver._check_A(matrix)
    solver.set_phase(11)
    solver._call_pardiso(matrix, np.zeros((matrix.shape[0], 1)))
    return solver
