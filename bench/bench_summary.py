#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Summary of an l1s_bench JSON file (--benchmark_out): tables with ratios to
the GSL baselines, then one PASS/FAIL line per scaling check and target.

    bench_summary.py BENCH.json [--mem MEM.jsonl] [--markdown OUT.md]
                     [--partial]

Figures: the minimum over repetitions where a benchmark was repeated (noise
on a shared machine only ever adds time), else the single run; wall time
throughout (the benchmarks use UseRealTime). --partial: checks without data
print SKIP instead of FAIL (a --benchmark_filter run). Exit code: 0, or 3
when a check failed.
"""
import argparse
import json
import math
import re
import sys

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}

# The original arc-length sampling (de Casteljau, adaptive Gauss-Legendre, no
# length table, one thread; the library before 2026-12-16): microseconds a
# sample on this benchmark's case (1e6 samples on the 1e6-knot d = 3, K = 2
# walk), CPU time, measured side by side with the current code on the
# 2-core development VM on 2026-12-23 under a load average of 4-6: 17.0 to
# 17.9 us (README "Performance"). The issue quotes 9-20 us for the original
# on its cases; --orig-sample-us=9 checks against the low end.
ORIG_SAMPLE_US = 17.0


def parse_key(run_name):
    """'fit_curve/d:3/K:2/open/.../n:1000000/repeats:3/real_time' ->
    ('fit_curve/open', {'d': '3', 'K': '2', ..., 'n': '1000000'})."""
    fam, kv = [], {}
    for part in run_name.split("/"):
        if part == "real_time" or part.startswith("repeats:"):
            continue
        if ":" in part:
            k, v = part.split(":", 1)
            kv[k] = v
        else:
            fam.append(part)
    return "/".join(fam), kv


class Results:
    def __init__(self, path):
        with open(path) as f:
            text = f.read()
        # A --filter that matches no benchmark (e.g. --filter=cli) leaves
        # the JSON file empty.
        doc = json.loads(text) if text.strip() else {}
        self.context = doc.get("context", {})
        self.rows = []  # (family, kv, record) of the figure we use
        self.errors = []
        self.bigo = {}  # run_name key -> {"coef":, "rms":, "big_o":}
        single, mins = {}, {}
        for b in doc.get("benchmarks", []):
            fam, kv = parse_key(b["run_name"])
            key = (fam, tuple(sorted(kv.items())))
            if b.get("error_occurred"):
                if key not in [(e[0], e[1]) for e in self.errors]:
                    self.errors.append((fam, tuple(sorted(kv.items())), b.get("error_message", "")))
                continue
            if b.get("run_type") == "aggregate":
                agg = b.get("aggregate_name")
                if agg == "min":
                    mins[key] = b
                elif agg == "BigO":
                    self.bigo.setdefault(key, {})["coef"] = b.get("real_coefficient")
                    self.bigo[key]["big_o"] = b.get("big_o")
                elif agg == "RMS":
                    self.bigo.setdefault(key, {})["rms"] = b.get("rms")
            else:
                # Repeated without aggregates-only: keep the fastest.
                t = b["real_time"] * UNIT[b.get("time_unit", "ns")]
                if key not in single or t < single[key]["_t"]:
                    b = dict(b)
                    b["_t"] = t
                    single[key] = b
        for key, b in single.items():
            if key not in mins:
                mins[key] = b
        for (fam, kvt), b in mins.items():
            rec = dict(b)
            rec["seconds"] = b["real_time"] * UNIT[b.get("time_unit", "ns")]
            rec["cpu_seconds"] = b["cpu_time"] * UNIT[b.get("time_unit", "ns")]
            self.rows.append((fam, dict(kvt), rec))

    def find(self, fam, **want):
        """Records of family fam whose keys match want (values as strings)."""
        out = []
        for f, kv, rec in self.rows:
            if f != fam:
                continue
            if all(kv.get(k) == str(v) for k, v in want.items()):
                out.append((kv, rec))
        return out

    def seconds(self, fam, **want):
        r = self.find(fam, **want)
        return r[0][1]["seconds"] if len(r) == 1 else None

    def cpu_seconds(self, fam, **want):
        """The main thread's CPU time: the work itself for single-threaded
        figures, whatever else shares the machine."""
        r = self.find(fam, **want)
        return r[0][1]["cpu_seconds"] if len(r) == 1 else None

    def error_of(self, fam, **want):
        for f, kvt, msg in self.errors:
            kv = dict(kvt)
            if f == fam and all(kv.get(k) == str(v) for k, v in want.items()):
                return msg
        return None


# ---------------------------------------------------------------------------
# formatting

def fmt_time(s):
    if s is None:
        return "-"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return "%.3g %s" % (s / f, unit)
    return "%.3g ns" % (s / 1e-9)


def fmt_ratio(a, b):
    if a is None or b is None or b == 0:
        return "-"
    return "%.2f" % (a / b)


def fmt_ns(s, n):
    return "-" if s is None else "%.1f" % (s / n * 1e9)


class Out:
    """Prints plain tables and collects the same as markdown."""

    def __init__(self):
        self.md = []

    def title(self, text):
        print("\n== %s" % text)
        self.md += ["", "#### %s" % text]

    def table(self, head, rows, note=None):
        w = [len(h) for h in head]
        for r in rows:
            for i, c in enumerate(r):
                w[i] = max(w[i], len(str(c)))
        line = lambda r: "  ".join(str(c).rjust(w[i]) if i else str(c).ljust(w[i])
                                   for i, c in enumerate(r))
        print(line(head))
        for r in rows:
            print(line(r))
        self.md.append("")
        self.md.append("| " + " | ".join(head) + " |")
        self.md.append("|" + "|".join("---" if i == 0 else "---:" for i in range(len(head))) + "|")
        for r in rows:
            self.md.append("| " + " | ".join(str(c) for c in r) + " |")
        if note:
            print(note)
            self.md.append("\n" + note)


# ---------------------------------------------------------------------------
# sections

def window_section(R, out):
    mixes = ["random", "walk", "flat", "ties", "steps"]
    rows = []
    for m in mixes:
        r = []
        for fam in ("window_b3", "window5"):
            f = R.find(fam, mix=m)
            r.append("%.1f" % (f[0][1]["s_per_window"] * 1e9) if f else "-")
        rows.append([m] + r)
    if any(x != "-" for r in rows for x in r[1:]):
        out.title("Window solver (ns per window, 4096 windows per iteration)")
        out.table(["mix", "l1s_window_b3", "l1s_window5"], rows)


def fresh_window_section(R, out):
    """The batched solver per SIMD path on 2^20 fresh windows (CPU time: the
    work itself, whatever else shares the machine)."""
    mixes = ["random", "walk", "flat", "ties", "steps"]
    paths = ["scalar", "portable", "avx2", "avx512"]
    have = [p for p in paths if R.find("window_b3_fresh", path=p)]
    rows = []
    for m in mixes:
        base = R.cpu_seconds("window_b3_fresh", path="scalar", mix=m)
        r = [m]
        for p in have:
            c = R.cpu_seconds("window_b3_fresh", path=p, mix=m)
            r.append("-" if c is None else "%.1f" % (c / 2 ** 20 * 1e9))
        for p in have[1:]:
            c = R.cpu_seconds("window_b3_fresh", path=p, mix=m)
            r.append(fmt_ratio(base, c))
        rows.append(r)
    if have:
        out.title("Batched window solver, 2^20 fresh windows (CPU ns per window; "
                  "speed-up over the scalar path)")
        out.table(["mix"] + have + ["x " + p for p in have[1:]], rows)


def scaling_section(R, out, checks):
    """Two-thread speed-up of every (d, K, open/closed, engine)."""
    rows = []
    for fam, ds, opens in (("scaling", (1, 2, 3, 4), ("open", "closed")),
                           ("scaling_outline", (2,), ("closed",))):
        for d in ds:
            for oc in opens:
                for K in (1, 2, 3, 4):
                    r = ["%s d=%d %s K=%d" % ("outline 1.2e6" if fam.endswith("outline")
                                             else "walk 2e5", d, oc, K)]
                    for e in ("batch", "pipeline"):
                        s1 = R.seconds(fam + "/" + oc, d=d, K=K, engine=e, threads=1)
                        s2 = R.seconds(fam + "/" + oc, d=d, K=K, engine=e, threads=2)
                        sp = s1 / s2 if s1 and s2 else None
                        r += [fmt_time(s1) if s1 else "-", fmt_time(s2) if s2 else "-",
                              "-" if sp is None else "%.2f" % sp]
                        checks.append((None if sp is None else sp >= 1.8,
                                       "scaling: %s, %s 2-thread speed-up: %s (>= 1.8)"
                                       % (r[0], e, "-" if sp is None else "%.2f" % sp)))
                    rows.append(r)
    if any(x != "-" for r in rows for x in r[1:]):
        out.title("Two-thread scaling (parametric fits, chordal)")
        out.table(["case", "batch t1", "batch t2", "speed-up", "pipeline t1", "pipeline t2",
                   "speed-up"], rows)


SERIES = [("serial", 1), ("auto", 1), ("auto", 2)]


def functional_section(R, out):
    ns = sorted({int(kv["n"]) for kv, _ in R.find("fit_functional", K=1)})
    if not ns:
        return
    out.title("Functional fit, one column, K = 1 (ns per point; ratio = time / GSL akima init)")
    rows = []
    for n in ns:
        ak = R.seconds("gsl_init/akima", n=n)
        r = ["%g" % n]
        for e, t in SERIES:
            s = R.seconds("fit_functional", K=1, engine=e, threads=t, n=n)
            r += [fmt_ns(s, n), fmt_ratio(s, ak)]
        for g in ("akima", "steffen", "cspline"):
            r.append(fmt_ns(R.seconds("gsl_init/" + g, n=n), n))
        rows.append(r)
    head = ["n"]
    for e, t in SERIES:
        head += ["%s t%d" % (e, t), "x akima"]
    head += ["akima", "steffen", "cspline"]
    out.table(head, rows)
    rows = []
    for e in ("batch", "pipeline"):
        for t in (1, 2):
            s = R.seconds("fit_functional", K=1, engine=e, threads=t, n=1000000)
            err = R.error_of("fit_functional", K=1, engine=e, threads=t)
            ak = R.seconds("gsl_init/akima", n=1000000)
            rows.append(["%s t%d" % (e, t), fmt_time(s), fmt_ns(s, 1e6) if s else "-",
                         fmt_ratio(s, ak), ("ERROR: " + err) if err else ""])
    if any(r[1] != "-" or r[4] for r in rows):
        if any(r[4] for r in rows):
            out.table(["engine, n = 1e6", "time", "ns/point", "x akima", "error"], rows)
        else:
            out.table(["engine, n = 1e6", "time", "ns/point", "x akima"], [r[:4] for r in rows])
    bo = []
    for e, t in SERIES:
        for key, v in R.bigo.items():
            kv = dict(key[1])
            if key[0] == "fit_functional" and kv.get("engine") == e and kv.get("threads") == str(t):
                bo.append("%s t%d: %.3g N ns (RMS %.1f %%)" % (e, t, v.get("coef", 0) or 0,
                                                              100 * (v.get("rms") or 0)))
    if bo:
        print("Google Benchmark O(N) fits: " + "; ".join(bo))
        out.md.append("\nGoogle Benchmark's O(N) fits: " + "; ".join(bo) + ".")


def curve_section(R, out):
    recs = R.find("fit_curve/open") + R.find("fit_curve/closed")
    if not recs and not R.errors:
        return
    out.title("Parametric fit, d = 3, chordal (ms per fit; speed-up = t1 / t2; "
              "ratio = time / three GSL akima inits)")
    ak3 = R.seconds("gsl_init3/akima/chordal", d=3, n=1000000)
    rows = []
    for closed in ("open", "closed"):
        fam = "fit_curve/" + closed
        for K in range(1, 5):
            ns = sorted({int(kv["n"]) for kv, _ in R.find(fam, K=K)})
            for n in ns:
                s = {}
                for e in ("serial", "auto", "batch", "pipeline"):
                    for t in (1, 2):
                        s[(e, t)] = R.seconds(fam, K=K, engine=e, threads=t, n=n)
                base = ak3 if n == 1000000 else None
                r = ["%s K=%d n=%g" % (closed, K, n), fmt_time(s[("serial", 1)])]
                for e in ("batch", "pipeline"):
                    r += [fmt_time(s[(e, 1)]), fmt_time(s[(e, 2)]),
                          fmt_ratio(s[(e, 1)], s[(e, 2)])]
                best1 = min([v for (e, t), v in s.items() if t == 1 and v] or [None]) \
                    if any(v for (e, t), v in s.items() if t == 1) else None
                r.append(fmt_ratio(best1, base))
                rows.append(r)
    out.table(["case", "serial", "batch t1", "batch t2", "speed-up", "pipeline t1",
               "pipeline t2", "speed-up", "fastest t1 / 3 akima"], rows,
              note="three GSL akima inits, n = 1e6: %s" % fmt_time(ak3))
    errs = [e for e in R.errors if e[0].startswith("fit_curve") or e[0].startswith("tune")
            or e[0].startswith("fit_functional")]
    if errs:
        msgs = {}
        for fam, kvt, msg in errs:
            msgs.setdefault(msg, []).append(fam + "/" + "/".join("%s:%s" % kv for kv in kvt))
        for msg, names in msgs.items():
            print("  %d benchmarks reported an error: %s (e.g. %s)" % (len(names), msg, names[0]))


def eval_section(R, out):
    if not any(f.startswith("eval/") for f, _, _ in R.rows):
        return
    out.title("Evaluation (million points per second; knots 1e5, 1e6 parameters per call)")
    rows = []
    for order in ("sorted", "random"):
        gsl = {g: R.find("gsl_eval/%s/%s" % (g, order)) for g in ("akima", "steffen", "cspline")}
        gsl = {g: (v[0][1]["items_per_second"] if v else None) for g, v in gsl.items()}
        for fam, K, nd in (("eval/functional", 1, 0), ("eval/functional", 2, 0),
                           ("eval/curve_d3", 2, 0), ("eval/curve_d3", 2, 1)):
            f = R.find("%s/%s" % (fam, order), K=K, nderiv=nd)
            if not f:
                continue
            ips = f[0][1]["items_per_second"]
            r = ["%s %s K=%d nderiv=%d" % (fam.split("/")[1], order, K, nd), "%.1f" % (ips / 1e6)]
            for g in ("akima", "steffen", "cspline"):
                r.append(fmt_ratio(ips, gsl[g]) if fam == "eval/functional" else "")
            rows.append(r)
        rows.append(["GSL %s (Mpts/s)" % order, ""] +
                    ["%.1f" % (gsl[g] / 1e6) if gsl[g] else "-" for g in ("akima", "steffen", "cspline")])
    out.table(["case", "Mpts/s", "x akima", "x steffen", "x cspline"], rows,
              note="ratios are rates (above 1: faster than GSL's gsl_interp_eval)")


def object_section(R, out):
    """The spline object at n = 1e6, d = 3, K = 2 (bench_eval.c)."""
    rows = []
    for fam, what in (("curve_build/fit", "l1s_fit_curve (the fit alone)"),
                      ("curve_build/from_derivs", "l1s_curve_from_derivs (build from the fit)"),
                      ("curve_build/curve_fit", "l1s_curve_fit (fit + build)"),
                      ("curve_object/sample", "l1s_curve_sample by arc length, 1e6, table included")):
        recs = R.find(fam, n=1000000, d=3, K=2)
        if len(recs) == 1:
            rows.append([what, fmt_time(recs[0][1]["seconds"])])
    if rows:
        out.title("Spline object, n = 1e6, d = 3, K = 2 (default threads)")
        out.table(["call", "time"], rows)


def tune_section(R, out):
    ch = R.find("tune_chunk")
    th = R.find("tune_threads")
    if not ch and not th:
        return
    out.title("Tuning sweeps: d = 3, K = 2, open, n = 1e6 (ms per fit)")
    if ch:
        chunks = sorted({int(kv["chunk"]) for kv, _ in ch})
        threads = sorted({kv["threads"] for kv, _ in ch})
        rows = []
        for c in chunks:
            r = [str(c)]
            for e in ("batch", "pipeline"):
                r.append(fmt_time(R.seconds("tune_chunk", engine=e, chunk=c)))
            rows.append(r)
        out.table(["chunk (threads %s)" % ",".join(threads), "batch", "pipeline"], rows)
    if th:
        ts = sorted({int(kv["threads"]) for kv, _ in th})
        rows = []
        for t in ts:
            r = [str(t)]
            for e in ("batch", "pipeline"):
                s = R.seconds("tune_threads", engine=e, threads=t)
                s1 = R.seconds("tune_threads", engine=e, threads=1)
                r += [fmt_time(s), fmt_ratio(s1, s)]
            rows.append(r)
        out.table(["threads", "batch", "speed-up", "pipeline", "speed-up"], rows)


def mem_section(mem, out):
    if not mem:
        return
    out.title("Peak memory (getrusage ru_maxrss in a process of its own)")
    rows = []
    for m in mem:
        rows.append(["%s %s n=%d d=%d K=%d t=%d" % (m["kind"], m["engine"], m["n"], m["d"], m["K"],
                                                   m["threads"]),
                     "%.1f" % (m["io_bytes"] / 2**20),
                     "%.1f" % ((m["maxrss_peak_kb"] - m["maxrss_start_kb"]) / 1024),
                     "%.3f" % m["ratio"], m["status_message"]])
    out.table(["fit", "input+output MiB", "peak - start MiB", "ratio", "status"], rows)


# ---------------------------------------------------------------------------
# checks

def fit_models(ns, ts):
    """Least-squares t = c f(n) for Google Benchmark's models; returns
    (best name, {name: normalised rms})."""
    models = {"1": lambda n: 1.0, "lgN": lambda n: math.log2(n), "N": lambda n: n,
              "NlgN": lambda n: n * math.log2(n), "N^2": lambda n: n * n,
              "N^3": lambda n: n ** 3}
    mean = sum(ts) / len(ts)
    res = {}
    for name, f in models.items():
        fs = [f(n) for n in ns]
        c = sum(t * x for t, x in zip(ts, fs)) / sum(x * x for x in fs)
        res[name] = math.sqrt(sum((t - c * x) ** 2 for t, x in zip(ts, fs)) / len(ts)) / mean
    return min(res, key=res.get), res


class Checks:
    def __init__(self, partial):
        self.partial = partial
        self.passed = self.failed = self.skipped = 0
        self.lines = []

    def add(self, ok, text):
        if ok is None:
            tag = "SKIP" if self.partial else "FAIL"
            text += " (not measured)"
        else:
            tag = "PASS" if ok else "FAIL"
        if tag == "PASS":
            self.passed += 1
        elif tag == "FAIL":
            self.failed += 1
        else:
            self.skipped += 1
        self.lines.append("%s  %s" % (tag, text))
        print(self.lines[-1])


def run_checks(R, mem, checks, out, scaling=(), cli=(), orig_sample_us=ORIG_SAMPLE_US):
    print("\n== Checks")
    for ok, text in scaling:
        checks.add(ok, text)
    # Two cores: speed-up of each engine, n = 1e6, d = 3, K = 2 (open).
    for e in ("batch", "pipeline"):
        s1 = R.seconds("fit_curve/open", K=2, engine=e, threads=1, n=1000000)
        s2 = R.seconds("fit_curve/open", K=2, engine=e, threads=2, n=1000000)
        sp = s1 / s2 if s1 and s2 else None
        checks.add(None if sp is None else sp >= 1.8,
                   "two cores: %s 2-thread speed-up, n = 1e6, d = 3, K = 2: %s (>= 1.8)"
                   % (e, "-" if sp is None else "%.2f" % sp))
    # Large inputs, per series: per point at 1e7 within 1.15 x of 1e5; O(N).
    for e, t in SERIES:
        a = R.seconds("fit_functional", K=1, engine=e, threads=t, n=100000)
        b = R.seconds("fit_functional", K=1, engine=e, threads=t, n=10000000)
        q = (b / 1e7) / (a / 1e5) if a and b else None
        checks.add(None if q is None else q <= 1.15,
                   "large inputs: functional %s t%d, time per point n = 1e7 / n = 1e5: %s (<= 1.15)"
                   % (e, t, "-" if q is None else "%.3f" % q))
        recs = R.find("fit_functional", K=1, engine=e, threads=t)
        pts = sorted((int(kv["n"]), rec["seconds"]) for kv, rec in recs)
        if len(pts) >= 3:
            best, res = fit_models([p[0] for p in pts], [p[1] for p in pts])
            # O(N): the model Google Benchmark's oAuto would pick, and a fit
            # within 10 % RMS (a noisy series can win by default).
            checks.add(best == "N" and res["N"] <= 0.10,
                       "complexity: functional %s t%d over n = %g..%g: best fit %s, "
                       "RMS of O(N) %.1f %% (<= 10 %%; NlgN %.1f %%)"
                       % (e, t, pts[0][0], pts[-1][0], "O(%s)" % best, 100 * res["N"],
                          100 * res["NlgN"]))
        else:
            checks.add(None, "complexity: functional %s t%d is O(N)" % (e, t))
    # Targets.
    ak = R.seconds("gsl_init/akima", n=1000000)
    for t, lim in ((1, 1.5), (2, 0.8)):
        s = R.seconds("fit_functional", K=1, engine="auto", threads=t, n=1000000)
        q = s / ak if s and ak else None
        cpu = ""
        if t == 1:
            c = R.cpu_seconds("fit_functional", K=1, engine="auto", threads=t, n=1000000)
            ca = R.cpu_seconds("gsl_init/akima", n=1000000)
            cpu = " [CPU time: %s]" % fmt_ratio(c, ca)
        checks.add(None if q is None else q <= lim,
                   "target: functional fit n = 1e6, K = 1, %d thread%s: %s x GSL akima init (<= %g)%s"
                   % (t, "s" if t > 1 else "", "-" if q is None else "%.2f" % q, lim, cpu))
    ak3 = R.seconds("gsl_init3/akima/chordal", d=3, n=1000000)
    s = R.seconds("fit_curve/open", K=2, engine="auto", threads=1, n=1000000)
    q = s / ak3 if s and ak3 else None
    cq = fmt_ratio(R.cpu_seconds("fit_curve/open", K=2, engine="auto", threads=1, n=1000000),
                   R.cpu_seconds("gsl_init3/akima/chordal", d=3, n=1000000))
    checks.add(None if q is None else q <= 6.0,
               "target: parametric fit d = 3, K = 2, n = 1e6, 1 thread: %s x three GSL akima "
               "inits (<= 6) [CPU time: %s]" % ("-" if q is None else "%.2f" % q, cq))
    batch = [m for m in mem if m["engine"] == "batch"]
    if not batch:
        checks.add(None, "target: peak memory of a batch fit within 10 % of input + output")
    for m in batch:
        ok = m["status"] == 0 and m["ratio"] <= 1.10
        checks.add(ok, "target: peak memory, batch %s fit n = %d, d = %d, K = %d, %d threads: "
                       "%.3f x input + output (<= 1.10)%s"
                   % (m["kind"], m["n"], m["d"], m["K"], m["threads"], m["ratio"],
                      "" if m["status"] == 0 else " [" + m["status_message"] + "]"))
    # The spline object: building it from the fit's output against the fit.
    fit = R.seconds("curve_build/fit", n=1000000, d=3, K=2)
    build = R.seconds("curve_build/from_derivs", n=1000000, d=3, K=2)
    q = build / fit if fit and build else None
    checks.add(None if q is None else q <= 0.5,
               "target: curve build (l1s_curve_from_derivs) n = 1e6, d = 3, K = 2: %s x the fit "
               "(<= 0.5)" % ("-" if q is None else "%.2f" % q))
    # Sampling by arc length, 1e6 samples on 1e6 knots (length table
    # included), against the original algorithm's cost a sample.
    samp = R.seconds("curve_object/sample", n=1000000, d=3, K=2, samples=1000000)
    per = samp / 1e6 if samp else None
    sp = orig_sample_us * 1e-6 / per if per else None
    checks.add(None if sp is None else sp >= 20.0,
               "target: arc-length sampling, 1e6 samples on 1e6 knots: %s a sample, %s x faster "
               "than the original's %g us (>= 20)"
               % (fmt_time(per), "-" if sp is None else "%.1f" % sp, orig_sample_us))
    # The command-line program, whole process (bench/bench_cli.py).
    cl = [c for c in cli if c.get("kind") == "cli_fit"]
    if not cl:
        checks.add(None, "target: CLI fit --order 2, 1e6 x 3 npy, whole process, 2-thread "
                         "speed-up >= 1.6")
    for c in cl:
        checks.add(c["speedup"] >= 1.6,
                   "target: CLI fit --order 2, %g x %d npy, whole process: %s with 1 thread, %s "
                   "with 2, speed-up %.2f (>= 1.6)" % (c["n"], c["d"], fmt_time(c["t1"]),
                                                       fmt_time(c["t2"]), c["speedup"]))
    out.md.append("\n#### Checks\n")
    out.md.append("```")
    out.md.extend(checks.lines)
    out.md.append("```")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("json")
    ap.add_argument("--mem", help="JSON lines of l1s_bench --l1s_mem runs")
    ap.add_argument("--markdown", help="also write the tables as markdown here")
    ap.add_argument("--partial", action="store_true")
    ap.add_argument("--cli", help="JSON lines of bench/bench_cli.py")
    ap.add_argument("--orig-sample-us", type=float, default=ORIG_SAMPLE_US,
                    help="the original arc-length sampling's cost a sample (default %(default)g)")
    a = ap.parse_args()
    R = Results(a.json)
    mem = []
    if a.mem:
        with open(a.mem) as f:
            mem = [json.loads(l) for l in f if l.strip().startswith("{")]
    ctx = R.context
    print("l1s_bench on %s: %s CPUs at %s MHz, load average %s" % (
        ctx.get("host_name", "?"), ctx.get("num_cpus", "?"), ctx.get("mhz_per_cpu", "?"),
        " ".join("%.2f" % x for x in ctx.get("load_avg", []))))
    load = ctx.get("load_avg", [])
    ncpu = ctx.get("num_cpus", 0) or 1
    try:
        import os
        now = os.getloadavg()[0]
    except OSError:
        now = None
    if (load and load[0] > 0.5 * ncpu) or (now is not None and now > 0.5 * ncpu + 1):
        print("WARNING: the machine was shared (load average %s at the start, %s now, on %d "
              "CPUs): wall-time figures are inflated, the speed-ups most of all"
              % ("%.2f" % load[0] if load else "?", "%.2f" % now if now is not None else "?", ncpu))
    out = Out()
    window_section(R, out)
    fresh_window_section(R, out)
    functional_section(R, out)
    curve_section(R, out)
    scaling = []
    scaling_section(R, out, scaling)
    eval_section(R, out)
    object_section(R, out)
    tune_section(R, out)
    mem_section(mem, out)
    cli = []
    if a.cli:
        with open(a.cli) as f:
            cli = [json.loads(l) for l in f if l.strip().startswith("{")]
    checks = Checks(a.partial)
    run_checks(R, mem, checks, out, scaling, cli, a.orig_sample_us)
    print("\nbench: %d PASS, %d FAIL, %d SKIP" % (checks.passed, checks.failed, checks.skipped))
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("\n".join(out.md).lstrip() + "\n")
    return 3 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
