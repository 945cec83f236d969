# SPDX-License-Identifier: BSD-3-Clause
"""Bit-identical results: the package against the C library called directly
(ctypes) and against the command-line program on the same .npy data."""
import numpy as np
import pytest

import l1spline
from support import same_bits, walk


@pytest.mark.parametrize("order", [1, 2, 3, 5])
@pytest.mark.parametrize("m", [1, 3])
def test_fit_functional_matches_c(clib, order, m):
    x, y = walk(2000, m, seed=order * 10 + m)
    got = l1spline.fit_functional(x, y, order=order)
    assert got.shape == (order, 2000, m)
    assert same_bits(got, clib.fit_functional(x, y, order))


def test_fit_functional_closed_matches_c(clib):
    x, y = walk(500, 2, seed=7)
    y[-1] = y[0]
    got = l1spline.fit_functional(x, y, order=2, closed=True)
    assert same_bits(got, clib.fit_functional(x, y, 2, closed=True))


@pytest.mark.parametrize("order", [1, 2, 4])
@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("frame", ["local", "axes"])
def test_fit_curve_matches_c(clib, order, closed, frame):
    _, p = walk(3000, 3, seed=order + 100 * closed)
    u, d = l1spline.fit_curve(p, order=order, closed=closed, frame=frame)
    cu, cd = clib.fit_curve(p, order=order, closed=closed, frame=1 if frame == "axes" else 0)
    assert same_bits(u, cu) and same_bits(d, cd)


def test_fit_curve_given_parameters_and_duplicates_match_c(clib):
    _, p = walk(400, 2, seed=3)
    p[10] = p[9]
    p[200] = p[199]
    u, d = l1spline.fit_curve(p, order=2, drop_duplicates=True)
    cu, cd = clib.fit_curve(p, order=2, drop=True)
    assert len(u) == 398 and d.shape == (2, 398, 2)
    assert same_bits(u, cu) and same_bits(d, cd)
    t = np.cumsum(np.linspace(1, 2, 400))
    u2, d2 = l1spline.fit_curve(p, u=t, order=3)
    cu2, cd2 = clib.fit_curve(p, u=t, order=3)
    assert same_bits(u2, t) and same_bits(d2, cd2)


@pytest.mark.parametrize("param", ["chordal", "centripetal", "uniform"])
def test_parameter_steps_match_c(clib, param):
    _, p = walk(1500, 3, seed=12)
    code = {"chordal": 0, "centripetal": 1, "uniform": 2}[param]
    u, d = l1spline.fit_curve(p, order=2, param=param)
    cu, cd = clib.fit_curve(p, order=2, param=code)
    assert same_bits(u, cu) and same_bits(d, cd)
    if param == "uniform":
        assert same_bits(u, np.arange(1500.0))
    c = l1spline.L1Curve(p, order=2, param=param)
    assert same_bits(c.u, u) and same_bits(c.derivs(2), d[1])
    s = l1spline.stream(3, order=2, param=param)
    parts = list(s.feed(np.array_split(p, 4)))
    assert same_bits(np.concatenate([q.u for q in parts]), u)
    assert same_bits(np.concatenate([q.derivs for q in parts], axis=1), d)
    with pytest.raises(ValueError, match="param"):
        l1spline.L1Curve(p, param="arclength")


@pytest.mark.parametrize("engine", ["serial", "batch", "pipeline"])
@pytest.mark.parametrize("threads", [1, 2, 3])
def test_every_engine_and_thread_count_gives_the_same_bits(engine, threads):
    _, p = walk(20000, 3, seed=11)
    ref_u, ref_d = l1spline.fit_curve(p, order=3, engine="serial")
    u, d = l1spline.fit_curve(p, order=3, engine=engine, threads=threads, chunk=777)
    assert same_bits(u, ref_u) and same_bits(d, ref_d)


