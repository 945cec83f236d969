# SPDX-License-Identifier: BSD-3-Clause
"""The public classes and functions; the C work is in :mod:`l1spline._ext`."""
import copy
import math
import operator
from typing import Any, Iterable, Iterator, NamedTuple, Optional, Tuple, Union

import numpy as np

from . import _ext

try:  # the optional global L1 methods (l1spline_global, GLPK)
    from . import _global
except ImportError:
    _global = None

ArrayLike = Any
Extrapolate = Union[bool, str, None]

#: Highest supported derivative order K (``L1S_MAX_ORDER``).
MAX_ORDER: int = _ext.MAX_ORDER

_ENGINES = {"auto": 0, "serial": 1, "batch": 2, "pipeline": 3}
_FRAMES = {"local": 0, "axes": 1}
_SAMPLE_BY = {"param": 0, "arclength": 1}
_PARAMS = {"chordal": 0, "centripetal": 1, "uniform": 2}
_GLOBAL_METHODS = {"global-c1": "C1", "global-c2": "C2", "two-step": "TWO_STEP"}
_EXTRAPOLATE_MODES = ("raise", "periodic")

# ---------------------------------------------------------------------------
# Argument checks shared by every entry point


def _as_float64(a: ArrayLike, name: str) -> np.ndarray:
    """``a`` as a C-contiguous float64 array: no copy when it is one already.

    Real numbers only (float, integer, bool dtypes): complex, object, string
    and date arrays are a TypeError rather than a silent cast.
    """
    arr = np.asarray(a)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name}: dtype {arr.dtype} is not a real number type (float, int, bool)")
    return np.asarray(arr, dtype=np.float64, order="C")


def _check_order(order: Any) -> int:
    try:
        k = operator.index(order)
    except TypeError:
        raise TypeError(f"order must be an integer, not {type(order).__name__}") from None
    if not 1 <= k <= MAX_ORDER:
        raise ValueError(f"the order is out of range: {k} (1 to {MAX_ORDER})")
    return k


def _method(method: str, order: Any, method_options: Optional[dict]):
    """None for the local method, else the global method's capsule."""
    if method == "local":
        if method_options:
            raise ValueError("method_options apply to the global methods only")
        return None
    if method not in _GLOBAL_METHODS:
        raise ValueError(
            f"method must be 'local', 'global-c1', 'global-c2' or 'two-step', not {method!r}"
        )
    if _global is None:
        raise NotImplementedError(
            f"method={method!r} needs the optional library l1spline_global (header "
            "l1spline/l1spline_global.h, built when GLPK is found), which this installation "
            "of the package was not built with; only method='local' is available"
        )
    kind = getattr(_global, _GLOBAL_METHODS[method])
    need = _global.order(kind)
    if _check_order(order) != need:
        raise ValueError(f"method={method!r} computes order {need}: pass order={need}")
    opts = dict(method_options or {})
    unknown = set(opts) - {"eps", "eps2", "lp_points"}
    if unknown:
        raise TypeError(f"unknown method_options: {', '.join(map(repr, sorted(unknown)))}")
    weights = []
    for name in ("eps", "eps2"):
        v = float(opts.get(name, math.nan))  # NaN: the library's default
        if name in opts and not (math.isfinite(v) and v >= 0):
            raise ValueError(f"method_options[{name!r}] must be finite and >= 0, not {v}")
        weights.append(v)
    lp_points = operator.index(opts.get("lp_points", -1))  # -1: the library's default
    if "lp_points" in opts and not 0 <= lp_points <= 2**31 - 1:
        raise ValueError(f"method_options['lp_points'] must be >= 0, not {lp_points}")
    eps, eps2 = weights
    return _global.method(kind, eps, eps2, lp_points)


def _run(fn, args: tuple, method):
    """fn(*args, method), with the solver's report on a solver failure."""
    try:
        return fn(*args, method)
    except RuntimeError as exc:
        if method is not None and getattr(exc, "status_name", "") == "L1S_ERR_SOLVER":
            exc.solver_status, exc.solver_iterations = _global.report(method)
        raise


def _choice(value: str, table: dict, name: str) -> int:
    try:
        return table[value]
    except (KeyError, TypeError):
        raise ValueError(f"{name} must be one of {', '.join(map(repr, table))}, not {value!r}") \
            from None


def _count(value: Optional[int], name: str) -> int:
    """None -> 0 (the library's default); else a positive integer."""
    if value is None:
        return 0
    k = operator.index(value)
    if k < 1 or k > 2**31 - 1:
        raise ValueError(f"{name} must be a positive integer or None, not {k}")
    return k


def _options(order, closed, frame, drop_duplicates, engine, threads, chunk, pin,
             param="chordal") -> tuple:
    """The option tuple every _ext fit takes (l1s_options' fields, in order)."""
    return (
        _check_order(order),
        int(bool(closed)),
        _choice(frame, _FRAMES, "frame"),
        int(bool(drop_duplicates)),
        _choice(engine, _ENGINES, "engine"),
        _count(threads, "threads"),
        _count(chunk, "chunk"),
        bool(pin),
        _choice(param, _PARAMS, "param"),
    )


def _functional_input(x: ArrayLike, y: ArrayLike, axis: int):
    """(x, y as n x m, trailing shape, axis) for a functional fit."""
    xa = _as_float64(x, "x")
    if xa.ndim != 1:
        raise ValueError(f"x must be 1-D, not of shape {xa.shape}")
    ya = np.asarray(y)
    if ya.dtype.kind not in "biuf":
        raise TypeError(f"y: dtype {ya.dtype} is not a real number type (float, int, bool)")
    if ya.ndim == 0:
        raise ValueError("y must have at least one dimension")
    ax = operator.index(axis)
    if not -ya.ndim <= ax < ya.ndim:
        raise ValueError(f"axis {ax} is out of range for y of {ya.ndim} dimensions")
    ax %= ya.ndim
    if ya.shape[ax] != xa.shape[0]:
        raise ValueError(
            f"x and y have different lengths along axis {ax}: {xa.shape[0]} and {ya.shape[ax]}"
        )
    moved = np.moveaxis(ya, ax, 0) if ax else ya  # (moveaxis costs microseconds)
    trailing = moved.shape[1:]
    m = math.prod(trailing)
    y2 = np.asarray(moved, dtype=np.float64, order="C").reshape(xa.shape[0], m)
    return xa, y2, trailing, ax


