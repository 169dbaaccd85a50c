"""The Engel, SE(2) and elastica solvers, the trailer robot and the
planners among obstacles: equal to the Rust results (through the CLI) and
checked against independent properties."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import hitch
from conftest import arg

SEED = 17


def test_engel_equal_to_rust(cli) -> None:
    rng = np.random.default_rng(SEED)
    for q in rng.uniform(-1.0, 1.0, size=(8, 4)):
        g = hitch.engel.solve(q)
        ref = cli.json("engel", f"--to={arg(q)}")
        assert g.length == ref["length"]
        assert g.class_ == ref["certificate"]["class"]
        assert g.certificate.residual == ref["certificate"]["residual"]
        assert g.covector == (ref["covector"]["theta"], ref["covector"]["c"], ref["covector"]["alpha"])


def test_engel_geodesic_properties() -> None:
    rng = np.random.default_rng(SEED + 1)
    for q in rng.uniform(-1.0, 1.0, size=(10, 4)):
        g = hitch.engel.solve(q)
        c = g.certificate
        assert c.residual < 1e-9 and 0.0 <= c.t_over_tcut <= 1.0 + 1e-6
        assert np.allclose(g.point_at(g.length), q, atol=1e-8)
        # unit speed controls
        for t in np.linspace(0, g.length, 7):
            u1, u2 = g.controls(float(t))
            assert math.isclose(u1 * u1 + u2 * u2, 1.0, rel_tol=1e-9)
        s = g.sample(50)
        assert s.shape == (50, 7) and s[-1, 0] == g.length
        assert np.allclose(s[-1, 1:5], q, atol=1e-8)
        # x' = u1 on the Engel group: the trapezoid rule on the samples gives x.
        x = float(np.sum(np.diff(s[:, 0]) * (s[1:, 5] + s[:-1, 5]) / 2))
        assert abs(x - q[0]) < 1e-2
    assert "EngelGeodesic(" in repr(g) and "EngelCertificate(" in repr(g.certificate)


def test_se2_and_elastica_equal_to_rust(cli) -> None:
    s = hitch.se2.solve((0.0, 1.0, 0.0))
    ref = cli.json("se2", "--to=0.0,1.0,0.0")
    assert s.distance == ref["length"]
    assert len(s.minimizers) == ref["minimizers"] == 2
    for g in s.minimizers:
        assert max(abs(a - b) for a, b in zip(g.end, (0.0, 1.0, 0.0))) < 1e-9
    e = hitch.elastica.solve((0.5, 0.0, 0.0), length=1.0)
    ref = cli.json("elastica", "--to=0.5,0.0,0.0", "--length=1.0")
    assert e.energy == ref["energy"]
    assert all(o.is_stable for o in e.optima)
    assert e.best.sample(20).shape == (20, 3)


def test_park_equal_to_rust(cli) -> None:
    rng = np.random.default_rng(SEED + 2)
    for _ in range(3):
        goal = [*rng.uniform(-1.5, 1.5, 2), *rng.uniform(-1.0, 1.0, 2)]
        start = [0.0, 0.0, 0.0, 0.0]
        p = hitch.trailer.park(start, goal, lr=1.0, lt=2.0)
        ref = cli.json(
            "park", "--lr=1", "--lt=2", f"--from={arg(start)}", f"--to={arg(goal)}", "--dense"
        )
        assert p.cost == ref["cost"] and p.error == ref["error"]
        assert p.cusps == ref["cusps"] and p.method == "exact"
        assert p.error < 1e-9
        s = p.sample(1e-3)
        assert s.path.shape == (len(s), 5) and s.t.shape == s.u1.shape == s.u2.shape == (len(s),)
        assert np.array_equal(s.path, np.array(ref["path"]))
        assert np.allclose(s.path[-1, 1:], goal, atol=1e-8)


def test_repark_methods() -> None:
    exact = hitch.trailer.repark(math.pi / 4, math.pi / 2, lr=0.0, lt=2.0)
    assert exact.error < 1e-9 and exact.reached[3] == pytest.approx(math.pi / 2, abs=1e-9)
    # One nilpotent step with the paper's chart reaches a far goal only
    # approximately; the improved algorithm and exact steering reach it.
    goal = (1.0, 0.5, 0.3, 0.2)
    errors = {
        m: hitch.trailer.park((0, 0, 0, 0), goal, lr=1.0, lt=1.0, method=m, coords="paper").error
        for m in ("nilpotent", "improved", "exact")
    }
    assert errors["nilpotent"] > 1e-3
    assert errors["improved"] < 1e-9 and errors["exact"] < 1e-9
    assert "TrailerPlan(" in repr(exact)


def test_simulate_against_closed_form() -> None:
    # u1 = 1, u2 = w: the robot's reference point runs on a circle of radius 1/w.
    w = 0.5
    t = np.linspace(0.0, 3.0, 31)
    tr = hitch.trailer.simulate(t, np.ones_like(t), np.full_like(t, w), lr=0.5, lt=1.0)
    x, y, th, _ = tr.end
    assert x == pytest.approx(math.sin(w * 3.0) / w, abs=1e-9)
    assert y == pytest.approx((1 - math.cos(w * 3.0)) / w, abs=1e-9)
    assert th == pytest.approx(w * 3.0, abs=1e-9)
    a = tr.sample(11)
    assert a.shape == (11, 5) and a[0, 0] == 0.0 and a[-1, 0] == 3.0
    assert tr.span == (0.0, 3.0) and tr.phi_violation is None
    lim = hitch.trailer.simulate(t, np.ones_like(t), np.full_like(t, 2.0), lr=0.5, lt=1.0, phi_max=0.1)
    assert lim.phi_violation is not None


def pose_table(poses, keys) -> np.ndarray:
    """The CLI's pose objects (`{x, y, theta}`, trailer `{t, x, y, theta,
    phi}`) as rows in the order of `ScenarioPlan.sample`."""
    return np.array([[q[k] for k in keys] for q in poses], dtype=float)


def test_plan_shipped_scenario_equal_to_rust(cli, root) -> None:
    path = root / "scenarios" / "parallel_parking.toml"
    p = hitch.plan(str(path))
    ref = cli.json("plan", str(path))
    assert p.vehicle == "car"
    assert p.cost == ref["length"] and p.cusps == ref["cusps"]
    assert p.clearance == (ref["clearance"]["sampled"], ref["clearance"]["certified"])
    a = p.sample(0.05)
    assert a.shape[1] == 3
    # The CLI's poses every 0.05 m (objects in hitch/1).
    assert np.array_equal(a, pose_table(ref["poses"], ("x", "y", "theta")))
    assert p.clearance[1] > 0


@pytest.mark.parametrize("name", ["parallel_parking", "trailer_corridor"])
def test_plan_trajectory_equal_to_rust(cli, root, name) -> None:
    """The fixed-spacing trajectory with its speed profile, column by
    column equal to `hitch plan --json`'s (the same defaults: ds 0.1 m,
    1 m/s forward, 0.5 m/s reverse, 0.5 m/s²)."""
    path = root / "scenarios" / f"{name}.toml"
    tr = hitch.plan(path).trajectory()
    ref = cli.json("plan", str(path))["trajectory"]
    rows = np.array(ref["rows"], dtype=float)
    for k, col in enumerate(ref["columns"]):
        if col in tr:
            assert np.array_equal(tr[col], rows[:, k]), col
    assert set(tr) >= {"s", "x", "y", "theta", "kappa", "gear", "t", "v", "a"}
    s = tr["s"]
    assert np.all(np.diff(s) >= 0) and abs(s[-1] - ref["length"]) <= 1e-9 * max(1.0, s[-1])
    with pytest.raises(hitch.InvalidInputError):
        hitch.plan(path).trajectory(ds=0.0)


@pytest.mark.skipif(sys.version_info < (3, 11), reason="tomllib")
def test_plan_from_dict_equals_file(root) -> None:
    import tomllib

    path = root / "scenarios" / "parallel_parking.toml"
    with open(path, "rb") as f:
        d = tomllib.load(f)
    a, b = hitch.plan(path), hitch.plan(d)
    assert a.cost == b.cost and a.cusps == b.cusps and a.words == b.words
    assert np.array_equal(a.sample(), b.sample())


def test_plan_trailer_scenario_equal_to_rust(cli, root) -> None:
    path = root / "scenarios" / "trailer_corridor.toml"
    p = hitch.plan(path)
    ref = cli.json("plan", str(path))
    assert p.vehicle == "trailer"
    assert p.cost == ref["cost"] and p.cusps == ref["cusps"]
    assert p.clearance == (ref["clearance"]["sampled"], ref["clearance"]["certified"])
    a = p.sample(0.05)
    assert a.shape[1] == 5 and np.all(np.diff(a[:, 0]) >= 0)
    assert np.array_equal(a, pose_table(ref["poses"], ("t", "x", "y", "theta", "phi")))
    assert p.clearance[1] > 0
