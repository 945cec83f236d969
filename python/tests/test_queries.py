# SPDX-License-Identifier: BSD-3-Clause
"""The queries and exports of L1Curve (solve, integral, antiderivative, area,
bezier, bspline) against references that share no formula with the library:
SciPy's BSpline on the exported knots and control points, de Casteljau on
the Bezier points, scipy.integrate.quad of the curve's own evaluation,
dense sampling plus brentq for the roots."""
import math

import numpy as np
import pytest

import l1spline

interp = pytest.importorskip("scipy.interpolate")
integrate = pytest.importorskip("scipy.integrate")
optimize = pytest.importorskip("scipy.optimize")

CASES = [  # (d, order, closed, param)
    (2, 1, False, "chordal"),
    (2, 2, True, "centripetal"),
    (3, 3, False, "uniform"),
    (2, 3, True, "chordal"),
    (3, 2, True, "uniform"),
]


def points(n, d, seed):
    """A random walk with uneven steps (chord ratios up to about 100)."""
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(n, d)) * np.exp(rng.uniform(np.log(0.1), np.log(10.0), (n, 1)))
    return np.cumsum(steps, axis=0)


def curve(case, n=23, seed=1):
    d, order, closed, param = case
    return l1spline.L1Curve(points(n, d, seed + order), order=order, closed=closed, param=param)


def breaks(c):
    return np.append(c.u, c.domain[1]) if c.closed else np.array(c.u)


