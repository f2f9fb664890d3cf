#!/usr/bin/env bash
# One entry point for a fresh Debian 12 clone (run as root, or with sudo available):
#   bash scripts/quickstart.sh main   installs what is missing, builds, runs the main job
#   bash scripts/quickstart.sh test   installs what is missing, builds, runs every test
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-main}"
build_dir="${FISHEYETRI_BUILD_DIR:-build}"
jobs="${FISHEYETRI_JOBS:-2}"

apt_packages=(build-essential cmake ninja-build pkg-config
              libopencv-dev libopencv-contrib-dev libeigen3-dev libnlopt-cxx-dev libyaml-cpp-dev nlohmann-json3-dev
              pybind11-dev libgtest-dev python3 python3-venv python3-dev)

install_system_packages() {
    local missing=()
    for p in "${apt_packages[@]}"; do
        dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
    done
    if [ ${#missing[@]} -gt 0 ]; then
        echo "quickstart: installing ${missing[*]}"
        local sudo=""
        [ "$(id -u)" -ne 0 ] && sudo="sudo"
        $sudo apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
    fi
}

build() {
    cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
    cmake --build "$build_dir" -j "$jobs"
}

install_system_packages
build
case "$mode" in
    main)
        "$build_dir/samples/paper_tables" --csv="$build_dir/paper_tables.csv" --json="$build_dir/paper_tables.json"
        ;;
    test)
        ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
        # Python: the package built by pip from this tree (scikit-build-core), in a venv.
        venv="$build_dir/venv"
        [ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv "$venv"
        "$venv/bin/pip" install -q --upgrade pip
        CMAKE_BUILD_PARALLEL_LEVEL="$jobs" "$venv/bin/pip" install -q --config-settings=build-dir="$build_dir/python-wheel" '.[test]'
        FISHEYETRI_SDP_HARNESS="$build_dir/test/sdp/fisheyetri_sdp_solve_file" \
            "$venv/bin/python" -m pytest test/python -q
        ;;
    *)
        echo "usage: bash scripts/quickstart.sh main|test" >&2
        exit 2
        ;;
esac