def test_objects_hold_the_fit_bits():
    x, y = walk(1000, 2, seed=5)
    s = l1spline.L1Spline(x, y, order=3)
    d = l1spline.fit_functional(x, y, order=3)
    for j in range(1, 4):
        assert same_bits(s.derivs(j), d[j - 1])
    assert same_bits(s.derivs(0), y)
    _, p = walk(1000, 3, seed=6)
    c = l1spline.L1Curve(p, order=2)
    u, dc = l1spline.fit_curve(p, order=2)
    assert same_bits(c.u, u)
    assert same_bits(c.derivs(1), dc[0]) and same_bits(c.derivs(2), dc[1])
    # at the knots the spline returns the Hermite data exactly
    assert same_bits(s(x), y)
    assert same_bits(c(u, nu=1), dc[0])


def _npy(tmp_path, name, a):
    path = tmp_path / name
    np.save(path, np.ascontiguousarray(a, dtype=np.float64))
    return path


@pytest.mark.parametrize("order", [1, 2, 4])
def test_functional_fit_matches_cli(cli, tmp_path, order):
    x, y = walk(5000, 2, seed=order)
    inp = _npy(tmp_path, "in.npy", np.c_[x, y])
    out = tmp_path / "out.npy"
    cli("fit", "--functional", "--order", order, "-q", inp, "-o", out)
    table = np.load(out)
    assert table.shape == (5000, 1 + 2 * (order + 1))
    d = l1spline.fit_functional(x, y, order=order)
    assert same_bits(table[:, 0], x)
    for j in range(1, order + 1):
        assert same_bits(table[:, 1 + 2 * j: 3 + 2 * j], d[j - 1])


@pytest.mark.parametrize("closed", [False, True])
def test_curve_fit_matches_cli(cli, tmp_path, closed):
    _, p = walk(4000, 3, seed=21)
    inp = _npy(tmp_path, "in.npy", p)
    out = tmp_path / "out.npy"
    args = ["fit", "--order", 3, "-q", "--no-stream", inp, "-o", out]
    cli(*(args + (["--closed"] if closed else [])))
    table = np.load(out)
    u, d = l1spline.fit_curve(p, order=3, closed=closed)
    if closed:  # the CLI ends a closed fit with its closing repeat: row 0 again
        assert same_bits(table[-1, 1:], table[0, 1:])
        assert table[-1, 0] > table[-2, 0]
        table = table[:-1]
    assert same_bits(table[:, 0], u)
    assert same_bits(table[:, 1:4], p)
    for j in range(1, 4):
        assert same_bits(table[:, 1 + 3 * j: 4 + 3 * j], d[j - 1])


def test_stream_matches_cli_stream(cli, tmp_path):
    """The CLI streams from a pipe; the Python stream gives its bits."""
    _, p = walk(3000, 2, seed=8)
    inp = _npy(tmp_path, "in.npy", p)
    out = tmp_path / "out.npy"
    cli("fit", "--order", 2, "-q", "--stream", inp, "-o", out)
    table = np.load(out)
    s = l1spline.stream(2, order=2)
    parts = list(s.feed(np.array_split(p, 7)))
    u = np.concatenate([q.u for q in parts])
    d = np.concatenate([q.derivs for q in parts], axis=1)
    assert same_bits(table[:, 0], u)
    assert same_bits(table[:, 3:5], d[0]) and same_bits(table[:, 5:7], d[1])


@pytest.mark.parametrize("by", ["param", "arclength"])
def test_sampling_matches_cli(cli, tmp_path, by):
    _, p = walk(800, 2, seed=9)
    inp = _npy(tmp_path, "in.npy", p)
    out = tmp_path / "out.npy"
    cli("sample", "--order", 2, "--count", 333, "--by", by, "--derivs", 2, "--curvature", "-q",
        inp, "-o", out)
    table = np.load(out)
    c = l1spline.L1Curve(p, order=2)
    t, pts = c.sample(333, by=by, return_params=True)
    assert same_bits(table[:, 0], t)
    assert same_bits(table[:, 1:3], pts)
    assert same_bits(table[:, 3:5], c(t, nu=1))
    assert same_bits(table[:, 5:7], c(t, nu=2))
    assert same_bits(table[:, 7], c.curvature(t))
