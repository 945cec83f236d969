#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The habits, checked: clang-format on every C/C++ file, cppcheck on every
# source and test at zero findings, and clang-tidy (the repository's
# .clang-tidy) at zero findings on the library (src/*.c, src/global/) and
# the command-line programs (src/cli/*.c, src/cli/*.cc, src/mpi/). A false
# positive is silenced on its line, NOLINT(check) with the reason.
# clang-tidy runs one file per process: with several files in one process,
# clang 14's va_list checker reports every vsnprintf after the first file.
# The optional components (src/mpi/: MPI found, L1S_MPI=ON; src/global/:
# GLPK found) are checked when the build dir has them.
# Usage: scripts/lint.sh [build-dir-with-compile_commands.json]
# Non-zero exit on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-lint}
jobs=$(nproc 2>/dev/null || echo 2)
fail=0

mapfile -t files < <(git ls-files '*.c' '*.h' '*.cc' '*.cpp')

echo "=== lint: clang-format (${#files[@]} files)"
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/l1s-format.$$; then
  grep -E "^[^ ].*: (warning|error):" /tmp/l1s-format.$$ | cut -d: -f1 | sort | uniq -c
  echo "lint: clang-format: run 'clang-format -i' on the files above"
  fail=1
fi
rm -f /tmp/l1s-format.$$

echo "=== lint: cppcheck"
if ! cppcheck --enable=warning,performance,portability --std=c11 --inline-suppr \
    --error-exitcode=1 -q -j "$jobs" -I include -I src \
    --suppress=missingIncludeSystem src tests bench python 2>&1; then
  echo "lint: cppcheck found the problems above"
  fail=1
fi

echo "=== lint: clang-tidy"
if [ ! -f "$build/compile_commands.json" ]; then
  cmake -S . -B "$build" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DL1S_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" -j "$jobs" >/dev/null
fi
# One compile command per file (the first: a file of two programs, such as
# src/cli/opts.c, would otherwise be analysed twice in one process).
db=$(mktemp -d)
trap 'rm -rf "$db"' EXIT
python3 - "$build/compile_commands.json" "$db/compile_commands.json" <<'EOF'
import json, sys
seen, out = set(), []
for e in json.load(open(sys.argv[1])):
    if e["file"] not in seen:
        seen.add(e["file"])
        out.append(e)
json.dump(out, open(sys.argv[2], "w"), indent=1)
EOF
mapfile -t csrc < <(git ls-files 'src/*.c' 'src/*.cc') # a pathspec's * spans directories
tidy=()
for f in "${csrc[@]}"; do
  if grep -q "\"file\": \".*/$f\"" "$db/compile_commands.json"; then
    tidy+=("$f")
  elif [[ $f == src/mpi/* || $f == src/global/* ]]; then
    echo "    not built here (optional component), not checked: $f"
  else
    echo "lint: clang-tidy: $f is not in $build/compile_commands.json"
    fail=1
  fi
done
echo "    (${#tidy[@]} files)"
out=$(printf '%s\n' "${tidy[@]}" | xargs -P "$jobs" -n 1 clang-tidy -p "$db" --quiet 2>/dev/null \
  | grep -E "(warning|error):" || true)
if [ -n "$out" ]; then
  echo "$out"
  echo "lint: clang-tidy found the problems above"
  fail=1
fi

if [ "$fail" -ne 0 ]; then
  echo "lint: FAILED"
  exit 1
fi
echo "lint: clean"
