"""Hypothesis fuzzing, round 3 (issue 20): the scenario JSON, the output rule and the Python API's array inputs.

Every input either works or raises mazeplan's own error (one clear line); never another exception and
never a lost file. ``MAZEPLAN_FUZZ_EXAMPLES`` scales the number of examples per test (default 150).
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from hangs import alarm
from mazeplan import MazeplanError, parse_text

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
MAZE = parse_text("#######\n#S.b.o#\n#.##..#\n#..o.G#\n#######")

# -- the scenario JSON ---------------------------------------------------------------------------------

FIELDS = {"true_dynamics": ["connectivity", "slip", "slip_model", "deterministic_all"],
          "reference": ["step", "goal", "wall_bump", "penalty"]}
JSON_SCALAR = st.one_of(st.none(), st.booleans(), st.integers(-10**20, 10**20), st.floats(allow_nan=True),
                        st.sampled_from(["", "false", "true", "4", "0.3", "sideways", "uniform", "oil", "wall"]))
JSON_VALUE = st.recursive(JSON_SCALAR, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(st.sampled_from(["oil", "speed_bump", "wall", "free", "x", ""]),
                                                 inner, max_size=3)), max_leaves=6)
GOOD = {"connectivity": st.sampled_from([4, 8]), "slip": st.fixed_dictionaries({"oil": st.floats(0, 1)}),
        "slip_model": st.sampled_from(["sideways", "uniform"]), "deterministic_all": st.booleans(),
        "step": st.floats(-5, 0), "goal": st.floats(0, 100), "wall_bump": st.floats(-5, 0),
        "penalty": st.fixed_dictionaries({"speed_bump": st.floats(-10, 0)})}


@st.composite
def scenario_json(draw):
    data = {}
    for part, names in FIELDS.items():
        if draw(st.booleans()):
            fields = {n: draw(st.one_of(GOOD[n], JSON_VALUE)) for n in names if draw(st.booleans())}
            if draw(st.integers(0, 9)) == 0:
                fields[draw(st.sampled_from(["bogus", "discount", ""]))] = draw(JSON_VALUE)
            data[part] = fields if draw(st.integers(0, 9)) else draw(JSON_VALUE)
    if draw(st.booleans()):
        data["horizon"] = draw(st.one_of(st.integers(-5, 500), JSON_VALUE))
    return data


@FUZZ
@given(scenario_json())
def test_fuzz_scenario_json_is_a_scenario_or_one_line(data):
    from mazeplan.tune.scenario import DEFAULT_REFERENCE, DEFAULT_TRUE_DYNAMICS, scenario_from_dict

    with alarm(10), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            sc = scenario_from_dict(data, MAZE, "fuzz.json")
        except MazeplanError as err:
            assert "\n" not in str(err) and str(err).startswith("fuzz.json: ")
            return
    given_dyn = data.get("true_dynamics") or {}
    for name in FIELDS["true_dynamics"]:  # a field not given keeps the documented default
        if name not in given_dyn and name != "slip":
            assert getattr(sc.true_dynamics, name) == getattr(DEFAULT_TRUE_DYNAMICS, name)
    if "step" not in (data.get("reference") or {}):
        assert sc.reference.step == DEFAULT_REFERENCE.step
    assert isinstance(sc.true_dynamics.deterministic_all, bool) and sc.horizon > 0


# -- the Python API's array inputs ---------------------------------------------------------------------

DTYPES = st.sampled_from([np.float64, np.float32, np.int64, np.bool_, np.complex128, np.uint8])


def any_array(shape):
    return st.one_of(hnp.arrays(DTYPES, shape, elements=None),
                     st.sampled_from([None, "x", [1, [2, 3]], {"a": 1}, np.array(["a", "b"]), 3.0, np.float32(0.9)]))


@st.composite
def array_inputs(draw):
    s, a = draw(st.integers(1, 4)), draw(st.integers(1, 3))
    shape = st.sampled_from([(a, s, s), (s, a), (s,), (a, s), (0,), (a, s + 1, s), ()])
    p = np.abs(draw(hnp.arrays(np.float64, (a, s, s), elements=st.floats(0, 1)))) + 1e-3
    p /= p.sum(axis=2, keepdims=True)
    transitions = p if draw(st.booleans()) else draw(any_array(draw(shape)))
    rewards = draw(hnp.arrays(np.float64, (s, a), elements=st.floats(-3, 0))) if draw(st.booleans()) \
        else draw(any_array(draw(shape)))
    terminal = None if draw(st.booleans()) else draw(any_array(draw(shape)))
    return transitions, rewards, terminal, draw(any_array(draw(shape))), draw(any_array(draw(shape))), \
        draw(st.one_of(st.floats(0.5, 0.99), any_array(draw(shape))))


@pytest.fixture(scope="module")
def compiled():
    """The solvers' kernels compiled before the alarms start (a first compile takes tens of seconds)."""
    from mazeplan import PolicyIteration, TabularMDP, ValueIteration
    from mazeplan.solve.batch import solve_batch

    p = np.array([[[0.5, 0.5], [0.0, 1.0]], [[1.0, 0.0], [0.0, 1.0]]])
    for terminal in (None, np.array([False, True])):
        mdp = TabularMDP(p, np.array([[-1.0, -2.0], [0.0, 0.0]]), gamma=0.9, terminal=terminal)
        ValueIteration().solve(mdp, initial_values=np.zeros(2))
        PolicyIteration().solve(mdp, initial_policy=np.zeros(2, dtype=int))
        solve_batch(mdp, gammas=[0.5, 0.9])


