#!/bin/sh
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
# Run several builds of fisheyetri_bench_sdp one after the other in one invocation, on the same
# generated problems (the generator is seeded), so that before/after figures come from one run on
# the same machine state. Each build times Clarabel itself, so every speedup is measured against
# Clarabel in the same run.
#
# Usage: bench/sdp/compare_builds.sh LABEL=PATH [LABEL=PATH ...] -- [fisheyetri_bench_sdp args]
# Example (before = the solver at the commit that added the conditioned rows, built elsewhere):
#   bench/sdp/compare_builds.sh before=build-base/build/bench/sdp/fisheyetri_bench_sdp \
#       after=build/bench/sdp/fisheyetri_bench_sdp native=build-native/bench/sdp/fisheyetri_bench_sdp \
#       -- --problems 5 --repeats 3 --python /work/main/build/venv/bin/python
set -eu
builds=""
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    builds="$builds $1"
    shift
done
[ $# -gt 0 ] && shift
echo "date: $(date -u '+%Y-%m-%d %H:%M:%S UTC'); load: $(cut -d' ' -f1-3 /proc/loadavg)"
for b in $builds; do
    label=${b%%=*}
    path=${b#*=}
    echo "=== $label: $path $*"
    "$path" "$@" | grep -v '^problem files:'
done
echo "end: $(date -u '+%H:%M:%S UTC'); load: $(cut -d' ' -f1-3 /proc/loadavg)"
