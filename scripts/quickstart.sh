#!/usr/bin/env bash
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
# One entry point for a fresh Debian 12 clone (run as root, or with sudo available):
#   bash scripts/quickstart.sh main   installs what is missing, builds, runs the main job
#   bash scripts/quickstart.sh wheel  installs what is missing, builds the self-contained wheel
#                                     dist/fisheyetri-VERSION-PY-ABI-manylinux_X_Y_x86_64.whl
#   bash scripts/quickstart.sh test   installs what is missing, builds, runs every test (the installed
#                                     C++ package, the wheel in a fresh venv), then the
#                                     GoogleTest suites again under ASan+UBSan (build/asan), the threaded
#                                     tests under ThreadSanitizer (build/tsan) and every fuzz target
#                                     for FISHEYETRI_FUZZ_SECONDS (default 20) each (build/fuzz)
# FISHEYETRI_SANITIZERS=0 skips the ASan+UBSan build, FISHEYETRI_TSAN=0 the TSan build,
# FISHEYETRI_FUZZ_SECONDS=0 the fuzz runs. Disk: test prints the free space after each stage, keeps
# pip's temporary files and cache under the build tree (not /tmp, which may be a small tmpfs), and
# removes a sanitizer build once its tests passed (FISHEYETRI_KEEP_BUILDS=1 keeps them).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-main}"
build_dir="${FISHEYETRI_BUILD_DIR:-build}"
jobs="${FISHEYETRI_JOBS:-2}"

apt_packages=(build-essential cmake ninja-build pkg-config
              libopencv-dev libopencv-contrib-dev libeigen3-dev libnlopt-cxx-dev libyaml-cpp-dev nlohmann-json3-dev libtinyxml2-dev
              pybind11-dev libgtest-dev python3 python3-venv python3-dev)
# test: libFuzzer (clang and its runtime) for the fuzz targets; Doxygen (bibtex for its \cite keys).
# ccache: the pip build compiles the library with the same commands as the Release build (the
# same compiler, CXX below), so its objects come from the cache.
[ "$mode" = test ] && apt_packages+=(clang libclang-rt-14-dev doxygen texlive-binaries ccache)

# The free space where the build tree lives, and the tree's size, after a stage: a CI machine's
# free disk varies (one run ran out of space in the pip step), and this says where it went.
disk_report() {
    local free used
    free=$(df -Ph "$build_dir" 2>/dev/null | awk 'NR == 2 {print $4}')
    used=$(du -sh "$build_dir" 2>/dev/null | cut -f1)
    echo "quickstart: disk after $1: ${free:-?} free, $build_dir holds ${used:-?}"
}

# A finished stage's build tree, once its tests passed (FISHEYETRI_KEEP_BUILDS=1 keeps it).
drop_build() {
    [ "${FISHEYETRI_KEEP_BUILDS:-0}" = 1 ] || rm -rf "$1"
}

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

# The compiler and, when installed, ccache, for the Release build and the pip builds alike
# (called after install_system_packages, which installs ccache for test).
compiler_setup() {
    export CXX="${CXX:-c++}"
    if command -v ccache >/dev/null 2>&1; then
        export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
    fi
}

build() {
    cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
    cmake --build "$build_dir" -j "$jobs"
}

# The installed library as a user meets it: cmake --install into a prefix, then an outside project
# (test/install_consumer) found through find_package(fisheyetri CONFIG) and through pkg-config, run.
install_consumer_test() {
    local t0=$SECONDS prefix="$build_dir/prefix" consumer="$build_dir/install-consumer"
    rm -rf "$prefix"
    cmake --install "$build_dir" --prefix "$prefix" >/dev/null
    cmake -S test/install_consumer -B "$consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$(realpath "$prefix")" >/dev/null
    cmake --build "$consumer"
    "$consumer/consumer"
    # shellcheck disable=SC2046  # the flags are words
    c++ -std=c++17 -O1 test/install_consumer/consumer.cpp -o "$consumer/consumer_pkgconfig" \
        $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs --static fisheyetri)
    "$consumer/consumer_pkgconfig"
    echo "quickstart: install + outside project (find_package, pkg-config) took $((SECONDS - t0)) s"
}