def _points_input(points: ArrayLike, u: Optional[ArrayLike]):
    pts = _as_float64(points, "points")
    if pts.ndim != 2:
        raise ValueError(f"points must be 2-D (n points x d coordinates), not of shape {pts.shape}")
    ua = None
    if u is not None:
        ua = _as_float64(u, "u")
        if ua.shape != (pts.shape[0],):
            raise ValueError(f"u must be 1-D with one value per point ({pts.shape[0]}), not "
                             f"of shape {ua.shape}")
    return pts, ua


# ---------------------------------------------------------------------------
# Derivative-only fits


def fit_functional(
    x: ArrayLike,
    y: ArrayLike,
    order: int = 1,
    closed: bool = False,
    *,
    method: str = "local",
    threads: Optional[int] = None,
    engine: str = "auto",
    chunk: Optional[int] = None,
    pin: bool = False,
    method_options: Optional[dict] = None,
) -> np.ndarray:
    """Knot derivatives D^1..D^K of functional data (``l1s_fit_functional``).

    Parameters
    ----------
    x : array_like, shape (n,)
        Strictly increasing abscissae.
    y : array_like, shape (n, ...)
        Values; every column (trailing index) is fitted independently.
    order : int, optional
        K, 1 to :data:`MAX_ORDER`: a C^K spline of degree 2K+1. Default 1.
    closed : bool, optional
        Periodic data: ``y[-1]`` must equal ``y[0]`` (one period on).
    method : {'local', 'global-c1', 'global-c2', 'two-step'}, optional
        The local method (default) or a global L1 baseline (see
        :class:`L1Spline`).
    threads : int or None, optional
        Worker threads; None: the library's default (physical cores, or
        ``OMP_NUM_THREADS``).
    engine : {'auto', 'serial', 'batch', 'pipeline'}, optional
        Which engine computes the derivatives; all give the same bits.
    chunk : int or None, optional
        Windows per task; None: the library's default.
    pin : bool, optional
        Pipeline engine: pin its workers to distinct cores.
    method_options : dict, optional
        Global methods only: ``eps`` (weight of sum |T_i|, default 1e-6),
        ``eps2`` (C2: weight of sum |M_i|, default 1e-6), ``lp_points``
        (midpoint-rule points per interval, default 8).

    Returns
    -------
    ndarray, shape (K, n, ...)
        ``out[j - 1]`` is D^j at every x, the C layout (K blocks of n x m).

    Raises
    ------
    ValueError
        Bad data (NaN, not increasing, too few points, ...): the message and
        the attributes ``index`` and ``column`` name the offending point.
    TypeError
        A non-real dtype (complex, object, ...).
    MemoryError
        The library ran out of memory or the size overflows.
    RuntimeError
        A global method's LP solver failed (attributes ``solver_status``,
        ``solver_iterations``).
    NotImplementedError
        A global method in an installation without l1spline_global.
    """
    meth = _method(method, order, method_options)
    xa, y2, trailing, _ = _functional_input(x, y, 0)
    opts = _options(order, closed, "local", False, engine, threads, chunk, pin)
    deriv = _run(_ext.fit_functional, (xa, y2) + opts, meth)
    return deriv.reshape((deriv.shape[0], xa.shape[0]) + trailing)


def fit_curve(
    points: ArrayLike,
    u: Optional[ArrayLike] = None,
    order: int = 1,
    closed: bool = False,
    frame: str = "local",
    drop_duplicates: bool = False,
    *,
    param: str = "chordal",
    method: str = "local",
    threads: Optional[int] = None,
    engine: str = "auto",
    chunk: Optional[int] = None,
    pin: bool = False,
    method_options: Optional[dict] = None,
) -> Tuple[np.ndarray, np.ndarray]:
    """Parameters and knot derivatives of a parametric curve (``l1s_fit_curve``).

    Parameters
    ----------
    points : array_like, shape (n, d)
        The points, one per row.
    u : array_like, shape (n,), optional
        Strictly increasing parameters; None: chordal (``u[0] = 0``, steps
        the distances between consecutive points).
    order : int, optional
        K, 1 to :data:`MAX_ORDER`. Default 1.
    closed : bool, optional
        Closed curve: the closing segment joins the last point to the first
        (a last point equal to the first is the closing repeat).
    frame : {'local', 'axes'}, optional
        Window frame: 'local' is rotation invariant, 'axes' the paper's
        coordinate-wise method.
    drop_duplicates : bool, optional
        Drop repeated consecutive points instead of failing.
    param : {'chordal', 'centripetal', 'uniform'}, optional
        With ``u=None``: the parameter step between consecutive points is
        the distance, its square root, or 1.
    method, threads, engine, chunk, pin, method_options
        As in :func:`fit_functional` (the global methods ignore ``frame``).

    Returns
    -------
    u : ndarray, shape (rows,)
        The parameters used (rows = n minus the dropped duplicates).
    derivs : ndarray, shape (K, rows, d)
        ``derivs[j - 1]`` is D^j at every kept point.

    Raises
    ------
    ValueError, TypeError, MemoryError
        As in :func:`fit_functional`; a duplicate point names the second of
        the two.
    """
    meth = _method(method, order, method_options)
    pts, ua = _points_input(points, u)
    opts = _options(order, closed, frame, drop_duplicates, engine, threads, chunk, pin, param)
    u_out, deriv, _ = _run(_ext.fit_curve, (pts, ua) + opts, meth)
    return u_out, deriv


