#!/usr/bin/env bash
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
# Long run of the certificate soundness check against the independent reference
# (Soundness.NoCertifiedPointIsBeatenByTheIndependentReference, test/test_soundness.cpp) over the
# scenes [FIRST, FIRST + SCENES) of the stratified sequence, and a dated record of the result.
#   bash scripts/soundness_run.sh [--first F] [--scenes N] [--jobs J] [--build DIR] [--record FILE]
# Defaults: F = 0, N = 100000, J = 1 (ranges run side by side, each under nice), DIR = build,
# FILE = doc/soundness_record.md (one row appended: date, commit, scene range, counts per stratum
# and in all, wall and CPU time). Logs go to DIR/soundness/. Exits 1 when any false certificate
# or bound above the reference was found (the failing scenes are named in the logs).
set -euo pipefail
cd "$(dirname "$0")/.."
first=0
scenes=100000
jobs=1
build="build"
record="doc/soundness_record.md"
while [ $# -gt 0 ]; do
    case "$1" in
        --first) first="$2"; shift 2 ;;
        --scenes) scenes="$2"; shift 2 ;;
        --jobs) jobs="$2"; shift 2 ;;
        --build) build="$2"; shift 2 ;;
        --record) record="$2"; shift 2 ;;
        -h|--help) sed -n 2,10p "$0"; exit 0 ;;
        *) echo "unknown argument: $1" >&2; exit 2 ;;
    esac
done
binary="$build/test/fisheyetri_test"
[ -x "$binary" ] || { echo "no $binary: build the tests first (cmake --build $build)" >&2; exit 2; }
commit="$(git rev-parse --short HEAD)"
git diff --quiet HEAD -- modules test || commit="$commit+local changes"
logs="$build/soundness"
mkdir -p "$logs"
started="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
t0="$(date +%s)"
per=$(( (scenes + jobs - 1) / jobs ))
pids=()
for ((j = 0; j < jobs; ++j)); do
    a=$(( first + j * per ))
    count=$(( per < first + scenes - a ? per : first + scenes - a ))
    [ "$count" -gt 0 ] || break
    FISHEYETRI_SOUNDNESS_FIRST="$a" FISHEYETRI_SOUNDNESS_SCENES="$count" \
        /usr/bin/time -f "cpu %U %S" -o "$logs/job$j.time" \
        nice "$binary" --gtest_filter=Soundness.NoCertifiedPointIsBeatenByTheIndependentReference \
        > "$logs/job$j.log" 2>&1 &
    pids+=("$!")
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
wall=$(( $(date +%s) - t0 ))
cpu="$(cat "$logs"/job*.time | awk '/^cpu/ { s += $2 + $3 } END { printf "%.0f", s }')"
# Sum the per-stratum record lines of every job.
summary="$(cat "$logs"/job*.log | awk '/^\[ soundness-record \]/ {
        k = $4; n[k] += $5; c[k] += $6; f[k] += $7; b[k] += $8; o[k] += $9; l[k] += $10
        if ($11 + 0 > w[k]) w[k] = $11 + 0
        if (!(k in seen)) { seen[k] = 1; order[++m] = k } }
    END { for (i = 1; i <= m; ++i) { k = order[i]; gsub("_+", " ", k)
        printf "%s: %d scenes, %d certified, %d false, %d bounds above, reference at the optimum on %d, below the point on %d; ",
            k, n[order[i]], c[order[i]], f[order[i]], b[order[i]], o[order[i]], l[order[i]] } }')"
last=$(( first + scenes - 1 ))
if [ ! -f "$record" ]; then
    cat > "$record" <<'HEAD'
# Soundness record

Runs of `scripts/soundness_run.sh`: Soundness.NoCertifiedPointIsBeatenByTheIndependentReference
(test/test_soundness.cpp) over a range of the stratified scene sequence (test/soundness_scenes.hpp;
of every 8 scenes 2 base, 3 far and low parallax, 2 with outlier views, 1 with many views), METHOD_AUTO
at the default settings against the independent reference (test/independent_reference.hpp). "false"
counts certified points the reference beats by more than 2e-5 f + 1e-13 (or infeasible ones),
"bounds above" finite lower bounds above the reference's minimum. See doc/proofs.md.

| date (UTC) | commit | scenes | result | wall / CPU (s) | jobs |
|---|---|---|---|---|---|
HEAD
fi
verdict="PASS"
[ "$status" -eq 0 ] || verdict="FAIL"
echo "| $started | $commit | $first..$last | $verdict. ${summary%; } | $wall / $cpu | $jobs |" >> "$record"
tail -n 1 "$record"
exit "$status"
