"""The replanner against fresh solves of the changed maze, and against scipy's Dijkstra."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tests.solve.strategies import grid_mdps

from mazeplan import Dynamics, GridMDP, Maze, MazeplanError, PolicyIteration, RewardPolicy, parse_text
from mazeplan.replanning import Replanner, replan_solution

TERRAINS = ("free", "wall", "speed_bump", "oil")


@st.composite
def change_batches(draw: st.DrawFn, mdp: GridMDP, n_batches: int) -> list[dict[tuple[int, int], str]]:
    """Batches of cells (never the start or goal) set to a drawn terrain: walls added and removed, terrain swapped."""
    h, w = mdp.maze.shape
    cells = [(r, c) for r in range(h) for c in range(w) if (r, c) not in (mdp.maze.start, mdp.maze.goal)]
    if not cells:
        return []
    batch = st.dictionaries(st.sampled_from(cells), st.sampled_from(TERRAINS), min_size=1, max_size=4)
    return [draw(batch) for _ in range(n_batches)]


def check_same_as_fresh(mdp: GridMDP, replanned_values: np.ndarray, policy: np.ndarray,
                        unreachable: np.ndarray) -> None:
    """Values within tolerance of a fresh solve, the same unreachable states, and a policy greedy for the
    fresh values (the same policy up to ties)."""
    fresh = PolicyIteration.fast().solve(mdp)
    np.testing.assert_array_equal(unreachable, fresh.unreachable)
    finite = np.isfinite(fresh.values)
    np.testing.assert_array_equal(np.isfinite(replanned_values), finite)
    scale = max(1.0, float(np.abs(fresh.values[finite]).max(initial=0.0)))
    np.testing.assert_allclose(replanned_values[finite], fresh.values[finite], rtol=0, atol=1e-6 * scale)
    m = mdp.compact()
    live = np.flatnonzero(finite & ~m.terminal)
    v = np.where(finite, fresh.values, -1e300)

    def q_value(s: int, a: int) -> float:
        lo, hi = m.indptr[s * m.n_actions + a], m.indptr[s * m.n_actions + a + 1]
        return float(m.reward[s, a] + m.gamma * np.dot(m.prob[lo:hi], v[m.succ[lo:hi]]))

    q = np.array([[q_value(s, a) for a in range(m.n_actions)] for s in live]).reshape(-1, m.n_actions)
    if live.size:
        chosen = q[np.arange(live.size), policy[live]]
        assert np.all(chosen >= q.max(axis=1) - 1e-6 * scale)


def _solvable(mdp: GridMDP) -> bool:
    try:
        return bool(PolicyIteration.fast().solve(mdp).converged)
    except MazeplanError:  # ill posed at gamma = 1 (a free loop), or no terminal state reachable
        return False


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_replanning_matches_a_fresh_solve(data: st.DataObject) -> None:
    mdp = data.draw(grid_mdps(max_side=8, gammas=(0.9, 1.0)))
    if not _solvable(mdp):
        return
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    for changes in data.draw(change_batches(mdp, 3)):
        candidate = replanner.store.maze()
        terrain = np.array(candidate.terrain)
        for (r, c), name in changes.items():
            terrain[r, c] = candidate.legend.code(name)
        new = GridMDP(Maze(terrain, candidate.start, candidate.goal, candidate.legend), mdp.rewards, mdp.dynamics,
                      mdp.gamma)
        if not _solvable(new):
            continue
        report = replanner.replan(changes)
        assert replanner.mdp.maze == new.maze
        assert report.touched <= new.n_states
        sol = replanner.solution
        check_same_as_fresh(new, sol.values, sol.policy, sol.unreachable)


def _replan_against_fresh(mdp: GridMDP, batches: list[dict[tuple[int, int], str]]) -> None:
    """Replan ``batches`` in sequence, each checked against a fresh solve of the changed maze."""
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    for changes in batches:
        maze = replanner.store.maze()
        terrain = np.array(maze.terrain)
        for cell, name in changes.items():
            terrain[cell] = maze.legend.code(name)
        new = GridMDP(Maze(terrain, maze.start, maze.goal, maze.legend), mdp.rewards, mdp.dynamics, mdp.gamma)
        replanner.replan(changes)
        assert replanner.mdp.maze == new.maze
        sol = replanner.solution
        check_same_as_fresh(new, sol.values, sol.policy, sol.unreachable)


def test_a_pocket_opened_where_resting_in_it_stays_best() -> None:
    """Found by hypothesis (test_replanning_matches_a_fresh_solve): at gamma < 1 a change opens a walled-off
    pocket, but bumping into a wall forever stays the best for the pocket's far cell (0, 3), so its value holds
    and the region's certification took it out: its 'unreachable' flag stayed set, though a fresh solve finds a
    route to the goal from it. The repeated change of (0, 1) to the terrain it already has is part of the
    example."""
    terrain = np.array([[0, 1, 1, 0], [0, 1, 1, 3], [0, 0, 0, 1], [0, 2, 1, 2], [0, 2, 0, 0]], dtype=np.int8)
    dynamics = Dynamics(connectivity=4, slip={"free": 0.0, "oil": 0.3}, slip_model="sideways", deterministic_all=True)
    rewards = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0, penalty={"speed_bump": -6, "oil": -5})
    mdp = GridMDP(Maze(terrain, (0, 0), (4, 3)), rewards, dynamics, 0.9)
    _replan_against_fresh(mdp, [{(0, 1): "free"}, {(0, 1): "free"}, {(1, 2): "speed_bump"}])


def test_a_walled_in_cell_opened_at_gamma_below_one() -> None:
    """A cell opened inside walls, where resting earns what its unknown value was set to (0): it must be
    re-solved (and found unreachable), not kept."""
    mdp = GridMDP(parse_text("S....\n.###.\n.###.\n.###.\n....G"), RewardPolicy(step=0.0, goal=100.0, wall_bump=0.0),
                  Dynamics.deterministic(4), 0.9)
    _replan_against_fresh(mdp, [{(2, 2): "free"}, {(2, 2): "speed_bump"}, {(1, 2): "free"}])


def _shortest(mdp: GridMDP) -> np.ndarray:
    """Shortest number of moves to the goal of every state, by scipy's Dijkstra (inf where none).  # [S]"""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    moves = mdp.moves
    rows = np.repeat(np.arange(mdp.n_states), mdp.n_actions)[~moves.blocked.ravel()]
    graph = csr_matrix((np.ones(rows.size), (moves.target.ravel()[~moves.blocked.ravel()], rows)),
                       shape=(mdp.n_states, mdp.n_states))
    return np.asarray(dijkstra(graph, indices=mdp.goal_state))


