"""Hypothesis fuzzing of the scenario JSON (``tune --scenario``): every input is a scenario, its fields not given
keeping the documented defaults, or mazeplan's own error (one line naming the file); never another exception.
``MAZEPLAN_FUZZ_EXAMPLES`` scales the number of examples (default 150).
"""

from __future__ import annotations

import os
import warnings

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hangs import alarm
from mazeplan import MazeplanError, parse_text

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
MAZE = parse_text("#######\n#S.b.o#\n#.##..#\n#..o.G#\n#######")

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