class Piece(NamedTuple):
    """One piece of :func:`fit_pieces`: its input rows and its fit."""

    first: int  #: input row of its first point
    count: int  #: its input rows (a corner row belongs to two pieces)
    closed: bool  #: the whole closed input, uncut
    corner: bool  #: it starts at a corner shared with the piece before
    rows: np.ndarray  #: input row of every fitted point (duplicates dropped)
    u: np.ndarray  #: parameters (functional data: x)
    derivs: np.ndarray  #: (K, len(rows), d): ``derivs[j - 1]`` is D^j


def _gaps(gaps) -> Tuple[int, float]:
    """gaps=None, 'nan' or a distance -> (l1s_gaps, gap_distance)."""
    if gaps is None:
        return 0, 0.0
    if isinstance(gaps, str):
        if gaps != "nan":
            raise ValueError(f"gaps must be None, 'nan' or a positive distance, not {gaps!r}")
        return 1, 0.0
    g = float(gaps)
    if not (math.isfinite(g) and g > 0):
        raise ValueError(f"gaps: a distance must be positive and finite, not {g}")
    return 2, g


def fit_pieces(
    points: ArrayLike,
    order: int = 1,
    closed: bool = False,
    frame: str = "local",
    drop_duplicates: bool = False,
    *,
    corners: float = 0.0,
    gaps: Union[None, str, float] = None,
    x: Optional[ArrayLike] = None,
    param: str = "chordal",
    threads: Optional[int] = None,
    engine: str = "auto",
    chunk: Optional[int] = None,
    pin: bool = False,
) -> Tuple[list, int]:
    """The input cut at sharp corners and dropouts, every piece fitted on its own.

    ``l1s_split_pieces`` then ``l1s_fit_piece`` per piece (README, "After the
    fit"): the pieces share their corner rows (G0 there, C^K inside), rows
    holding a NaN belong to no piece, and every piece's derivatives are the
    bits of fitting its rows alone.

    Parameters
    ----------
    points : array_like, shape (n, d)
        The points (with ``x``: the values y of functional data, n x m).
    order, closed, frame, drop_duplicates, param, threads, engine, chunk, pin
        As in :func:`fit_curve`.
    corners : float, optional
        Cut at points whose turning angle exceeds this many degrees (0 to
        180; 0, the default, cuts nowhere). Curves only.
    gaps : None, 'nan' or float, optional
        'nan': cut at rows holding a NaN; a distance: also between
        consecutive points (functional data: x values) further apart.
    x : array_like, shape (n,), optional
        Abscissae: functional data (gaps only).

    Returns
    -------
    pieces : list of Piece
        In input order. The parameters continue across a corner (a piece
        after a gap starts at 0).
    skipped : int
        Input rows in no piece (NaN rows, points of one-point pieces).

    Raises
    ------
    ValueError
        Bad options, an infinity (or a NaN without ``gaps``), no piece of two
        points, and the errors of :func:`fit_curve`.
    """
    pts = _as_float64(points, "points")
    if pts.ndim != 2:
        raise ValueError(f"points must be 2-D (n points x d coordinates), not of shape {pts.shape}")
    xa = None
    if x is not None:
        xa = _as_float64(x, "x")
        if xa.shape != (pts.shape[0],):
            raise ValueError(f"x must be 1-D with one value per row ({pts.shape[0]}), not "
                             f"of shape {xa.shape}")
    c = float(corners)
    if not 0 <= c <= 180:
        raise ValueError(f"corners must be an angle from 0 to 180 degrees, not {c}")
    mode, dist = _gaps(gaps)
    opts = _options(order, closed, frame, drop_duplicates, engine, threads, chunk, pin, param)
    raw, skipped = _ext.split_pieces(pts, xa, *opts, c / 180.0 * math.pi, mode, dist)
    pieces = []
    u0 = 0.0
    n = pts.shape[0]
    for first, count, pclosed, corner in raw:
        if xa is not None:
            sl = slice(first, first + count)
            one = (opts[0], int(bool(pclosed))) + opts[2:]
            derivs = _ext.fit_functional(xa[sl], np.ascontiguousarray(pts[sl]), *one)
            rows = np.arange(first, first + count)
            u = xa[sl].copy()
        else:
            u, derivs = _ext.fit_piece(pts, (first, count, pclosed, corner),
                                       u0 if corner else 0.0, *opts)
            if pclosed:
                idx = np.arange(n)
            else:
                cyc = n - 1 if closed and n >= 2 and np.array_equal(pts[0], pts[-1]) else n
                idx = (first + np.arange(count)) % cyc
            seq = pts[idx]
            keep = np.ones(len(idx), dtype=bool)
            keep[1:] = np.any(seq[1:] != seq[:-1], axis=1)
            rows = idx[keep]
            u0 = float(u[-1])
        pieces.append(Piece(first, count, bool(pclosed), bool(corner), rows, u, derivs))
    return pieces, skipped


def default_threads() -> int:
    """The library's default thread count (``l1s_default_threads``).

    Returns
    -------
    int
        ``OMP_NUM_THREADS`` when set and valid, else the physical cores in
        the process's affinity mask.
    """
    return _ext.default_threads()


# ---------------------------------------------------------------------------
# Piecewise polynomials