def _check_against_dijkstra(replanner: Replanner) -> None:
    distance = _shortest(replanner.mdp)
    finite = np.isfinite(distance)
    np.testing.assert_allclose(replanner.solution.values[finite], -distance[finite], atol=1e-9)
    assert np.all(replanner.solution.unreachable == ~finite)


def test_one_wall_on_the_path_against_scipy_dijkstra() -> None:
    """Deterministic, gamma = 1, step -1: the values are minus the shortest distances, which scipy finds."""
    rng = np.random.default_rng(5)
    terrain = np.where(rng.random((30, 30)) < 0.2, 1, 0).astype(np.int8)
    terrain[0, 0] = terrain[-1, -1] = 0
    rewards = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0)
    mdp = GridMDP(Maze(terrain, (0, 0), (29, 29)), rewards, Dynamics.deterministic(4), 1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    path = [mdp.cell_of(s) for s in _policy_path(mdp, replanner.solution.policy)]
    for cell in path[3:-3:5]:
        replanner.replan({cell: "wall"})
        _check_against_dijkstra(replanner)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_scattered_flips_against_scipy_dijkstra(seed: int) -> None:
    """Batches of cells flipped (wall <-> free) all over a maze, walls beside the paths and cells opened: the
    states whose stored move is unchanged are only checked for a better one, and the values are still minus
    scipy's shortest distances."""
    rng = np.random.default_rng(seed)
    terrain = np.where(rng.random((40, 40)) < 0.25, 1, 0).astype(np.int8)
    terrain[0, 0] = terrain[-1, -1] = 0
    rewards = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0)
    mdp = GridMDP(Maze(terrain, (0, 0), (39, 39)), rewards, Dynamics.deterministic(4), 1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    for _ in range(6):
        cells = {(int(r), int(c)) for r, c in rng.integers(40, size=(15, 2))} - {(0, 0), (39, 39)}
        grid = replanner.store.terrain
        replanner.replan({cell: "free" if grid[cell] == 1 else "wall" for cell in cells})
        _check_against_dijkstra(replanner)


def test_a_cell_opened_beside_the_paths_re_solves_only_itself() -> None:
    """Opening a cell that is no shortcut: its neighbours' stored moves do not change, so only the opened
    cell is solved and only its 8 neighbours are checked for a better move (not the states upstream of them);
    the values are the distances' closed form."""
    rows = ["S.......", "......#.", *["........"] * 5, ".......G"]
    mdp = GridMDP(parse_text("\n".join(rows)), RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0),
                  Dynamics.deterministic(4), 1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    report = replanner.replan({(1, 6): "free"})
    assert (report.solved, report.regions, report.touched) == (1, 1, 9)
    assert replanner.value_at((1, 6)) == -7.0 and replanner.value_at((0, 0)) == -14.0
    _check_against_dijkstra(replanner)


def _policy_path(mdp: GridMDP, policy: np.ndarray) -> list[int]:
    s, out = mdp.start_state, [mdp.start_state]
    while s != mdp.goal_state:
        s = int(mdp.moves.target[s, policy[s]])
        out.append(s)
    return out


def test_a_pocket_opened_and_closed() -> None:
    mdp = GridMDP(parse_text("S.#..\n..#..\n###..\n....G"), gamma=1.0)
    sol = PolicyIteration.fast().solve(mdp)
    assert sol.unreachable[mdp.start_state]  # the start's corner is walled off
    new, opened, report = replan_solution(mdp, sol, {(2, 1): "free"})
    assert not opened.unreachable.any() and report.changed == 1
    check_same_as_fresh(new, opened.values, opened.policy, opened.unreachable)
    replanner = Replanner(new, opened)
    replanner.replan({(2, 1): "wall"})
    assert replanner.solution.unreachable[replanner.mdp.start_state]


def test_clear_errors() -> None:
    mdp = GridMDP(parse_text("S..\n...\n..G"), gamma=1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    with pytest.raises(MazeplanError, match="outside the 3 x 3 grid"):
        replanner.replan({(5, 0): "wall"})
    with pytest.raises(MazeplanError, match="is the start"):
        replanner.replan({(0, 0): "wall"})
    with pytest.raises(MazeplanError, match="unknown terrain 'lava'"):
        replanner.replan({(1, 1): "lava"})
    with pytest.raises(MazeplanError, match=r"must be \(row, col\)"):
        replanner.replan({"x": "wall"})  # type: ignore[dict-item]
    assert replanner.version == 0  # nothing applied


@pytest.mark.parametrize("connectivity", [4, 8])
def test_scattered_changes_near_the_border_and_the_goal(connectivity: int) -> None:
    """Cells far apart (one window each, stacked into one rebuild), on the border and next to the goal, on a
    slippery maze: the same as a fresh solve."""
    rng = np.random.default_rng(connectivity)
    terrain = rng.choice(4, size=(40, 40), p=[0.6, 0.2, 0.1, 0.1]).astype(np.int8)
    terrain[0, 0] = terrain[-1, -1] = 0
    dynamics = Dynamics(connectivity=connectivity, slip={"free": 0.1, "oil": 0.3})
    mdp = GridMDP(Maze(terrain, (0, 0), (39, 39)), RewardPolicy(goal=100.0), dynamics, 1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    cells = [(0, 20), (20, 0), (39, 20), (20, 39), (38, 39), (39, 37), (20, 20), (10, 30), (30, 10)]
    for names in (("wall", "oil"), ("free", "speed_bump")):
        changes = {cell: names[k % 2] for k, cell in enumerate(cells)}
        maze = replanner.store.maze()
        terrain = np.array(maze.terrain)
        for cell, name in changes.items():
            terrain[cell] = maze.legend.code(name)
        new = GridMDP(Maze(terrain, maze.start, maze.goal), mdp.rewards, dynamics, 1.0)
        replanner.replan(changes)
        sol = replanner.solution
        check_same_as_fresh(new, sol.values, sol.policy, sol.unreachable)


def test_value_at_and_action_at_refuse_cells_off_the_grid() -> None:
    mdp = GridMDP(parse_text("S.#.\n....\n...G"), gamma=1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    for cell in [(0, 4), (-1, 0), (3, 0)]:
        for ask in (replanner.value_at, replanner.action_at):
            with pytest.raises(ValueError, match=rf"cell \({cell[0]}, {cell[1]}\) is outside the 3 x 4 grid"):
                ask(cell)
    for cell in [(1.5, 2), (0,), "ab", None]:
        with pytest.raises(ValueError, match="must be \\(row, col\\), two whole numbers"):
            replanner.value_at(cell)  # type: ignore[arg-type]
    assert replanner.value_at((0, 2)) == -np.inf  # a wall: nothing stands there
    with pytest.raises(MazeplanError, match=r"cell \(0, 2\) is not passable"):
        replanner.action_at((0, 2))
    assert replanner.value_at((2, 3)) == 0.0 and replanner.action_at((2, 3)) == -1  # the goal
    assert replanner.value_at(np.array([1, 3])) == 200 - 1 and replanner.value_at((1.0, 3.0)) == 199


def test_fractional_cells_and_a_list_of_changes_are_refused() -> None:
    mdp = GridMDP(parse_text("S...\n....\n...G"), gamma=1.0)
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    with pytest.raises(MazeplanError, match=r"changed cell must be \(row, col\), two whole numbers; got \(1.5, 2\)"):
        replanner.replan({(1.5, 2): "wall"})  # type: ignore[dict-item]
    with pytest.raises(MazeplanError, match="changes must be a mapping of cell -> terrain name.*got a list"):
        replanner.replan([((0, 3), "oil")])  # type: ignore[arg-type]
    with pytest.raises(MazeplanError, match=r"a terrain name must be a string, got 1"):
        replanner.replan({(0, 3): 1})  # type: ignore[dict-item]
    assert replanner.version == 0 and replanner.store.maze() == mdp.maze
