"""Bad input: typed exceptions with field and reason, never a crash."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hitch

BAD = [math.nan, math.inf, -math.inf]


def check(e: pytest.ExceptionInfo, field: str) -> None:
    assert isinstance(e.value, hitch.HitchError) and isinstance(e.value, ValueError)
    assert e.value.field == field, (e.value.field, str(e.value))
    assert e.value.reason and field in str(e.value)


def test_hierarchy() -> None:
    for cls in (hitch.InvalidInputError, hitch.NoSolutionError, hitch.ScenarioError):
        assert issubclass(cls, hitch.HitchError) and issubclass(cls, ValueError)


@pytest.mark.parametrize("bad", BAD)
def test_car_non_finite(bad: float) -> None:
    for f in (hitch.dubins, hitch.reeds_shepp):
        with pytest.raises(hitch.InvalidInputError) as e:
            f((0, 0, bad), (1, 1, 0))
        check(e, "start")
        with pytest.raises(hitch.InvalidInputError) as e:
            f((0, 0, 0), (bad, 1, 0))
        check(e, "goal")
        with pytest.raises(hitch.InvalidInputError) as e:
            f((0, 0, 0), (1, 1, 0), radius=bad)
        check(e, "radius")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.markov((0, 0, 0), (bad, 0))
    check(e, "goal")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp((0, 0, 0), (1, 1, 0), reverse_factor=bad)
    check(e, "reverse_factor")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp((0, 0, 0), (1, 1, 0), gear_change=-1.0)
    check(e, "gear_change")


def test_car_values_and_sizes() -> None:
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.dubins((0, 0, 0), (1, 1, 0), radius=0.0)
    check(e, "radius")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp((0, 0, 0), (1e308, -1e308, 0), radius=1e-300)
    check(e, "goal")
    p = hitch.reeds_shepp((0, 0, 0), (3, 1, 0))
    for ds in (0.0, -1.0, math.nan, math.inf, 1e-300):
        with pytest.raises(hitch.InvalidInputError) as e:
            p.sample(ds)
        check(e, "ds")
    with pytest.raises(hitch.InvalidInputError):
        p.pose_at(math.nan)
    for bad in [(0, 0), (0, 0, 0, 0), "abc", None, ("a", 0, 0)]:
        with pytest.raises(hitch.InvalidInputError) as e:
            hitch.dubins(bad, (1, 1, 0))  # type: ignore[arg-type]
        check(e, "start")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.markov((0, 0, 0), (1, 1, 1, 1))
    check(e, "goal")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.engel.solve((1, 2, 3))
    check(e, "point")


def test_batch_errors() -> None:
    z = np.zeros((5, 3))
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp_batch(z, np.zeros((4, 3)))
    check(e, "goals")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp_batch(np.zeros((5, 2)), z)
    check(e, "starts")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp_batch(np.zeros((2, 3, 3)), z)
    check(e, "starts")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp_batch([["a", "b", "c"]], z)
    check(e, "starts")
    g = np.ones((5, 3))
    g[3, 1] = math.nan
    g[4, 0] = math.inf
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.dubins_batch(z, g)
    check(e, "goals[3]")  # the first failing row
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.reeds_shepp_batch(z[:3], g[:3], radius=-1.0)
    check(e, "radius")
    # Empty batches are fine; integer input is converted.
    assert hitch.reeds_shepp_batch(np.zeros((0, 3)), np.zeros((0, 3))).shape == (0,)
    assert hitch.reeds_shepp_batch([[0, 0, 0]], [[1, 2, 0]])[0] == hitch.reeds_shepp((0, 0, 0), (1, 2, 0)).length
    # Non-contiguous input is accepted.
    q = np.random.default_rng(0).uniform(-3, 3, (10, 6))
    assert np.array_equal(hitch.reeds_shepp_batch(q[:, :3], q[:, 3:]), hitch.reeds_shepp_batch(q[:, :3].copy(), q[:, 3:].copy()))


@pytest.mark.parametrize("bad", BAD)
def test_solvers_non_finite(bad: float) -> None:
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.engel.solve((bad, 0, 0, 0))
    check(e, "point")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.se2.solve((bad, 0, 0))
    check(e, "goal")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.se2.solve((1, 0, 0), alpha=bad)
    check(e, "alpha")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.elastica.solve((0.5, 0, 0), length=bad)
    check(e, "length")
    g = hitch.engel.solve((1, 0.5, 0.3, 0.2))
    with pytest.raises(hitch.InvalidInputError):
        g.controls(math.nan)
    for n in (0, 1, 10**9):
        with pytest.raises(hitch.InvalidInputError) as e:
            g.sample(n)
        check(e, "n")
    with pytest.raises((OverflowError, TypeError)):
        g.sample(-1)


@pytest.mark.parametrize("bad", BAD)
def test_trailer_non_finite(bad: float) -> None:
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.park((0, 0, 0, 0), (1, 1, 0, 0), lr=1.0, lt=bad)
    check(e, "lt")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.park((0, 0, 0, 0), (1, 1, 0, 0), lr=-1.0, lt=1.0)
    check(e, "lr")
    with pytest.raises(hitch.HitchError):
        hitch.trailer.park((0, bad, 0, 0), (1, 1, 0, 0), lr=1.0, lt=1.0)
    with pytest.raises(hitch.HitchError):
        hitch.trailer.repark(bad, 0.5, lr=0.0, lt=1.0)
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.simulate([0, 1], [1, bad], [0, 0], lr=0, lt=1)
    check(e, "controls")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.simulate([0, 1], [1, 1], [0, 0], lr=0, lt=1, start=(0, 0, bad, 0))
    check(e, "start")


def test_trailer_options() -> None:
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.park((0, 0, 0, 0), (1, 1, 0, 0), lr=1.0, lt=1.0, method="fast")
    check(e, "method")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.repark(0.1, 0.5, lr=0.0, lt=1.0, coords="polar")
    check(e, "coords")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.simulate([0, 1, 0.5], [1, 1, 1], [0, 0, 0], lr=0, lt=1)
    check(e, "controls")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.simulate([0, 1], [1, 1], [0], lr=0, lt=1)
    check(e, "controls")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.trailer.simulate([0, 1], [1, 1], [0, 0], lr=0, lt=1, interpolation="cubic")
    check(e, "interpolation")
    p = hitch.trailer.repark(0.1, 0.5, lr=0.0, lt=1.0)
    for dt in (0.0, math.nan, 1e-300):
        with pytest.raises(hitch.InvalidInputError) as e:
            p.sample(dt)
        check(e, "dt")


def test_scenario_errors(tmp_path, root) -> None:
    with pytest.raises(hitch.ScenarioError) as e:
        hitch.plan(tmp_path / "missing.toml")
    check(e, "scenario")
    bad = tmp_path / "bad.toml"
    bad.write_text("this is = = not toml")
    with pytest.raises(hitch.ScenarioError) as e:
        hitch.plan(bad)
    check(e, "scenario")
    with pytest.raises(hitch.HitchError):
        hitch.plan({"name": "x"})
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.plan({"name": object()})
    check(e, "name")
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.plan(42)  # type: ignore[arg-type]
    check(e, "scenario")
    path = root / "scenarios" / "parallel_parking.toml"
    with pytest.raises(hitch.InvalidInputError) as e:
        hitch.plan(path, method="lattice")
    check(e, "method")
    for t in (0.0, -1.0, math.nan):
        with pytest.raises(hitch.InvalidInputError) as e:
            hitch.plan(path, time_limit=t)
        check(e, "time_limit")