@pytest.mark.parametrize("case", CASES)
def test_bspline_is_the_curve(case):
    c = curve(case)
    t, coef, k = c.bspline()
    K, segs = c.order, len(breaks(c)) - 1
    assert k == 2 * K + 1
    assert t.shape == (2 * (2 * K + 2) + (segs - 1) * (K + 1),)
    assert coef.shape == (len(t) - k - 1, c.dim) == ((segs + 1) * (K + 1), c.dim)
    # multiplicities: ends 2K + 2, every interior knot K + 1
    vals, mult = np.unique(t, return_counts=True)
    np.testing.assert_array_equal(vals, breaks(c))
    assert mult[0] == mult[-1] == 2 * K + 2 and np.all(mult[1:-1] == K + 1)
    if c.closed:
        np.testing.assert_array_equal(coef[0], coef[-1])
    bs = interp.BSpline(t, coef, k)
    a, b = c.domain
    tt = np.linspace(a, b, 2001)[:-1] if c.closed else np.linspace(a, b, 2001)
    scale = np.abs(c.derivs(0)).max()
    np.testing.assert_allclose(bs(tt), c(tt), rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(bs(tt, 1), c(tt, 1), rtol=0,
                               atol=1e-9 * np.abs(c(tt, 1)).max())


def de_casteljau(ctrl, s):
    p = np.array(ctrl, dtype=float)
    while len(p) > 1:
        p = (1.0 - s) * p[:-1] + s * p[1:]
    return p[0]


@pytest.mark.parametrize("case", CASES)
def test_bezier_segments_are_the_curve(case):
    c = curve(case)
    u = breaks(c)
    scale = np.abs(c.derivs(0)).max()
    for seg in range(len(u) - 1):
        ctrl = c.bezier(seg)
        assert ctrl.shape == (2 * c.order + 2, c.dim)
        np.testing.assert_allclose(ctrl[0], c.derivs(0)[seg], rtol=0, atol=1e-13 * scale)
        for s in (0.0, 0.13, 0.5, 0.91, 1.0):
            t = u[seg] + s * (u[seg + 1] - u[seg])
            if c.closed and seg == len(u) - 2 and s == 1.0:
                t = u[0]  # the closing segment ends at the first knot
            np.testing.assert_allclose(de_casteljau(ctrl, s), c(t), rtol=0, atol=1e-12 * scale)
    with pytest.raises(ValueError, match="seg"):
        c.bezier(len(u) - 1)
    with pytest.raises(ValueError, match="seg"):
        c.bezier(-1)


def quad_curve(c, t0, t1):
    """The integral of every coordinate by adaptive quadrature, one call per
    segment piece (the curve is a polynomial there)."""
    lo, hi, sign = (t0, t1, 1.0) if t0 <= t1 else (t1, t0, -1.0)
    a, b = c.domain
    cuts = [lo]
    if c.closed:
        period = b - a
        u = breaks(c)
        base = a + math.floor((lo - a) / period) * period
        while base < hi:
            cuts += [base + v - a for v in u if lo < base + v - a < hi]
            base += period
    else:
        cuts += [v for v in breaks(c) if lo < v < hi]
    cuts = sorted(cuts) + [hi]
    total = np.zeros(c.dim)
    for x0, x1 in zip(cuts[:-1], cuts[1:]):
        for j in range(c.dim):
            total[j] += integrate.quad(lambda t: c(t)[j], x0, x1, epsabs=0, epsrel=1e-13)[0]
    return sign * total


@pytest.mark.parametrize("case", CASES)
def test_integral_against_quad(case):
    c = curve(case, n=12)
    a, b = c.domain
    scale = np.abs(c.derivs(0)).max() * (b - a)
    w = b - a
    bounds = [(a, b), (a + 0.3 * w, a + 0.71 * w), (a + 0.6 * w, a + 0.2 * w)]  # the last: t1 < t0
    if c.closed:  # any bounds: outside the period and over more than one
        bounds += [(a - 0.4 * w, b + 1.3 * w)]
    for t0, t1 in bounds:
        got = c.integral(t0, t1)
        assert got.shape == (c.dim,)
        np.testing.assert_allclose(got, quad_curve(c, t0, t1), rtol=0, atol=1e-11 * scale)
    np.testing.assert_array_equal(c.integral(a + 1.0, a + 1.0), np.zeros(c.dim))
    if not c.closed:
        with pytest.raises(ValueError):
            c.integral(a, b + 1.0)


@pytest.mark.parametrize("case", CASES)
def test_antiderivative_against_quad(case):
    c = curve(case, n=12)
    anti = c.antiderivative()
    a, b = c.domain
    assert isinstance(anti, l1spline.L1Curve)
    assert anti.order == c.order + 1 and not anti.closed and anti.dim == c.dim
    assert anti.domain == (a, b)
    assert len(anti.u) == len(c.u) + (1 if c.closed else 0)
    scale = np.abs(c.derivs(0)).max() * (b - a)
    for t in np.linspace(a, b, 9):
        np.testing.assert_allclose(anti(t), quad_curve(c, a, t), rtol=0, atol=1e-11 * scale)
    tt = np.linspace(a, b, 101)[:-1]
    np.testing.assert_allclose(anti(tt, 1), c(tt), rtol=0, atol=1e-11 * np.abs(c(tt)).max())


def test_antiderivative_at_the_highest_order_raises():
    c = l1spline.L1Curve(points(10, 2, 3), order=l1spline.MAX_ORDER)
    with pytest.raises(ValueError, match="L1S_ERR_ORDER"):
        c.antiderivative()


@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("param", ["chordal", "centripetal", "uniform"])
def test_area_against_green_by_quad(order, param):
    rng = np.random.default_rng(order)
    ang = np.sort(rng.uniform(0, 2 * np.pi, 15))
    r = rng.uniform(1.0, 3.0, 15)
    pts = np.c_[r * np.cos(ang) + 5.0, r * np.sin(ang) - 2.0]  # counter-clockwise star
    c = l1spline.L1Curve(pts, order=order, closed=True, param=param)
    u = breaks(c)

    def green(t):
        p, v = c(t), c(t, 1)
        return 0.5 * (p[0] * v[1] - p[1] * v[0])

    ref = sum(integrate.quad(green, x0, x1, epsabs=0, epsrel=1e-12)[0]
              for x0, x1 in zip(u[:-1], u[1:]))
    got = c.area()
    assert got > 0
    assert abs(got - ref) <= 1e-12 * abs(ref)
    back = l1spline.L1Curve(pts[::-1].copy(), order=order, closed=True, param=param)
    assert abs(back.area() + ref) <= 1e-12 * abs(ref)  # clockwise: negative


def test_area_needs_a_closed_planar_curve():
    with pytest.raises(ValueError, match="closed planar"):
        l1spline.L1Curve(points(8, 2, 1)).area()
    with pytest.raises(ValueError, match="closed planar"):
        l1spline.L1Curve(points(8, 3, 1), closed=True).area()


def test_integral_and_area_beyond_the_range_of_double_raise():
    """Coordinates of 1e300 over chords of 1e300: the integrals are 1e600.
    They were NaN, returned as results; the area of a closed curve at 1e200
    likewise."""
    pts = points(12, 2, 3)
    c = l1spline.L1Curve(pts * 1e300)
    with pytest.raises(ValueError, match="NaN or infinite"):
        c.integral(*c.domain)
    with pytest.raises(ValueError, match="NaN or infinite"):
        l1spline.L1Curve(pts * 1e200, closed=True).area()
    small = l1spline.L1Curve(pts * 1e100, closed=True)
    ref = l1spline.L1Curve(pts, closed=True)
    assert math.isclose(small.area(), ref.area() * 1e200, rel_tol=1e-13)
    mid = l1spline.L1Curve(pts * 1e150)
    base = l1spline.L1Curve(pts)
    assert np.allclose(mid.integral(*mid.domain), base.integral(*base.domain) * 1e300,
                       rtol=1e-13, atol=0)


def dense_roots(c, coord, value, per_segment=400):
    """Roots by sign changes on a dense grid, refined by brentq."""
    u = breaks(c)
    t = np.concatenate([np.linspace(x0, x1, per_segment, endpoint=False)
                        for x0, x1 in zip(u[:-1], u[1:])] + [[u[-1]]])
    if c.closed:
        t = t[:-1]
    f = c(t)[:, coord] - value
    roots = list(t[f == 0])
    for i in np.flatnonzero(f[:-1] * f[1:] < 0):
        roots.append(optimize.brentq(lambda s: c(s)[coord] - value, t[i], t[i + 1], xtol=1e-15))
    if c.closed:  # the wrap from the last sample to the period's end
        fe = c(u[-1])[coord] - value  # the start again
        if f[-1] * fe < 0:
            roots.append(optimize.brentq(lambda s: c(s)[coord] - value, t[-1], u[-1], xtol=1e-15))
    return np.sort(np.array(roots))


@pytest.mark.parametrize("case", CASES)
def test_solve_against_dense_sampling(case):
    c = curve(case, n=30)
    y = c.derivs(0)
    for coord in range(c.dim):
        for value in (np.median(y[:, coord]) + 0.123, y[:, coord].mean() - 0.0371):
            got = c.solve(coord, value)
            assert isinstance(got, l1spline.Roots)
            assert not got.interval.any()
            np.testing.assert_array_equal(got.t0, got.t1)
            ref = dense_roots(c, coord, value)
            assert len(got.t0) == len(ref) > 0
            span = c.domain[1] - c.domain[0]
            np.testing.assert_allclose(got.t0, ref, rtol=0, atol=1e-12 * span)
            assert np.all(np.diff(got.t0) > 0)
            np.testing.assert_allclose(c(got.t0)[:, coord], value, rtol=0,
                                       atol=1e-12 * np.abs(y).max())


def test_solve_reports_a_straight_run_as_one_interval():
    edge = np.c_[np.linspace(0, 4, 9), np.zeros(9)]
    rest = np.array([[4.0, 1.0], [3.0, 2.5], [1.0, 2.0], [0.5, 1.0]])
    c = l1spline.L1Curve(np.vstack([edge, rest]), order=2)
    got = c.solve(1, 0.0)
    # first the run, as one interval: the segments between its inner points
    # are exactly on y = 0; the segment touching the corner (u[7]..u[8])
    # bends by rounding-sized amounts and is not part of it
    assert got.interval[0] and not got.interval[1:].any()
    t0, t1 = got.t0[0], got.t1[0]
    assert t0 <= c.u[2] and c.u[6] <= t1 < c.u[8]
    inside = np.linspace(t0, t1, 501)
    assert np.all(c(inside)[:, 1] == 0.0)
    # the rest are isolated points after it (the corner knot is on y = 0)
    assert np.all(got.t0[1:] > t1) and np.all(got.t0[1:] == got.t1[1:])
    assert c.u[8] in got.t0[1:]


def test_queries_refuse_a_derivative_view_and_bad_coordinates():
    c = curve(CASES[1])
    dc = c.derivative()
    for call in (lambda: dc.solve(0, 0.0), lambda: dc.integral(0.0, 1.0), dc.antiderivative,
                 dc.area, lambda: dc.bezier(0), dc.bspline):
        with pytest.raises(ValueError, match="derivative view"):
            call()
    with pytest.raises(ValueError, match="coord"):
        c.solve(2, 0.0)
    with pytest.raises(ValueError, match="coord"):
        c.solve(-1, 0.0)
    with pytest.raises(ValueError, match="L1S_ERR_NOT_FINITE"):
        c.solve(0, float("nan"))


def test_long_queries_release_the_gil():
    from test_threads import _runs_without_gil

    p = points(300_000, 3, 5)
    c = l1spline.L1Curve(p, order=2)
    ring = l1spline.L1Curve(points(300_000, 2, 6), order=2, closed=True)
    raw, rawring = c._curve, ring._curve  # the extension's calls, no NumPy around them
    a, b = raw.start, raw.end
    assert _runs_without_gil(lambda: raw.solve(0, float(np.median(p[:, 0]))))
    assert _runs_without_gil(lambda: raw.integral(a, b))
    assert _runs_without_gil(raw.antiderivative)
    assert _runs_without_gil(raw.bspline)
    assert _runs_without_gil(rawring.area)
