#!/usr/bin/env bash
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
# Runs the libFuzzer targets of test/fuzz (targets.def) for a bounded time each.
#   bash scripts/fuzz.sh [--seconds N] [--build DIR] [--jobs J] [--python PY] [TARGET ...]
# --seconds: time per target (default 60); --build: the clang build directory (default
# build/fuzz, configured and built when missing); --jobs: parallel libFuzzer jobs per target
# (default 1); --python: an interpreter with fisheyetri and atheris (pip install '.[fuzz]'; default
# build/venv/bin/python when it has atheris) for the py_* targets of test/fuzz/python/fuzz_*.py;
# TARGETs: names from test/fuzz/targets.def and py_* (default: all of them).
# New inputs go to DIR/fuzz-work/<target> (the committed seeds in test/fuzz/corpus/<target> are
# read, never written); crashes to DIR/fuzz-artifacts/. Prints one summary line per target
# (executions, cov, ft, new corpus files) and exits 1 when any target found something.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
build="build/fuzz"
jobs=1
python=""
targets=()
while [ $# -gt 0 ]; do
    case "$1" in
        --seconds) seconds="$2"; shift 2 ;;
        --seconds=*) seconds="${1#*=}"; shift ;;
        --build) build="$2"; shift 2 ;;
        --build=*) build="${1#*=}"; shift ;;
        --jobs) jobs="$2"; shift 2 ;;
        --jobs=*) jobs="${1#*=}"; shift ;;
        --python) python="$2"; shift 2 ;;
        --python=*) python="${1#*=}"; shift ;;
        -h|--help) sed -n 2,12p "$0"; exit 0 ;;
        -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
        *) targets+=("$1"); shift ;;
    esac
done
if [ -z "$python" ] && [ -x build/venv/bin/python ] && build/venv/bin/python -c 'import atheris' 2>/dev/null; then
    python=build/venv/bin/python
fi
if [ ${#targets[@]} -eq 0 ]; then
    mapfile -t targets < <(sed -n 's/^FISHEYETRI_FUZZ_TARGET(\([A-Za-z0-9_]*\),.*/\1/p' test/fuzz/targets.def)
    if [ -n "$python" ]; then
        for f in test/fuzz/python/fuzz_*.py; do b=$(basename "$f" .py); targets+=("py_${b#fuzz_}"); done
    fi
fi
# FISHEYETRI_FUZZ_SKIP: targets left out of the default list (known findings awaiting a fix).
if [ -n "${FISHEYETRI_FUZZ_SKIP:-}" ]; then
    kept=()
    for t in "${targets[@]}"; do [[ " $FISHEYETRI_FUZZ_SKIP " == *" $t "* ]] || kept+=("$t"); done
    targets=("${kept[@]}")
fi
native=()
for t in "${targets[@]}"; do [[ "$t" == py_* ]] || native+=("$t"); done
if [ ${#native[@]} -gt 0 ] && [ ! -f "$build/build.ninja" ]; then
    CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
        -DFISHEYETRI_FUZZ=ON -DFISHEYETRI_BUILD_TESTS=OFF -DFISHEYETRI_BUILD_SAMPLES=OFF -DFISHEYETRI_BUILD_BENCH=OFF
fi
[ ${#native[@]} -eq 0 ] || cmake --build "$build" -j "${FISHEYETRI_JOBS:-2}" --target $(printf 'fuzz_%s ' "${native[@]}")

found=0
mkdir -p "$build/fuzz-artifacts"
printf '%-16s %10s %8s %8s %10s %s\n' target executions cov ft new_inputs result
for t in "${targets[@]}"; do
    work="$build/fuzz-work/$t"
    log="$build/fuzz-work/$t.log"
    mkdir -p "$work"
    before=$(find "$work" -type f | wc -l)
    rc=0
    # -timeout: one input taking over 10 s is a finding (a hang); -rss_limit_mb: a memory blow-up.
    if [[ "$t" == py_* ]]; then
        [ -n "$python" ] || { echo "fuzz.sh: $t needs --python (an interpreter with atheris)" >&2; exit 2; }
        cmd=("$python" "test/fuzz/python/fuzz_${t#py_}.py")
    else
        cmd=(env ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" "$build/test/fuzz/fuzz_$t")
    fi
    # A fixed seed (FISHEYETRI_FUZZ_SEED, default 1): a bounded CI run explores the same way each time.
    # -jobs/-workers only for J > 1: in that mode libFuzzer re-executes argv[0], which for the
    # atheris targets is a script, not a program.
    parallel=()
    [ "$jobs" -gt 1 ] && parallel=(-jobs="$jobs" -workers="$jobs")
    # FISHEYETRI_FUZZ_RUNS=N: stop after N inputs (with the fixed seed the run is then the same on
    # every machine; --seconds stays the cap).
    [ -n "${FISHEYETRI_FUZZ_RUNS:-}" ] && parallel+=(-runs="$FISHEYETRI_FUZZ_RUNS")
    "${cmd[@]}" "$work" "test/fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 -seed="${FISHEYETRI_FUZZ_SEED:-1}" \
        -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
        "${parallel[@]}" >"$log" 2>&1 || rc=$?
    [ "$jobs" -gt 1 ] && cat fuzz-*.log >>"$log" 2>/dev/null && rm -f fuzz-*.log
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s += $2} END {print s + 0}')
    last=$(grep -E '^#[0-9]+' "$log" | tail -1)
    cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
    ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
    after=$(find "$work" -type f | wc -l)
    result=ok
    if [ $rc -ne 0 ]; then
        result="FOUND (exit $rc): see $log and $build/fuzz-artifacts/$t-*"
        found=1
    fi
    printf '%-16s %10s %8s %8s %10s %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$((after - before))" "$result"
done
exit $found
