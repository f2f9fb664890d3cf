#!/usr/bin/env bash
# The METHOD_SDP similarity property (Properties.SimilarityKeepsTheExactFlagOfTheSdpStep) over a
# long range of instances, in ranges run by a few parallel jobs; prints one line per range and a
# total (instances, exact flags changed, the failing instances) for doc/soundness_record.md.
#   scripts/sdp_similarity_run.sh [--first 0] [--instances 100000] [--range 2500] [--jobs 2] [--test build/test/fisheyetri_test]
set -euo pipefail
first=0 instances=100000 range=2500 jobs=2 test=build/test/fisheyetri_test
while [ $# -gt 0 ]; do
    case "$1" in
        --first) first=$2; shift 2 ;;
        --instances) instances=$2; shift 2 ;;
        --range) range=$2; shift 2 ;;
        --jobs) jobs=$2; shift 2 ;;
        --test) test=$2; shift 2 ;;
        *) echo "unknown option $1" >&2; exit 2 ;;
    esac
done
[ -x "$test" ] || { echo "no test binary at $test" >&2; exit 2; }
out=$(mktemp -d)
start=$(date +%s)
run_range() {
    local f=$1 count=$2
    FISHEYETRI_PROPERTY_FIRST=$f FISHEYETRI_PROPERTY_INSTANCES=$count nice "$test" \
        --gtest_filter='Properties.SimilarityKeepsTheExactFlagOfTheSdpStep' > "$out/$f.log" 2>&1 || true
    local summary flips
    summary=$(grep 'SDP similarity invariance' "$out/$f.log" | sed 's/.*invariance: //')
    flips=$(grep -o 'instance [0-9]* scale [^:]*sparse [a-z]*' "$out/$f.log" | awk '{print $2}' | sort -un | tr '\n' ' ')
    echo "range $f..$((f + count - 1)): $summary; failing instances: ${flips:-none}"
}
export -f run_range
export out test
seq "$first" "$range" "$((first + instances - 1))" |
    xargs -P "$jobs" -I{} bash -c "run_range {} \$(( $range < $first + $instances - {} ? $range : $first + $instances - {} ))" |
    sort -t' ' -k2 -n | tee "$out/summary.txt"
elapsed=$(( $(date +%s) - start ))
changed=$(grep -o '[0-9]* exact flags changed' "$out/summary.txt" | awk '{s += $1} END {print s + 0}')
echo "total: $first..$((first + instances - 1)), $changed exact flags changed, ${elapsed} s elapsed, commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
rm -rf "$out"