def _bernstein(u: np.ndarray, end: float, closed: bool, derivs: np.ndarray) -> np.ndarray:
    """Bernstein coefficients (p + 1, segments, d) of the Hermite segments.

    ``derivs`` is (K + 1, knots, d); segment i joins knot i to knot i + 1
    (closed: the last one joins the last knot to the first over ``[u[-1],
    end]``). The j-th derivative at s = 0 of a degree-p Bernstein polynomial
    on [0, 1] is p!/(p-j)! times the j-th forward difference of its first
    coefficients, at s = 1 of its last ones; d/dt = d/ds / h.
    """
    k = derivs.shape[0] - 1
    p = 2 * k + 1
    if closed:
        left, right = derivs, np.roll(derivs, -1, axis=1)
        h = np.diff(np.append(u, end))
    else:
        left, right = derivs[:, :-1], derivs[:, 1:]
        h = np.diff(u)
    c = np.empty((p + 1,) + left.shape[1:])
    hcol = h.reshape((-1,) + (1,) * (left.ndim - 2))
    for j in range(k + 1):
        scale = hcol**j / math.perm(p, j)
        acc = scale * left[j]
        for i in range(j):
            acc = acc - (-1) ** (j - i) * math.comb(j, i) * c[i]
        c[j] = acc
        acc = scale * right[j]
        for i in range(j):
            acc = acc - (-1) ** i * math.comb(j, i) * c[p - i]
        c[p - j] = (-1) ** j * acc
    return c


class _Piecewise:
    """What L1Spline and L1Curve share: a wrapped l1s_curve and evaluation."""

    _curve: Any
    _nu: int
    extrapolate: Union[bool, str]

    def _init_extrapolate(self, extrapolate: Extrapolate, closed: bool) -> None:
        if extrapolate is None:
            extrapolate = "periodic" if closed else "raise"
        self.extrapolate = self._check_extrapolate(extrapolate)
        self._nu = 0

    @staticmethod
    def _check_extrapolate(mode: Extrapolate) -> Union[bool, str]:
        if isinstance(mode, (bool, np.bool_)):
            return bool(mode)
        if mode in _EXTRAPOLATE_MODES:
            return mode
        raise ValueError(f"extrapolate must be True, False, 'periodic' or 'raise', not {mode!r}")

    @property
    def order(self) -> int:
        """K: the spline is C^K, of degree 2K+1."""
        return self._curve.order

    @property
    def closed(self) -> bool:
        """True for a closed curve (periodic data)."""
        return self._curve.closed

    @property
    def domain(self) -> Tuple[float, float]:
        """(start, end) of the parameter; closed: end = start + period."""
        return (self._curve.start, self._curve.end)

    def _breakpoints(self) -> np.ndarray:
        u = self._curve.params()
        return np.append(u, self._curve.end) if self._curve.closed else np.array(u)

    def _bernstein_coefficients(self) -> np.ndarray:
        cv = self._curve
        derivs = np.stack([cv.derivs(j) for j in range(cv.order + 1)])
        return _bernstein(cv.params(), cv.end, cv.closed, derivs)

    def _evaluate(self, t: np.ndarray, nu: int, extrapolate: Extrapolate) -> np.ndarray:
        """Derivative nu at the 1-D parameters t: (count, d)."""
        nu = operator.index(nu) + self._nu
        if nu < 0:
            raise ValueError(
                f"nu must be >= 0 (antiderivatives: use to_scipy().antiderivative()), not {nu}"
            )
        mode = self.extrapolate if extrapolate is None else self._check_extrapolate(extrapolate)
        cv = self._curve
        deg = 2 * cv.order + 1
        keep = min(nu, deg)
        a, b = cv.start, cv.end
        if mode == "raise" or (cv.closed and mode in ("periodic", True)):
            out = cv.eval(t, keep)
        elif mode == "periodic":
            wrapped = np.ascontiguousarray(a + np.mod(t - a, b - a))
            out = cv.eval(wrapped, keep)
        else:
            inside = (t >= a) & (t <= b)
            if inside.all():
                out = cv.eval(t, keep)
            else:
                out = np.empty((t.shape[0], cv.dim))
                out[inside] = cv.eval(np.ascontiguousarray(t[inside]), keep)
                outside = ~inside
                if mode is False:
                    out[outside] = np.nan
                else:
                    out[outside] = self._taylor(t[outside], keep, a, b)
        if nu > deg:
            out = np.where(np.isnan(out), out, 0.0)
        return out

    def _taylor(self, t: np.ndarray, nu: int, a: float, b: float) -> np.ndarray:
        """Derivative nu of the end segments' polynomials continued past the
        ends: the Taylor expansion at the end point is the polynomial itself
        (its degree is 2K+1), evaluated by Horner's rule."""
        cv = self._curve
        deg = 2 * cv.order + 1
        ends = cv.eval_all(np.array([a, b]), deg)  # (2, deg + 1, d)
        below = t < a  # else above (or NaN, which stays NaN)
        side = np.where(below, 0, 1)
        dt = np.where(below, t - a, t - b)[:, None]
        coeff = [ends[side, j] / math.factorial(j - nu) for j in range(nu, deg + 1)]
        acc = coeff[-1]
        for cj in reversed(coeff[:-1]):
            acc = acc * dt + cj
        return acc

    def _derivative_copy(self, nu: int):
        nu = operator.index(nu)
        if nu < 0:
            raise ValueError(f"nu must be >= 0, not {nu}")
        other = copy.copy(self)
        other._nu = self._nu + nu
        return other