@FUZZ
@given(inputs=array_inputs())
def test_fuzz_array_inputs_solve_or_raise_one_line(compiled, inputs):
    """TabularMDP's transitions, rewards and terminal; a solver's initial_policy and initial_values;
    solve_batch's gammas: any array (any dtype, shape, NaN or inf) solves or is mazeplan's own error."""
    from mazeplan import PolicyIteration, TabularMDP, ValueIteration
    from mazeplan.solve.batch import solve_batch

    transitions, rewards, terminal, policy, values, gammas = inputs
    with alarm(20), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            mdp = TabularMDP(transitions, rewards, gamma=0.9, terminal=terminal)
        except MazeplanError as err:
            assert "\n" not in str(err)
            return
        for call in (lambda: ValueIteration().solve(mdp, initial_values=values),
                     lambda: PolicyIteration().solve(mdp, initial_policy=policy),
                     lambda: solve_batch(mdp, gammas=gammas)):
            try:
                solutions = call()
            except MazeplanError as err:
                assert "\n" not in str(err)
                continue
            for sol in solutions if isinstance(solutions, list) else [solutions]:
                assert sol.values.shape == (mdp.n_states,)


# -- the output rule -----------------------------------------------------------------------------------

KINDS = ["none", "path", "figure", "maze", "junk", "settings"]
COMMANDS = {"--path-out": ["out.json", "out.yaml", "out.csv"], "--plot": ["out.png", "out.svg"],
            "-o": ["out.txt", "out.json", "out.yaml"]}


def _fill(folder, name, kind):
    from mazeplan.formats import save_maze
    from mazeplan.formats.frame import MapFrame
    from mazeplan.formats.paths import write_path
    from mazeplan.plot import save_figure

    target = folder / name
    if kind == "path" and target.suffix in (".json", ".yaml", ".csv"):
        write_path(target, [(1, 1), (1, 2)], MapFrame(rows=3, cols=5))
    elif kind == "figure" and target.suffix in (".png", ".svg"):
        from matplotlib.figure import Figure

        save_figure(Figure(figsize=(1, 1)), target)
    elif kind == "maze" and target.suffix in (".txt", ".json"):
        save_maze(MAZE, target)
    elif kind == "junk":
        target.write_bytes(bytes(range(256)))
    elif kind == "settings":
        target.write_text('{"theme": "dark"}\n' if target.suffix == ".json" else "use_sim_time: true\n")


@FUZZ
@given(option=st.sampled_from(sorted(COMMANDS)), data=st.data(), force=st.booleans(), kind=st.sampled_from(KINDS),
       into_input=st.booleans())
def test_fuzz_no_output_loses_a_file(tmp_path_factory, option, data, force, kind, into_input):
    """Any output option, any existing file there (or the input itself): the input is never replaced, a file
    of another kind only with --force, and a refused command changes nothing."""
    from mazeplan.cli import main
    from mazeplan.formats import save_maze

    folder = tmp_path_factory.mktemp("out")
    maze = folder / "m.json"
    save_maze(MAZE, maze)
    name = data.draw(st.sampled_from(COMMANDS[option]))
    _fill(folder, name, kind)
    target = "m.json" if into_input else name
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    argv = (["generate", "multi-lane", "-o", str(folder / target)] if option == "-o"
            else ["solve", str(maze), option, str(folder / target)]) + (["--force"] if force else [])
    with alarm(60), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            code = main(argv)
        except SystemExit as stop:
            code = int(stop.code or 0)
    after = {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}
    if option != "-o":  # generate reads no file: a maze at -o is its own kind of output, replaced
        assert after["m.json"] == before["m.json"], "the input was replaced"
    if code == 2:
        assert after == before
    elif target == name and target in before and kind in ("junk", "settings") and not force:
        pytest.fail(f"{argv}: replaced a {kind} file without --force")
    assert not [p for p in folder.iterdir() if p.name.startswith(".") or p.name.endswith(".tmp")]