# The venv that builds the Python package, with the build requirements of pyproject.toml installed
# in it: pip builds without isolation, so the pybind11 headers keep one path and the build
# directory stays valid between `pip install .` and `pip wheel .` (an isolated build would put
# them in a new temporary folder each time and recompile the bindings).
python_build_env() {
    local venv="$build_dir/venv"
    [ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv "$venv"
    "$venv/bin/pip" install -q --upgrade pip 'scikit-build-core>=0.10' 'pybind11>=2.12'
}

# The self-contained wheel: pip builds it (scikit-build-core, in the pip build directory that
# quickstart test uses too, so the second build is incremental), auditwheel repair grafts every
# non-system shared library (OpenCV core, NLopt, yaml-cpp, tinyxml2 and theirs) into
# fisheyetri.libs/ and retags it manylinux. The tools come from pip (auditwheel, patchelf).
build_wheel() {
    local t0=$SECONDS venv="$build_dir/venv" raw="$build_dir/wheelhouse"
    python_build_env
    "$venv/bin/pip" install -q 'auditwheel>=6' 'patchelf>=0.17'
    rm -rf "$raw"
    CMAKE_BUILD_PARALLEL_LEVEL="$jobs" "$venv/bin/pip" wheel -q --no-deps --no-build-isolation -w "$raw" \
        --config-settings=build-dir="$build_dir/python-wheel" .
    mkdir -p dist
    rm -f dist/fisheyetri-*.whl
    PATH="$(realpath "$venv")/bin:$PATH" "$venv/bin/auditwheel" repair -w dist "$raw"/fisheyetri-*.whl
    # auditwheel show must call it manylinux (a wheel that still needs a non-policy library would not be).
    "$venv/bin/auditwheel" show dist/fisheyetri-*.whl | tee "$raw/show.txt"
    grep -q 'platform tag: "manylinux_' "$raw/show.txt"
    ls -l dist/fisheyetri-*.whl
    echo "quickstart: wheel build took $((SECONDS - t0)) s"
}

# The wheel as a user gets it: a fresh venv, nothing of this tree on sys.path (python -I, run
# from /), then test/wheel/smoke_test.py; ldd of the extension must name no system copy of the
# grafted libraries.
wheel_smoke_test() {
    local t0=$SECONDS venv ext
    venv="$(realpath -m "$build_dir/wheel-venv")"
    rm -rf "$venv"
    /usr/bin/python3 -m venv "$venv"
    "$venv/bin/pip" install -q dist/fisheyetri-*.whl
    (cd / && "$venv/bin/python" -I "$OLDPWD/test/wheel/smoke_test.py" "$OLDPWD")
    ext=$(echo "$venv"/lib/python3*/site-packages/fisheyetri/_core*.so)
    if ldd "$ext" | grep -E 'libopencv|libnlopt|libyaml-cpp|libtinyxml2' | grep -v 'fisheyetri\.libs/'; then
        echo "quickstart: the wheel's extension loads system libraries (above)" >&2
        return 1
    fi
    "$venv/bin/fisheyetri" --version
    echo "quickstart: wheel smoke test in a fresh venv took $((SECONDS - t0)) s"
}

# The API documentation: any Doxygen warning fails (WARN_AS_ERROR in doc/Doxyfile). Without
# texlive-base, bibtex searches the working directory only when told (BIBINPUTS, BSTINPUTS).
doxygen_docs() {
    local t0=$SECONDS
    mkdir -p build/doc  # doc/Doxyfile's OUTPUT_DIRECTORY: its WARN_LOGFILE is opened before doxygen creates it
    BIBINPUTS=. BSTINPUTS=. doxygen doc/Doxyfile
    echo "quickstart: doxygen (no warnings) took $((SECONDS - t0)) s"
}

# The GoogleTest suites under sanitizers, in a build directory of their own: -O1 with assertions
# on; every finding aborts its test (-fno-sanitize-recover=all), so ctest fails.
sanitizer_tests() {
    local t0=$SECONDS dir="$build_dir/asan"
    cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1" \
        -DFISHEYETRI_SANITIZE=address,undefined -DFISHEYETRI_BUILD_SAMPLES=OFF -DFISHEYETRI_BUILD_BENCH=OFF
    cmake --build "$dir" -j "$jobs"
    # The three SDP protocol sweeps (250 instances per cell, 270 s + 137 s + 127 s under ASan) run in
    # the Release ctest; here the smaller SDP tests cover the same code (stages, safe bound, sparse).
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        ctest --test-dir "$dir" --output-on-failure -j "$jobs" \
        -E '^SdpMethod\.(ProtocolIsExactAndNeverFalselyCertified|SparseProtocolIsNeverFalselyCertified|SparseRelaxationBoundIsNeverAboveTheDenseOne)$'
    echo "quickstart: ASan+UBSan build and tests took $((SECONDS - t0)) s"
}

# ThreadSanitizer on the tests that run triangulatePoints on several threads (FISHEYETRI_TSAN=0 skips).
thread_sanitizer_tests() {
    local t0=$SECONDS dir="$build_dir/tsan"
    cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1" \
        -DFISHEYETRI_SANITIZE=thread -DFISHEYETRI_BUILD_SAMPLES=OFF -DFISHEYETRI_BUILD_BENCH=OFF
    # fisheyetri_thread_test: the test files that hold a *Thread* test (test/CMakeLists.txt finds them).
    cmake --build "$dir" -j "$jobs" --target fisheyetri_thread_test
    TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
        "$dir/test/fisheyetri_thread_test" --gtest_filter='*Thread*'
    echo "quickstart: TSan build and tests took $((SECONDS - t0)) s"
}

fuzz_runs() {
    local t0=$SECONDS
    # FISHEYETRI_FUZZ_SKIP: targets with an open finding (test/fuzz/pending/README.md); none now
    # (triangulate is back since the SDP's per-point work budget, issue 15 item 5).
    # A fixed number of inputs per target (and the fixed seed): CI fuzzes the same inputs every time.
    FISHEYETRI_FUZZ_RUNS="${FISHEYETRI_FUZZ_RUNS-20000}" \
    FISHEYETRI_FUZZ_SKIP="${FISHEYETRI_FUZZ_SKIP-}" bash scripts/fuzz.sh --seconds "$1" --build "$build_dir/fuzz" --python "$build_dir/venv/bin/python"
    echo "quickstart: fuzz build and runs took $((SECONDS - t0)) s"
}

install_system_packages
compiler_setup
if [ "$mode" = wheel ]; then
    build_wheel
    exit 0
fi
build
case "$mode" in
    main)
        "$build_dir/samples/paper_tables" --csv="$build_dir/paper_tables.csv" --json="$build_dir/paper_tables.json"
        ;;
    test)
        disk_report "the Release build"
        ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
        install_consumer_test
        # pip unpacks and builds in TMPDIR: under the build tree, on the same disk as the rest.
        mkdir -p "$build_dir/tmp"
        TMPDIR="$(realpath "$build_dir/tmp")"
        export TMPDIR
        own_pip_cache=""
        if [ -z "${PIP_CACHE_DIR:-}" ]; then
            own_pip_cache="$TMPDIR/pip-cache"
            export PIP_CACHE_DIR="$own_pip_cache"
        fi
        # Python: the package built by pip from this tree (scikit-build-core), in a venv.
        venv="$build_dir/venv"
        python_build_env
        CMAKE_BUILD_PARALLEL_LEVEL="$jobs" "$venv/bin/pip" install -q --no-build-isolation \
            --config-settings=build-dir="$build_dir/python-wheel" '.[test,fuzz,dask]'
        # Every independent reference must run (conftest.py's report): a missing one fails the run.
        FISHEYETRI_REQUIRE_REFERENCES=1 FISHEYETRI_SDP_HARNESS="$build_dir/test/sdp/fisheyetri_sdp_solve_file" \
            "$venv/bin/python" -m pytest test/python -q
        disk_report "the Python package and its tests"
        build_wheel
        wheel_smoke_test
        drop_build "$build_dir/wheel-venv"
        [ -z "$own_pip_cache" ] || rm -rf "$own_pip_cache"  # ours only: a cache the caller set is kept
        doxygen_docs
        disk_report "the wheel and the documentation"
        if [ "${FISHEYETRI_SANITIZERS:-1}" != 0 ]; then
            sanitizer_tests
            disk_report "the ASan+UBSan tests"
            drop_build "$build_dir/asan"
        fi
        if [ "${FISHEYETRI_TSAN:-1}" != 0 ]; then
            thread_sanitizer_tests
            drop_build "$build_dir/tsan"
        fi
        fuzz_seconds="${FISHEYETRI_FUZZ_SECONDS:-20}"
        [ "$fuzz_seconds" = 0 ] || fuzz_runs "$fuzz_seconds"
        ;;
    *)
        echo "usage: bash scripts/quickstart.sh main|test|wheel" >&2
        exit 2
        ;;
esac