class L1Spline(_Piecewise):
    """Local L1 C^K spline of functional data ``y(x)``.

    Like :class:`scipy.interpolate.CubicSpline`: ``y`` may have any shape,
    its axis ``axis`` running along ``x``; every other index is an
    independent column. The spline is piecewise of degree 2K+1, C^K, local
    (D^K at a knot depends on the 4K+1 knots around it), keeps straight runs
    straight and does not overshoot at steps.

    Parameters
    ----------
    x : array_like, shape (n,)
        Strictly increasing abscissae. A float64 C-contiguous array is used
        without a copy (``spline.x`` is that array).
    y : array_like
        Values, ``y.shape[axis] == n``. float64 with ``axis=0`` and
        C-contiguous is used without a copy; other dtypes (float32,
        integers) and layouts are converted.
    order : int, optional
        K, 1 to :data:`MAX_ORDER`. Default 1 (C^1 cubic).
    axis : int, optional
        The axis of ``y`` along ``x``. Default 0.
    closed : bool, optional
        Periodic data: the last sample repeats the first one period on
        (``y[-1] == y[0]`` along ``axis``). Default False.
    method : {'local', 'global-c1', 'global-c2', 'two-step'}, optional
        The local five-point method (default), or Lavery's global L1
        splines as a baseline (linear programs, O(n^1.5) or worse):
        'global-c1' (order 1), 'global-c2' and 'two-step' (order 2). They
        need the optional library l1spline_global (GLPK; GPL-3) and raise
        NotImplementedError without it.
    threads : int or None, optional
        Worker threads of the fit; None: the library's default.
    engine : {'auto', 'serial', 'batch', 'pipeline'}, optional
        The fit's engine; every engine and thread count gives the same bits.
    extrapolate : bool, 'periodic', 'raise' or None, optional
        Outside ``[x[0], x[-1]]``: 'raise' (ValueError naming the first such
        point, the library's policy; default when open), 'periodic' (default
        when closed), True (continue the end polynomials), False (NaN).
    chunk : int or None, optional
        Windows per engine task; None: the library's default.
    pin : bool, optional
        Pipeline engine: pin its workers to distinct cores.
    method_options : dict, optional
        Global methods: ``eps``, ``eps2``, ``lp_points`` (see
        :func:`fit_functional`).

    Attributes
    ----------
    x : ndarray, shape (n,)
        The abscissae (float64).
    axis : int
        The interpolation axis of ``y``.
    extrapolate : bool or str
        The default extrapolation mode of ``__call__``.

    Raises
    ------
    ValueError
        Bad data: the message, and the exception's ``index`` and
        ``column`` attributes, name the offending point and column (the
        column of ``y`` reshaped to (n, m), C order) as the C report does.
    TypeError
        A non-real dtype (complex, object, strings).
    MemoryError
        Out of memory.
    NotImplementedError
        A global method without l1spline_global.

    Examples
    --------
    >>> import numpy as np, l1spline
    >>> x = np.arange(8.0)
    >>> y = np.array([0, 0, 0, 0, 1, 1, 1, 1.0])
    >>> s = l1spline.L1Spline(x, y, order=2)
    >>> bool(np.all((s(np.linspace(0, 7, 50)) >= 0) & (s(np.linspace(0, 7, 50)) <= 1)))
    True
    """

    def __init__(
        self,
        x: ArrayLike,
        y: ArrayLike,
        order: int = 1,
        axis: int = 0,
        closed: bool = False,
        method: str = "local",
        threads: Optional[int] = None,
        engine: str = "auto",
        extrapolate: Extrapolate = None,
        *,
        chunk: Optional[int] = None,
        pin: bool = False,
        method_options: Optional[dict] = None,
    ) -> None:
        meth = _method(method, order, method_options)
        xa, y2, trailing, ax = _functional_input(x, y, axis)
        opts = _options(order, closed, "local", False, engine, threads, chunk, pin)
        self._curve = _run(_ext.curve_fit_functional, (xa, y2) + opts, meth)
        self.x = xa
        self.axis = ax
        self._trailing = trailing
        self._init_extrapolate(extrapolate, bool(closed))

    def __call__(self, x: ArrayLike, nu: int = 0, extrapolate: Extrapolate = None) -> np.ndarray:
        """Evaluate the spline or its derivative.

        Parameters
        ----------
        x : array_like
            Points to evaluate at.
        nu : int, optional
            Derivative order (0: the values). Above 2K+1 the derivative is
            0; derivatives above K are the segments' own (not continuous at
            knots).
        extrapolate : bool, 'periodic', 'raise' or None, optional
            Overrides the object's ``extrapolate`` for this call.

        Returns
        -------
        ndarray
            Shape ``y.shape[:axis] + x.shape + y.shape[axis+1:]``, as SciPy's.
        """
        t = _as_float64(x, "x")
        vals = self._evaluate(t.reshape(-1), nu, extrapolate)
        out = vals.reshape(t.shape + self._trailing)
        if self.axis:
            nx = t.ndim
            dims = list(range(out.ndim))
            out = out.transpose(dims[nx:nx + self.axis] + dims[:nx] + dims[nx + self.axis:])
        return out

    def derivative(self, nu: int = 1) -> "L1Spline":
        """The spline of the nu-th derivative.

        Parameters
        ----------
        nu : int, optional
            Derivative order (default 1).

        Returns
        -------
        L1Spline
            A view on the same knot data whose ``__call__`` evaluates the
            derivative (``order``, ``c`` and ``derivs`` describe the
            underlying spline; ``to_scipy()`` returns the derivative's).
        """
        return self._derivative_copy(nu)

    def derivs(self, j: int) -> np.ndarray:
        """D^j at the knots, j = 0..K (0: the values).

        Parameters
        ----------
        j : int
            Derivative order.

        Returns
        -------
        ndarray, shape (n,) + the trailing shape of y
            Read-only (a view of the library's data when open; closed: the
            last row repeats the first, one period on).
        """
        d = self._curve.derivs(operator.index(j))
        if self._curve.closed:
            d = np.concatenate([d, d[:1]])
        return d.reshape((d.shape[0],) + self._trailing)

    @property
    def c(self) -> np.ndarray:
        """Bernstein coefficients, shape (2K+2, n-1) + trailing shape of y.

        ``scipy.interpolate.BPoly(spline.c, spline.x)`` is the same
        piecewise polynomial (that is what :meth:`to_scipy` returns).
        """
        c = self._bernstein_coefficients()
        return c.reshape(c.shape[:2] + self._trailing)

    def to_scipy(self):
        """The spline as a :class:`scipy.interpolate.BPoly`.

        It agrees with the spline to rounding, so SciPy's ``integrate``,
        ``antiderivative``, ``derivative`` work on it, and
        ``scipy.interpolate.PPoly.from_bernstein_basis(s.to_scipy())`` gives
        ``roots`` and ``solve``. Extrapolation: 'periodic'
        for closed data, else the polynomials continued (BPoly has no
        raising mode; 'nan'/False is kept as False). Needs SciPy.

        Returns
        -------
        scipy.interpolate.BPoly
        """
        BPoly = _scipy_bpoly()
        ext = self.extrapolate
        if ext == "raise":
            ext = True
        # BPoly(axis=a) wants the (order, interval) axes of c at a and a + 1
        c = np.moveaxis(self.c, (0, 1), (self.axis, self.axis + 1))
        bp = BPoly(c, self._breakpoints(), extrapolate=ext, axis=self.axis)
        return bp.derivative(self._nu) if self._nu else bp


