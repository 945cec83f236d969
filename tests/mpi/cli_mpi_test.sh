#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# l1spline-mpi fit against l1spline fit on the same files: the outputs must
# be the same bytes (open and closed curves, functional data, K = 1..4,
# d = 1..4, .npy float64 / float32 big-endian and raw input, .npy and raw
# output, duplicates dropped across rank boundaries, more ranks than
# points), and bad input must give exit status 2, exactly one line on
# standard error (the single-process program's line), and no output file.
# Usage: cli_mpi_test.sh SCRATCH_DIR; needs L1S_CLI, L1S_MPI_CLI and
# L1S_MPIEXEC in the environment (tests/mpi/CMakeLists.txt sets them).
set -u
dir=$1
rm -rf "$dir" && mkdir -p "$dir" || exit 1
cd "$dir" || exit 1
py=/usr/bin/python3
fails=0
fail() {
  echo "FAIL: $*" >&2
  fails=$((fails + 1))
}
mpi() { # np args...
  np=$1
  shift
  OMP_WAIT_POLICY=passive timeout 300 "$L1S_MPIEXEC" -q --oversubscribe -np "$np" \
    "$L1S_MPI_CLI" "$@"
}

# Deterministic inputs, written by NumPy (independent of both programs).
"$py" - <<'EOF' || exit 1
import numpy as np
rng = np.random.default_rng(15)
def walk(n, d):
    return np.cumsum(rng.uniform(-0.5, 0.5, (n, d)), axis=0)
np.save("open3.npy", walk(3001, 3))
t = np.sort(rng.uniform(0, 2 * np.pi, 400))
circle = np.c_[np.cos(t), np.sin(t), 0.1 * np.sin(3 * t), np.cos(2 * t)]
np.save("closed4.npy", np.vstack([circle, circle[:1]]))   # with the closing repeat
np.save("closed2.npy", walk(257, 2))                     # closes with a chord
x = np.cumsum(rng.uniform(0.5, 1.5, 999))
np.save("func.npy", np.c_[x, walk(999, 2)])
y = walk(301, 1); y[-1] = y[0]
np.save("period.npy", np.c_[np.cumsum(rng.uniform(0.5, 1.5, 301)), y])
walk(1000, 2).astype("<f8").tofile("curve2.raw")
np.save("big32.npy", walk(500, 1).astype(">f4"))
p = walk(600, 2); p[300] = p[299]; p[301] = p[299]; p[150] = p[149]
np.save("dups.npy", p)
np.save("tiny.npy", walk(5, 2))
bad = walk(100, 3); bad[67, 1] = np.nan
np.save("nan.npy", bad)
dup = walk(100, 2); dup[50] = dup[49]
np.save("dup.npy", dup)
# A duplicate before a NaN (at a rank boundary for 3 ranks: 34 rows each
# first), and one after it: the first error in input order is the line.
dn = walk(100, 2); dn[34] = dn[33]; dn[60, 1] = np.nan
np.save("dup_nan.npy", dn)
nd = walk(100, 2); nd[40, 0] = np.inf; nd[61] = nd[60]
np.save("nan_dup.npy", nd)
with open("pts.csv", "w") as f:
    f.write("1,2\n3,4\n5,7\n")
# Malformed .npy files: both programs parse the header with one parser.
np.save("int.npy", np.arange(12).reshape(6, 2))                # dtype '<i8'
np.save("fortran.npy", np.asfortranarray(walk(6, 2)))          # Fortran order
np.save("cube.npy", walk(8, 2).reshape(2, 4, 2))               # 3-D
raw = open("open3.npy", "rb").read()
open("short.npy", "wb").write(raw[:-8])                        # the body too short
open("cut.npy", "wb").write(raw[:40])                          # the header cut
open("magic.npy", "wb").write(b"\x93NUMPX" + raw[6:])          # bad magic
EOF

# same NAME NP OPTIONS... : both programs on the same input, same bytes.
same() {
  name=$1
  np=$2
  shift 2
  "$L1S_CLI" fit -q "$@" -o "ref-$name" 2>"ref-$name.err" || fail "$name: l1spline fit failed"
  mpi "$np" fit -q "$@" -o "mpi-$name" 2>"mpi-$name.err" || fail "$name: l1spline-mpi on $np ranks failed: $(cat "mpi-$name.err")"
  cmp -s "ref-$name" "mpi-$name" || fail "$name: $np ranks: the files differ"
}

same open-k2.npy 1 --order 2 open3.npy
same open-k2-p2.npy 2 --order 2 open3.npy
same open-k2-p3.npy 3 --order 2 --threads 2 open3.npy
same open-k1-axes.npy 4 --order 1 --frame axes --engine pipeline open3.npy
same open-k4.npy 7 --order 4 --engine serial open3.npy
same closed4-k3.npy 3 --closed --order 3 closed4.npy
same closed2-k2.npy 4 --closed --order 2 closed2.npy
same func-k4.npy 4 --functional --order 4 func.npy
same period-k2.npy 2 --functional --closed --order 2 period.npy
same raw-k1.raw 2 --dim 2 --order 1 curve2.raw
same big32-k2.npy 3 --order 2 big32.npy
same tiny-k2.npy 7 --order 2 tiny.npy
same dups-k2.npy 3 --order 2 --drop-duplicates dups.npy

# Duplicates dropped across the boundary of 3 ranks: the same count said.
"$L1S_CLI" fit --drop-duplicates dups.npy -o ref-dups.npy 2>ref-dups.err
mpi 3 fit --drop-duplicates dups.npy -o mpi-dups.npy 2>mpi-dups.err
cmp -s ref-dups.err mpi-dups.err || fail "drop-duplicates: '$(cat mpi-dups.err)' against '$(cat ref-dups.err)'"

# bad NP STATUS INPUT OPTIONS...: status, one line, no output left.
bad() {
  np=$1
  want=$2
  shift 2
  mpi "$np" fit "$@" -o out-bad.npy 2>bad.err
  rc=$?
  [ "$rc" -eq "$want" ] || fail "$*: status $rc, expected $want ($(cat bad.err))"
  lines=$(wc -l <bad.err)
  [ "$lines" -eq 1 ] || fail "$*: $lines lines on stderr: $(cat bad.err)"
  ls -a | grep -q 'out-bad' && fail "$*: an output file was left behind"
  rm -f out-bad.npy .out-bad.npy.tmp.*
}
# The same line as l1spline's for the same bad input.
bad_as_cli() {
  np=$1
  shift
  "$L1S_CLI" fit "$@" -o out-ref.npy 2>ref-bad.err
  bad "$np" 2 "$@"
  cmp -s ref-bad.err bad.err || fail "$*: '$(cat bad.err)' against '$(cat ref-bad.err)'"
}
bad_as_cli 3 nan.npy
bad_as_cli 2 dup.npy
bad_as_cli 3 dup_nan.npy
bad_as_cli 2 dup_nan.npy
bad_as_cli 3 nan_dup.npy
bad_as_cli 4 --functional --closed func.npy
bad_as_cli 2 missing.npy
for f in int fortran cube short cut; do
  bad_as_cli 2 "$f.npy"
done
bad_as_cli 2 --input-format npy magic.npy
bad 2 2 pts.csv
bad 2 2 --method global open3.npy
bad 2 2 --order 0 open3.npy
bad 3 2 --dim 2 open3.npy

if [ "$fails" -ne 0 ]; then
  echo "cli_mpi_test: $fails failure(s)" >&2
  exit 1
fi
echo "cli_mpi_test: all passed"
