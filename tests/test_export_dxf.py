#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""l1spline export to DXF, read back by ezdxf (Debian python3-ezdxf): the
SPLINE entity evaluated by ezdxf's own B-spline code must equal `l1spline
sample` at the same parameters to 1e-12 of the curve's size, for 2-D and
3-D curves, orders 1 to 4, 8 and 16 (degree 3 to 33), open and closed; the document
passes ezdxf's audit. Exit 77 (ctest: skipped) when ezdxf is missing.

Usage: test_export_dxf.py L1SPLINE_BINARY"""
import math
import os
import subprocess
import sys
import tempfile

try:
    import ezdxf
except ImportError:
    print("SKIP: python3-ezdxf is not installed (scripts/setup.sh installs it)")
    sys.exit(77)

CLI = sys.argv[1]


def points(n, d, closed):
    out = []
    for i in range(n):
        a = 2 * math.pi * i / (n if closed else n + 3)
        r = 2 + 0.3 * math.cos(3 * a) + 0.05 * (i % 3)
        p = [r * math.cos(a), r * math.sin(a)]
        if d == 3:
            p.append(math.sin(2 * a) + 0.1 * a)
        out.append(p)
    return out


def run(args):
    r = subprocess.run([CLI] + args, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("l1spline %s failed: %s" % (" ".join(args), r.stderr))
    return r.stdout


def check(tmp, d, order, closed):
    pts = points(29, d, closed)
    inp = os.path.join(tmp, "in.csv")
    with open(inp, "w") as f:
        for p in pts:
            f.write(",".join(repr(v) for v in p) + "\n")
    fit = ["--order", str(order)] + (["--closed"] if closed else [])
    dxf = os.path.join(tmp, "out.dxf")
    run(["export", "-q", "-o", dxf] + fit + [inp])
    doc = ezdxf.readfile(dxf)
    auditor = doc.audit()
    assert not auditor.errors, [str(e) for e in auditor.errors]
    splines = [e for e in doc.modelspace() if e.dxftype() == "SPLINE"]
    assert len(splines) == 1, len(splines)
    sp = splines[0]
    assert sp.dxf.degree == 2 * order + 1
    knots = list(sp.knots)
    nseg = len(pts) if closed else len(pts) - 1
    assert len(sp.control_points) == (nseg + 1) * (order + 1)
    tool = sp.construction_tool()
    t0, t1 = knots[0], knots[-1]
    ts = [t0 + (t1 - t0) * k / 400 for k in range(400)] + [t1]
    at = os.path.join(tmp, "at.txt")
    with open(at, "w") as f:
        f.write("\n".join(repr(t) for t in ts) + "\n")
    rows = run(["sample", "-q", "--at", at] + fit + [inp]).splitlines()[1:]
    scale = max(abs(v) for p in pts for v in p)
    worst = 0.0
    for t, row in zip(ts, rows):
        want = [float(v) for v in row.split(",")[1:]]
        got = list(tool.point(t))
        for c in range(d):
            worst = max(worst, abs(got[c] - want[c]))
        if d == 2:
            assert got[2] == 0.0
    assert len(rows) == len(ts)
    assert worst <= 1e-12 * scale, (d, order, closed, worst, scale)
    return worst / scale


def main():
    with tempfile.TemporaryDirectory() as tmp:
        n = 0
        for d in (2, 3):
            for order in (1, 2, 3, 4, 8, 16):
                for closed in (False, True):
                    rel = check(tmp, d, order, closed)
                    n += 1
                    print("d=%d K=%d closed=%d: largest difference %.2e of the size"
                          % (d, order, closed, rel))
        print("ok: %d DXF files read back by ezdxf %s" % (n, ezdxf.__version__))


main()