class L1Curve(_Piecewise):
    """Local L1 C^K spline curve through points in R^d.

    Parameters
    ----------
    points : array_like, shape (n, d)
        The points. float64 C-contiguous arrays are used without a copy.
    u : array_like, shape (n,), optional
        Strictly increasing parameters; None: from the points, as ``param``
        says (default chordal).
    order : int, optional
        K, 1 to :data:`MAX_ORDER`. Default 1.
    closed : bool, optional
        Closed curve (the closing segment joins the last point to the first;
        with ``u`` given, the last point must repeat the first).
    frame : {'local', 'axes'}, optional
        'local': each window's own orthonormal frame (rotation invariant);
        'axes': the paper's coordinate-wise method.
    drop_duplicates : bool, optional
        Drop repeated consecutive points (``dropped`` counts them) instead
        of a ValueError.
    method, method_options : optional
        As in :class:`L1Spline` (the global methods use the raw axes).
    threads, engine, chunk, pin
        As in :class:`L1Spline`.
    extrapolate : bool, 'periodic', 'raise' or None, optional
        As in :class:`L1Spline` (default: 'raise' open, 'periodic' closed).
    param : {'chordal', 'centripetal', 'uniform'}, optional
        With ``u=None``: the parameter step is the distance between
        consecutive points, its square root, or 1.

    Raises
    ------
    ValueError, TypeError, MemoryError, NotImplementedError
        As in :class:`L1Spline`.

    Examples
    --------
    >>> import numpy as np, l1spline
    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    >>> c = l1spline.L1Curve(square, order=2, closed=True)
    >>> round(c.length(), 6) >= 4.0
    True
    """

    def __init__(
        self,
        points: ArrayLike,
        u: Optional[ArrayLike] = None,
        order: int = 1,
        closed: bool = False,
        frame: str = "local",
        drop_duplicates: bool = False,
        method: str = "local",
        threads: Optional[int] = None,
        engine: str = "auto",
        extrapolate: Extrapolate = None,
        *,
        param: str = "chordal",
        chunk: Optional[int] = None,
        pin: bool = False,
        method_options: Optional[dict] = None,
    ) -> None:
        meth = _method(method, order, method_options)
        pts, ua = _points_input(points, u)
        opts = _options(order, closed, frame, drop_duplicates, engine, threads, chunk, pin, param)
        self._curve = _run(_ext.curve_fit, (pts, ua) + opts, meth)
        self.points = pts
        self._init_extrapolate(extrapolate, bool(closed))

    @property
    def dim(self) -> int:
        """d, the dimension of the space."""
        return self._curve.dim

    @property
    def dropped(self) -> int:
        """Consecutive duplicates dropped by the fit (``drop_duplicates``)."""
        return self._curve.dropped

    @property
    def u(self) -> np.ndarray:
        """The knots' parameters, shape (knots,), read-only (closed: the
        closing repeat is not a knot; its parameter is ``domain[1]``)."""
        return self._curve.params()

    def derivs(self, j: int) -> np.ndarray:
        """D^j at the knots, shape (knots, d), j = 0..K (0: the points).

        Parameters
        ----------
        j : int
            Derivative order.

        Returns
        -------
        ndarray
            A read-only view of the library's data.
        """
        return self._curve.derivs(operator.index(j))

    def __call__(self, t: ArrayLike, nu: int = 0, extrapolate: Extrapolate = None) -> np.ndarray:
        """Position (or derivative ``nu``) at parameters t.

        Parameters
        ----------
        t : array_like
            Parameters.
        nu : int, optional
            Derivative order, as in :meth:`L1Spline.__call__`.
        extrapolate : bool, 'periodic', 'raise' or None, optional
            Overrides the object's ``extrapolate``.

        Returns
        -------
        ndarray, shape t.shape + (d,)
        """
        ta = _as_float64(t, "t")
        return self._evaluate(ta.reshape(-1), nu, extrapolate).reshape(ta.shape + (self.dim,))

    def derivative(self, nu: int = 1) -> "L1Curve":
        """The curve's nu-th derivative (a view; see :meth:`L1Spline.derivative`).

        Parameters
        ----------
        nu : int, optional
            Derivative order (default 1).

        Returns
        -------
        L1Curve
        """
        return self._derivative_copy(nu)

    def curvature(self, t: ArrayLike) -> np.ndarray:
        """Curvature at parameters t (``l1s_curve_curvature``).

        d = 2: signed (counter-clockwise positive); d = 1: 0; d >= 3: the
        unsigned curvature. 0 where the tangent vanishes. Open curves raise
        ValueError outside the domain, closed ones wrap.

        Parameters
        ----------
        t : array_like
            Parameters.

        Returns
        -------
        ndarray, shape t.shape
        """
        ta = _as_float64(t, "t")
        return self._curve.curvature(ta.reshape(-1)).reshape(ta.shape)

    def length(self, t0: Optional[float] = None, t1: Optional[float] = None) -> float:
        """Arc length from t0 to t1 (default: the whole domain).

        Relative accuracy 1e-12 or better (adaptive Gauss-Legendre).

        Parameters
        ----------
        t0, t1 : float, optional
            ``t0 <= t1`` inside the domain (closed curves: ``t1 - t0`` may
            exceed the period).

        Returns
        -------
        float
        """
        a, b = self.domain
        return self._curve.length(a if t0 is None else float(t0), b if t1 is None else float(t1))

    def sample(self, count: int, by: str = "param", return_params: bool = False):
        """``count`` points uniform in the parameter or in arc length.

        Parameters
        ----------
        count : int
            Number of points (open: >= 2, start and end included; closed:
            >= 1, the end excluded).
        by : {'param', 'arclength'}, optional
            Uniform in the parameter (default) or in arc length (relative
            accuracy 1e-10).
        return_params : bool, optional
            Also return the parameters.

        Returns
        -------
        points : ndarray, shape (count, d)
        t : ndarray, shape (count,)
            Only with ``return_params``: ``(t, points)``.
        """
        t = self._curve.sample(operator.index(count), _choice(by, _SAMPLE_BY, "by"))
        pts = self._curve.eval(t, 0)
        return (t, pts) if return_params else pts

    @property
    def c(self) -> np.ndarray:
        """Bernstein coefficients, shape (2K+2, segments, d), as BPoly's."""
        return self._bernstein_coefficients()

    def to_scipy(self):
        """The curve as a :class:`scipy.interpolate.BPoly` of values in R^d.

        Agrees with the curve to rounding; 'periodic' extrapolation when
        closed; ``integrate`` and ``antiderivative`` work on it, and
        ``PPoly.from_bernstein_basis`` converts it for ``roots``. Needs SciPy.

        Returns
        -------
        scipy.interpolate.BPoly
        """
        BPoly = _scipy_bpoly()
        ext = self.extrapolate
        if ext == "raise":
            ext = True
        bp = BPoly(self.c, self._breakpoints(), extrapolate=ext)
        return bp.derivative(self._nu) if self._nu else bp

    # -- queries and export (l1spline.h, "Queries and export") -------------

    def _query(self, what: str):
        if self._nu:
            raise ValueError(f"{what}() applies to the curve itself, not to a derivative view")
        return self._curve

    def solve(self, coord: int, value: float) -> "Roots":
        """Every parameter where coordinate ``coord`` equals ``value`` (a
        plane cut), in parameter order (``l1s_curve_solve``).

        Exact root isolation on the Bernstein coefficients (no sampling),
        polished to a few ulps of t. A tangent touch, a root of higher
        multiplicity or a root at a knot is reported once; a run of the
        curve lying on the value is one interval. Closed curves: roots in
        ``[start, end)``; an interval through the seam ends past ``end``
        and comes last.

        Parameters
        ----------
        coord : int
            The coordinate, 0 to d - 1.
        value : float
            The value it takes.

        Returns
        -------
        Roots
            ``t0``, ``t1`` (equal for a point) and ``interval`` (bool).

        Examples
        --------
        >>> import numpy as np, l1spline
        >>> c = l1spline.L1Curve(np.array([[0, 0], [1, 2], [2, 0], [3, 2.0]]), order=2)
        >>> r = c.solve(1, 1.0)
        >>> len(r.t0), bool(r.interval.any())
        (3, False)
        """
        cv = self._query("solve")
        k = operator.index(coord)
        if not 0 <= k < cv.dim:
            raise ValueError(f"coord = {k} is outside 0..{cv.dim - 1}")
        t, interval = cv.solve(k, float(value))
        return Roots(t[:, 0], t[:, 1], interval)

    def integral(self, t0: float, t1: float) -> np.ndarray:
        """The integral of every coordinate in t over [t0, t1]
        (``l1s_curve_integral``), exact on the Bernstein coefficients.

        t1 < t0 gives the negative. Open curves: both inside the domain
        (else a ValueError); closed curves: any t, whole periods included.

        Parameters
        ----------
        t0, t1 : float
            The bounds.

        Returns
        -------
        ndarray, shape (d,)

        Examples
        --------
        >>> import numpy as np, l1spline
        >>> c = l1spline.L1Curve(np.array([[0, 0], [1, 1], [2, 2], [3, 3.0]]))
        >>> (c.integral(0.0, c.domain[1]) / c.domain[1]).round(12).tolist()  # a line: the mean
        [1.5, 1.5]
        """
        return self._query("integral").integral(float(t0), float(t1))

    def antiderivative(self) -> "L1Curve":
        """The antiderivative in t of every coordinate, from the start, as a
        new open curve of order K + 1 on the same knots
        (``l1s_curve_antiderivative``; closed curves: one period, the start's
        knot repeated at the end).

        Returns
        -------
        L1Curve
            ``a(t)`` is the integral from ``domain[0]`` to t; ``a(t, 1)``
            is this curve.

        Raises
        ------
        ValueError
            K = :data:`MAX_ORDER` (the result's order would exceed it).
        """
        raw = self._query("antiderivative").antiderivative()
        out = L1Curve.__new__(L1Curve)
        out._curve = raw
        out.points = raw.derivs(0)
        out._init_extrapolate(None, False)
        return out

    def area(self) -> float:
        """The signed area enclosed by a closed planar curve (d = 2),
        counter-clockwise positive (``l1s_curve_area``), exact on products
        of Bernstein polynomials.

        Raises
        ------
        ValueError
            An open curve, or d != 2.

        Examples
        --------
        >>> import numpy as np, l1spline
        >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
        >>> round(l1spline.L1Curve(square, closed=True).area(), 6)  # the sides bulge out
        1.366667
        """
        cv = self._query("area")
        if not cv.closed or cv.dim != 2:
            raise ValueError("area() needs a closed planar curve (closed=True, d = 2), "
                             f"not {'a closed' if cv.closed else 'an open'} curve in R^{cv.dim}")
        return cv.area()

    def bezier(self, seg: int) -> np.ndarray:
        """The 2K + 2 Bezier control points of segment ``seg``
        (``l1s_curve_bezier``), for the segment's own parameter range
        ``[u[seg], u[seg + 1]]`` (closed: the last segment ends at
        ``domain[1]``).

        Parameters
        ----------
        seg : int
            0 to segments - 1 (segments: knots - 1 open, knots closed).

        Returns
        -------
        ndarray, shape (2K + 2, d)
        """
        cv = self._query("bezier")
        k = operator.index(seg)
        segments = cv.knots if cv.closed else cv.knots - 1
        if not 0 <= k < segments:
            raise ValueError(f"seg = {k} is outside 0..{segments - 1}")
        return cv.bezier(k)

    def bspline(self) -> Tuple[np.ndarray, np.ndarray, int]:
        """The whole curve as a clamped B-spline of degree 2K + 1
        (``l1s_curve_bspline``): ``(t, c, k)`` as
        :class:`scipy.interpolate.BSpline` takes them.

        End knots repeated 2K + 2 times, interior knots K + 1 times (C^K);
        ``c`` has shape (ncoef, d). The same curve: ``BSpline(t, c, k)``
        agrees with it to rounding. Closed curves: the open B-spline over
        one period, the closing segment included, its first control point
        equal to its last.

        Returns
        -------
        t : ndarray, shape (nknots,)
        c : ndarray, shape (nknots - k - 1, d)
        k : int
            The degree 2K + 1.
        """
        cv = self._query("bspline")
        knots, ctrl = cv.bspline()
        return knots, ctrl, 2 * cv.order + 1


