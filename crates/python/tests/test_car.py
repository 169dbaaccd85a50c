"""Car paths: equal to the Rust results bit for bit (through the CLI), the
batched API equal to the scalar one, sampling and costs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hitch
from conftest import arg

SEED = 20261225


def queries(n: int, seed: int = SEED) -> np.ndarray:
    """n seeded (start, goal) pairs: positions in [-5, 5]², headings in (-π, π]."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-5.0, 5.0, size=(n, 2, 3))
    q[:, :, 2] = rng.uniform(-math.pi, math.pi, size=(n, 2))
    return q


def exact(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


@pytest.mark.parametrize("model", ["dubins", "reeds-shepp"])
def test_equal_to_rust_bit_for_bit(cli, model: str) -> None:
    f = hitch.dubins if model == "dubins" else hitch.reeds_shepp
    rng = np.random.default_rng(SEED + 1)
    for s, g in queries(40):
        radius = float(rng.uniform(0.2, 3.0))
        p = f(s, g, radius=radius)
        ref = cli.json(model, f"--from={arg(s)}", f"--to={arg(g)}", f"--radius={radius!r}")["path"]
        assert p.length == ref["length"], (s, g, radius)
        assert p.word == ref["word"]
        assert [seg[2] for seg in p.segments] == [seg["length"] for seg in ref["segments"]]


def test_reeds_shepp_cost_equal_to_rust(cli) -> None:
    rng = np.random.default_rng(SEED + 2)
    for s, g in queries(15, SEED + 3):
        rf, gc = float(rng.uniform(1.0, 3.0)), float(rng.uniform(0.0, 2.0))
        p = hitch.reeds_shepp(s, g, reverse_factor=rf, gear_change=gc)
        ref = cli.json(
            "reeds-shepp",
            f"--from={arg(s)}",
            f"--to={arg(g)}",
            f"--reverse-factor={rf!r}",
            f"--gear-change={gc!r}",
        )["path"]
        assert p.length == ref["length"]
        assert p.word == ref["word"]
        # The cost-optimal path is never cheaper under plain length than the shortest.
        assert p.length >= hitch.reeds_shepp(s, g).length
        assert p.cost(rf, gc) <= hitch.reeds_shepp(s, g).cost(rf, gc) + 1e-12


def test_markov_equal_to_rust(cli) -> None:
    for s, g in queries(20, SEED + 4):
        p = hitch.markov(s, g[:2])
        ref = cli.json("markov", f"--from={arg(s)}", f"--to={arg(g[:2])}")["path"]
        assert p.length == ref["length"]
        assert p.word == ref["word"]


@pytest.mark.parametrize("model", ["dubins", "reeds_shepp"])
def test_batched_equals_scalar(model: str) -> None:
    q = queries(500, SEED + 5)
    starts, goals = q[:, 0, :], q[:, 1, :]
    batch = hitch.dubins_batch if model == "dubins" else hitch.reeds_shepp_batch
    scalar = hitch.dubins if model == "dubins" else hitch.reeds_shepp
    lengths, words = batch(starts, goals, radius=0.7, words=True)
    assert lengths.shape == (500,) and words.shape == (500,)
    for i in range(500):
        p = scalar(starts[i], goals[i], radius=0.7)
        assert lengths[i] == p.length
        assert words[i] == p.word
    # Without words, the same lengths; a single goal row broadcasts.
    assert np.array_equal(batch(starts, goals, radius=0.7), lengths)
    one = batch(starts, goals[0], radius=0.7)
    assert one[3] == scalar(starts[3], goals[0], radius=0.7).length


def test_batched_with_cost_equals_scalar() -> None:
    q = queries(200, SEED + 6)
    lengths = hitch.reeds_shepp_batch(q[:, 0], q[:, 1], reverse_factor=2.0, gear_change=0.5)
    for i in range(0, 200, 7):
        assert lengths[i] == hitch.reeds_shepp(q[i, 0], q[i, 1], reverse_factor=2.0, gear_change=0.5).length


def test_sample_reaches_goal_and_matches_ds() -> None:
    for s, g in queries(50, SEED + 7):
        p = hitch.reeds_shepp(s, g, radius=1.3)
        a = p.sample(0.1)
        assert a.shape[1] == 3 and a.dtype == np.float64
        assert np.allclose(a[0], s[:3], atol=1e-12)
        end = a[-1]
        assert math.hypot(end[0] - g[0], end[1] - g[1]) < 1e-9
        assert abs(math.remainder(end[2] - g[2], 2 * math.pi)) < 1e-9
        steps = np.hypot(np.diff(a[:, 0]), np.diff(a[:, 1]))
        assert steps.max() <= 0.1 + 1e-9
        assert a.shape[0] >= math.ceil(p.length / 0.1)
        assert p.end == pytest.approx(tuple(end), abs=0)


def test_path_object() -> None:
    p = hitch.reeds_shepp((0, 0, 0), (0, 1, 0))
    assert p.cusps >= 1
    assert math.isclose(p.forward_length + p.reverse_length, p.length, rel_tol=1e-15)
    assert sum(seg[2] for seg in p.segments) == pytest.approx(p.length, rel=1e-15)
    assert all(seg[0] in "LSR" and seg[1] in (1, -1) for seg in p.segments)
    assert "CarPath(word=" in repr(p)
    d = hitch.dubins((0, 0, 0), (4, 3, math.pi / 2))
    assert d.reverse_length == 0.0 and d.cusps == 0
    assert d.length >= hitch.reeds_shepp((0, 0, 0), (4, 3, math.pi / 2)).length
