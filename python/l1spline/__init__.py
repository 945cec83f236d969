# SPDX-License-Identifier: BSD-3-Clause
"""Local L1 C^k spline interpolation of very large point sets.

The NumPy binding of the l1spline C library (``libl1spline.so``), with the
conventions of :mod:`scipy.interpolate`:

- :class:`L1Spline`: functional data ``y(x)``, ``y`` of any shape along
  ``axis`` (like :class:`scipy.interpolate.CubicSpline`).
- :class:`L1Curve`: parametric curves in R^d (chordal, centripetal, uniform
  or given parameters), with curvature, arc length and sampling, exact
  queries (``solve``, ``integral``, ``antiderivative``, ``area``) and
  Bezier / B-spline export.
- :func:`fit_functional`, :func:`fit_curve`: only the knot derivatives
  D^1..D^K, in the C library's layout.
- :func:`stream`: fits a curve pushed in chunks, in bounded memory.

Every fit, evaluation, curvature, length, sampling and query call releases
the GIL.
``__version__`` is the loaded library's ``l1s_version_string()``.
"""
try:
    from . import _ext
except ImportError as exc:
    import pathlib as _pathlib

    if not any(_pathlib.Path(__file__).parent.glob("_ext*.so")):
        raise ImportError(
            f"l1spline: {_pathlib.Path(__file__).parent} has no compiled extension: this is "
            "the source tree (python/l1spline), found on sys.path before the installed "
            "package; run from another directory, or install the package first "
            "(README, 'From Python')"
        ) from exc
    raise ImportError(
        f"l1spline: cannot load the C extension or libl1spline.so ({exc}). The extension "
        "finds the library through the rpath recorded when the package was built, or "
        "through LD_LIBRARY_PATH; rebuild the package against an existing library "
        "(see the README, 'From Python')."
    ) from exc

from ._version import check_versions as _check_versions

__version__: str = _check_versions(
    _ext.HEADER_VERSION, _ext.library_version(), _ext.library_path()
)

from ._api import (  # noqa: E402  (after the version check, on purpose)
    MAX_ORDER,
    L1Curve,
    L1Spline,
    Piece,
    Roots,
    Stream,
    StreamPoints,
    default_threads,
    fit_curve,
    fit_functional,
    fit_pieces,
    stream,
)

__all__ = [
    "__version__",
    "MAX_ORDER",
    "L1Curve",
    "L1Spline",
    "Piece",
    "Roots",
    "Stream",
    "StreamPoints",
    "default_threads",
    "fit_curve",
    "fit_functional",
    "fit_pieces",
    "stream",
]