def _scipy_bpoly():
    try:
        from scipy.interpolate import BPoly
    except ImportError as exc:
        raise ImportError("to_scipy() needs SciPy (Debian: python3-scipy)") from exc
    return BPoly


class Roots(NamedTuple):
    """The solutions of :meth:`L1Curve.solve`, in parameter order.

    Attributes
    ----------
    t0, t1 : ndarray of float64, shape (count,)
        A root t0 == t1, or an interval [t0, t1] on which the coordinate
        equals the value.
    interval : ndarray of bool, shape (count,)
        True for an interval.
    """

    t0: np.ndarray
    t1: np.ndarray
    interval: np.ndarray


# ---------------------------------------------------------------------------
# Streams


class StreamPoints(NamedTuple):
    """Points of a stream that became final.

    Attributes
    ----------
    index : ndarray of int64, shape (count,)
        Their indices among the kept points (0-based, consecutive over the
        whole stream: the row numbers of :func:`fit_curve`'s output).
    u : ndarray, shape (count,)
        Their parameters (as ``param`` says; default chordal).
    points : ndarray, shape (count, d)
        D^0: the points themselves.
    derivs : ndarray, shape (K, count, d)
        ``derivs[j - 1]`` is D^j, as :func:`fit_curve` gives it.
    """

    index: np.ndarray
    u: np.ndarray
    points: np.ndarray
    derivs: np.ndarray


