"""Property tests: no valid sequence of calls yields NaN; weights sum to 1; the mean stays in the convex
hull of the kept samples (a linear programme finds the convex combination)."""
import numpy as np
from scipy.optimize import linprog
from hypothesis import HealthCheck, given, settings, strategies as st

from jaco_teach.task.learner_factory import default_parts, make_learner
from jaco_teach.learning.feedback import Feedback

PREFS = ["none", "first", "second", "both"]
LIKED = {"none": (False, False), "first": (True, False), "second": (False, True), "both": (True, True)}


@st.composite
def feedback(draw):
    pref = draw(st.sampled_from(PREFS))
    liked = LIKED[pref]
    g = tuple(draw(st.booleans()) and liked[i] for i in range(2))
    s = tuple(draw(st.booleans()) and liked[i] for i in range(2))
    c = tuple(draw(st.booleans()) and not liked[i] for i in range(2))
    return Feedback(pref, guidance=g, correction=c, save_fallback=s)


action = st.one_of(
    st.tuples(st.just("feedback"), feedback()),
    st.tuples(st.just("exploration"), st.integers(0, 4)),
    st.tuples(st.just("speed"), st.floats(0.5, 2.0)),
    st.tuples(st.just("load"), st.just(None)),
    st.tuples(st.just("demo"), st.floats(1.0, 6.0)),
    st.tuples(st.just("save"), st.integers(1, 2)),
)


def in_hull(x, pts):
    """True when x (d,) is a convex combination of the rows of pts (n, d)."""
    n = pts.shape[0]
    # Centred on the points: ProMP weights sit near 5 rad while they differ by hundredths, and HiGHS
    # calls the uncentred equalities infeasible within its tolerances.
    c = pts.mean(axis=0)
    a_eq = np.vstack([(pts - c).T, np.ones((1, n))])
    b_eq = np.concatenate([x - c, [1.0]])
    res = linprog(np.zeros(n), A_eq=a_eq, b_eq=b_eq, bounds=[(0, None)] * n, method="highs")
    return res.status == 0


def test_in_hull_can_say_no():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert in_hull(np.array([0.2, 0.2]), pts) and not in_hull(np.array([0.8, 0.8]), pts)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 31 - 1), st.lists(action, min_size=1, max_size=10))
def test_valid_sequences_stay_finite_and_in_the_hull(seed, actions):
    parts = default_parts()
    lr = make_learner(seed, parts)
    for kind, arg in actions:
        if kind == "feedback":
            p = lr.propose_pair()
            res = lr.give_feedback(p.pair_id, arg)
            assert np.all(np.isfinite(res.weights)) and abs(res.weights.sum() - 1.0) < 1e-12
            assert np.all(res.weights >= 0)
            assert in_hull(lr.mean, lr.samples)
        elif kind == "exploration":
            lr.set_exploration(arg)
        elif kind == "speed":
            lr.set_speed(arg)
        elif kind == "load" and lr.n_fallbacks():
            lr.load_fallback()
        elif kind == "save":
            p = lr.propose_pair()
            lr.save_fallback(p.pair_id, arg)
            pref = "first" if arg == 1 else "second"
            lr.give_feedback(p.pair_id, Feedback(pref))
            assert lr.kinds[-2 if arg == 1 else -1] == 1      # counted as guidance
        elif kind == "demo":
            tr = lr.trajectories_for(lr.mean)[0]
            t = np.linspace(0.0, arg, tr.q.shape[0])
            lr.demonstrate(t, tr.q)
        assert np.all(np.isfinite(lr.mean)) and np.all(np.isfinite(lr.rewards))
        assert np.isfinite(lr.cov_scale) and lr.cov_scale > 0
    p = lr.propose_pair()
    assert np.all(np.isfinite(p.weights))
    for tr in p.trajectories:
        assert parts.checker.check(tr).ok


junk = st.recursive(st.none() | st.booleans() | st.integers(-3, 3) | st.floats(allow_nan=False, allow_infinity=False)
                    | st.text(max_size=3), lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=3), c, max_size=3),
                    max_leaves=6)


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_corrupt_states_raise_state_error_only(data):
    import json
    from jaco_teach.learning.errors import StateError
    from jaco_teach.learning.learner import Learner
    parts = default_parts()
    lr = make_learner(1, parts)
    p = lr.propose_pair()
    lr.give_feedback(p.pair_id, Feedback("first", save_fallback=(True, False)))
    lr.propose_pair()
    d = json.loads(lr.to_json())
    key = data.draw(st.sampled_from(sorted(d)))
    if key == "pending":
        sub = data.draw(st.sampled_from(sorted(d["pending"])))
        d["pending"][sub] = data.draw(junk)
    else:
        d[key] = data.draw(junk)
    try:
        Learner.from_json(json.dumps(d), parts.model, parts.checker)
    except StateError:
        pass
