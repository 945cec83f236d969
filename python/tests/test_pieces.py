# SPDX-License-Identifier: BSD-3-Clause
"""fit_pieces: corners kept sharp, dropouts cut, every piece the bits of
fitting its rows alone; the keyword options are checked."""
import numpy as np
import pytest

import l1spline

L = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [4, 1], [4, 2], [4, 3], [4, 4]], float)


def test_corner_sharp():
    pieces, skipped = l1spline.fit_pieces(L, order=2, corners=30)
    assert skipped == 0
    assert [(p.first, p.count, p.corner) for p in pieces] == [(0, 5, False), (4, 5, True)]
    a, b = pieces
    # Each side: the unit direction of its own run, D^2 zero (straight).
    assert np.array_equal(a.derivs[0], np.tile([1.0, 0.0], (5, 1)))
    assert np.array_equal(b.derivs[0], np.tile([0.0, 1.0], (5, 1)))
    assert not a.derivs[1].any() and not b.derivs[1].any()
    # The parameters continue across the corner: the corner's u in both.
    assert np.array_equal(a.u, [0, 1, 2, 3, 4]) and np.array_equal(b.u, [4, 5, 6, 7, 8])
    assert list(a.rows) == [0, 1, 2, 3, 4] and list(b.rows) == [4, 5, 6, 7, 8]
    # Uncut, the corner takes the tie-break's mean direction.
    _, d = l1spline.fit_curve(L, order=2)
    assert d[0][4, 0] > 0 and d[0][4, 1] > 0
    # A threshold above 90 degrees: one piece.
    pieces, _ = l1spline.fit_pieces(L, order=2, corners=91)
    assert len(pieces) == 1


def test_gaps_bits_of_the_rows_alone():
    rng = np.random.default_rng(5)
    p = np.cumsum(rng.uniform(-1, 1, (400, 3)), axis=0)
    p[[50, 51, 200]] = np.nan
    p[300:] += 100.0  # a jump
    for gaps in ("nan", 20.0):
        pieces, skipped = l1spline.fit_pieces(p, order=3, gaps=gaps)
        want = [(0, 50), (52, 148), (201, 199)] if gaps == "nan" else \
            [(0, 50), (52, 148), (201, 99), (300, 100)]
        assert [(q.first, q.count) for q in pieces] == want
        assert skipped == 3
        for q in pieces:
            u, d = l1spline.fit_curve(p[q.first:q.first + q.count], order=3)
            assert u.tobytes() == q.u.tobytes() and d.tobytes() == q.derivs.tobytes()
    # Every engine: the same bits.
    ref, _ = l1spline.fit_pieces(p, order=2, gaps="nan", engine="serial")
    for engine in ("batch", "pipeline"):
        for threads in (1, 2, 3):
            got, _ = l1spline.fit_pieces(p, order=2, gaps="nan", engine=engine, threads=threads)
            for a, b in zip(ref, got):
                assert a.derivs.tobytes() == b.derivs.tobytes()


def test_functional_and_closed():
    x = np.array([0, 1, 2, 10, 11, 12.0])
    y = np.array([[0], [1], [0], [1], [0], [2.0]])
    pieces, _ = l1spline.fit_pieces(y, x=x, order=1, gaps=3)
    assert [(q.first, q.count) for q in pieces] == [(0, 3), (3, 3)]
    d = l1spline.fit_functional(x[3:], y[3:, 0])
    assert d.tobytes() == pieces[1].derivs[:, :, 0].tobytes()
    with pytest.raises(ValueError):
        l1spline.fit_pieces(y, x=x, corners=30)
    # A closed square cut at its corners: four pieces of three rows.
    q = np.array([[1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2], [0, 1], [0, 0]], float)
    pieces, _ = l1spline.fit_pieces(q, closed=True, corners=30)
    assert [list(p.rows) for p in pieces] == [[1, 2, 3], [3, 4, 5], [5, 6, 7], [7, 0, 1]]


def test_options_checked():
    with pytest.raises(ValueError):
        l1spline.fit_pieces(L, corners=200)
    with pytest.raises(ValueError):
        l1spline.fit_pieces(L, gaps="gap")
    with pytest.raises(ValueError):
        l1spline.fit_pieces(L, gaps=0)
    p = L.copy()
    p[3, 1] = np.nan
    with pytest.raises(ValueError) as err:
        l1spline.fit_pieces(p, corners=30)
    assert err.value.status_name == "L1S_ERR_NOT_FINITE" and err.value.index == 3
    p[:] = np.nan
    with pytest.raises(ValueError) as err:
        l1spline.fit_pieces(p, gaps="nan")
    assert err.value.status_name == "L1S_ERR_TOO_FEW"