class Stream:
    """An open parametric curve fitted as its points arrive (``l1s_stream``).

    Made by :func:`stream`. A point is final once 2K further points have
    arrived; memory is O(K^2 d) whatever the stream's length, and the
    results are the bits of :func:`fit_curve` on all the points. One thread
    at a time (a second concurrent call is a RuntimeError).

    Parameters
    ----------
    d : int
        Dimension of the points.
    order : int, optional
        K, 1 to :data:`MAX_ORDER`.
    frame : {'local', 'axes'}, optional
        As in :class:`L1Curve`.
    drop_duplicates : bool, optional
        As in :class:`L1Curve`.
    param : {'chordal', 'centripetal', 'uniform'}, optional
        As in :class:`L1Curve`.

    Attributes
    ----------
    d, order : int
        As given.
    """

    def __init__(self, d: int, order: int = 1, frame: str = "local",
                 drop_duplicates: bool = False, param: str = "chordal") -> None:
        dd = operator.index(d)
        self._stream = _ext.Stream(dd, _check_order(order), _choice(frame, _FRAMES, "frame"),
                                   bool(drop_duplicates), _choice(param, _PARAMS, "param"))
        self.d = dd
        self.order = _check_order(order)

    def push(self, points: ArrayLike) -> StreamPoints:
        """Add points; return those that became final.

        Parameters
        ----------
        points : array_like, shape (count, d) or (d,)
            The next points (copied by the library; the array may be reused).

        Returns
        -------
        StreamPoints
            Possibly empty.

        Raises
        ------
        ValueError
            NaN, a duplicate, a lost chord: the index counts over the whole
            stream; after a failure every later call fails the same way.
        """
        pts = _as_float64(points, "points")
        if pts.ndim == 1:
            pts = pts.reshape(1, -1)
        if pts.ndim != 2:
            raise ValueError(f"points must be (count, d) or (d,), not of shape {pts.shape}")
        return StreamPoints(*self._stream.push(pts))

    def finish(self) -> StreamPoints:
        """End the input and return the remaining points.

        Returns
        -------
        StreamPoints

        Raises
        ------
        ValueError
            Too few points in the whole stream (fewer than 2).
        """
        return StreamPoints(*self._stream.finish())

    def feed(self, chunks: Iterable[ArrayLike]) -> Iterator[StreamPoints]:
        """Push every chunk of an iterable, then finish; yield what is final.

        Parameters
        ----------
        chunks : iterable of array_like
            Chunks of points, each (count, d).

        Yields
        ------
        StreamPoints
            After each chunk (possibly empty), and once after the end.
        """
        for chunk in chunks:
            yield self.push(chunk)
        yield self.finish()


def stream(d: int, order: int = 1, frame: str = "local", drop_duplicates: bool = False,
           param: str = "chordal") -> Stream:
    """A :class:`Stream` of open parametric points in R^d.

    Parameters
    ----------
    d, order, frame, drop_duplicates, param
        As in :class:`Stream`.

    Returns
    -------
    Stream

    Examples
    --------
    >>> import numpy as np, l1spline
    >>> s = l1spline.stream(2, order=1)
    >>> chunks = np.array_split(np.c_[np.arange(10.0), np.arange(10.0) ** 2], 3)
    >>> sum(len(p.u) for p in s.feed(chunks))
    10
    """
    return Stream(d, order, frame, drop_duplicates, param)
