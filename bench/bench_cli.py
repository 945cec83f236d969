#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Whole-process timing of the command-line program: `l1spline fit --order 2`
on a 1e6 x 3 float64 .npy file (a random walk, written here with the
standard library only), with --threads 1 and --threads 2, the minimum of
--reps runs each, interleaved (so that load on a shared machine hits both
alike). Prints one JSON line: {"kind": "cli_fit", "n":, "d":, "K":,
"t1":, "t2":, "speedup":, "cpu1":, "cpu2":, "load":}; bench_summary.py
--cli reads it. cpu1, cpu2: the CPU time (user + system) of the fastest
run of each; load: the 1-minute load average before the runs (on a
machine shared with other jobs, a two-thread run may not get two cores:
then t2 is close to cpu2).

    bench_cli.py L1SPLINE WORKDIR [--n N] [--reps R]
"""
import argparse
import json
import os
import random
import resource
import struct
import subprocess
import sys
import time
from array import array


def write_npy(path, n, d, seed=20261223):
    """A deterministic random walk, steps uniform in [-0.5, 0.5]^d, as a
    C-ordered float64 .npy (format 1.0)."""
    rng = random.Random(seed)
    data = array("d", bytes(8 * n * d))
    p = [0.0] * d
    for i in range(n):
        for c in range(d):
            data[i * d + c] = p[c]
            p[c] += rng.random() - 0.5
    if sys.byteorder != "little":
        data.byteswap()
    header = "{'descr': '<f8', 'fortran_order': False, 'shape': (%d, %d), }" % (n, d)
    pad = 64 - (10 + len(header) + 1) % 64
    header += " " * pad + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1"))
        f.write(data.tobytes())


def run_once(exe, inp, out, threads, order):
    """Wall time and CPU time (user + system) of one run."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([exe, "fit", "--order", str(order), "--threads", str(threads), "-q",
                    "-o", out, inp], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("exe")
    ap.add_argument("workdir")
    ap.add_argument("--n", type=int, default=1000000)
    ap.add_argument("--reps", type=int, default=3)
    a = ap.parse_args()
    d, order = 3, 2
    inp = os.path.join(a.workdir, "cli-walk-%d.npy" % a.n)
    out = os.path.join(a.workdir, "cli-walk-%d-fit.npy" % a.n)
    if not os.path.exists(inp):
        write_npy(inp, a.n, d)
    load = os.getloadavg()[0]
    run_once(a.exe, inp, out, 1, order)  # untimed: page cache, first touch
    best = {1: (float("inf"), 0.0), 2: (float("inf"), 0.0)}
    for _ in range(a.reps):
        for t in (1, 2):
            best[t] = min(best[t], run_once(a.exe, inp, out, t, order))
    os.remove(out)
    print(json.dumps({"kind": "cli_fit", "n": a.n, "d": d, "K": order, "t1": best[1][0],
                      "t2": best[2][0], "speedup": best[1][0] / best[2][0],
                      "cpu1": best[1][1], "cpu2": best[2][1], "load": load}))


if __name__ == "__main__":
    main()
