#!/usr/bin/env bash
# vkc quick start: install what is missing (Debian 12 packages), configure, build, and then
#   demo              run the main demo, writing its results and pictures to vkc_output/
#   test              run the whole test suite: every Catch2 test and tutorial via CTest, the Doxygen docs
#                     with zero warnings and their offline rendering (headless Chromium), and a downstream project
#                     built against the installed package (benchmarks: see bench)
#   test --sanitize   the Catch2 tests once more, built by clang with AddressSanitizer + UndefinedBehaviorSanitizer
#   bench [REGEX]     build the Google Benchmark programs (Release) and run them (only the benchmarks matching REGEX)
#   bench --check     check that every benchmark program compiles (clang -fsyntax-only: no code generated, fast)
# Idempotent; run as root or as a user with sudo. Every step names itself; the first failing one stops the
# script with a non-zero exit code and its name.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=${1:-}
sanitize=0
[ "${2:-}" = "--sanitize" ] && sanitize=1
bench_arg=${2:-}
jobs=${VKC_JOBS:-$(nproc)}

step() {  # step NAME COMMAND...: run, and on failure say which step failed
  local name=$1; shift
  echo "==> vkc: ${name}"
  local start=$SECONDS
  local rc=0
  "$@" || rc=$?
  if [ $rc -ne 0 ]; then
    echo "vkc: step '${name}' FAILED (exit ${rc})" >&2
    exit 1
  fi
  echo "    (${name}: $((SECONDS - start)) s)"
}

packages=(build-essential cmake pkg-config libeigen3-dev libfcl-dev libccd-dev liburdfdom-dev catch2 doxygen
          graphviz liborocos-kdl-dev libkdl-parser-dev libbenchmark-dev clang libclang-rt-14-dev libjs-mathjax chromium nlohmann-json3-dev python3-matplotlib)

install_packages() {  # serialized by a lock: CI runs several of these commands at once, and apt allows one
  local lock=${TMPDIR:-/tmp}/vkc-install-packages.lock
  if command -v flock >/dev/null; then
    ( flock 9 && install_packages_locked ) 9>"$lock"
  else
    install_packages_locked
  fi
}

install_packages_locked() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "    all ${#packages[@]} Debian packages present"
    return 0
  fi
  echo "    installing: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "not root and no sudo: cannot install ${missing[*]}" >&2; return 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq &&
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The replay page's npm packages (tools/replay: three.js and the glTF-Validator, pinned by package-lock.json) and its
# template (npm run build -> tools/replay/build/replay_template.html, which vkc::writeReplayHtml() reads). Node and
# npm come from Debian (nodejs, npm) if missing; `npm ci` runs again only when the lockfile changed.
install_replay() {
  local dir="$here/tools/replay"
  if ! command -v npm >/dev/null; then
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm || return 1
  fi
  if ! cmp -s "$dir/package-lock.json" "$dir/node_modules/.vkc-package-lock.json"; then
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error) &&
      cp "$dir/package-lock.json" "$dir/node_modules/.vkc-package-lock.json" || return 1
  else
    echo "    npm packages up to date (package-lock.json unchanged since the last npm ci)"
  fi
  (cd "$dir" && npm run --silent build)
}

configure() {  # configure BUILD_DIR EXTRA_ARGS...
  local dir=$1; shift
  cmake -S "$here" -B "$dir" -DCMAKE_INSTALL_PREFIX="$dir/install" "$@" >"$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log" >&2; return 1; }
}

wait_downstream() {  # wait_downstream PID BUILD_DIR: the background downstream check's result, its log on failure
  local rc=0
  wait "$1" || rc=$?
  [ $rc -eq 0 ] || cat "$2/downstream.log" >&2
  tail -n 1 "$2/downstream.log"
  return $rc
}

downstream_check() {
  local build=$1
  rm -rf "$build/install" "$build/downstream"
  # the library only (headers, models, package config): it is installed before vkc_plan is built
  cmake --install "$build" --prefix "$build/install" --component Unspecified >/dev/null &&
    cmake -S "$here/tests/downstream" -B "$build/downstream" -DCMAKE_PREFIX_PATH="$build/install" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null &&
    cmake --build "$build/downstream" -j "$jobs" &&
    "$build/downstream/vkc_downstream"
}

# check_test_count BUILD_DIR WITH_TUTORIALS: CTest must list one entry per test file of the test modules
# (tests/CMakeLists.txt's VKC_TEST_MODULES) plus, if WITH_TUTORIALS is 1, one per tutorial; fewer means a
# configuration left tests out, and a test step that runs nothing must not pass.
check_test_count() {
  local build=$1 with_tutorials=$2 expected=0 m
  for m in $(sed -n 's/^set(VKC_TEST_MODULES \(.*\))$/\1/p' "$here/tests/CMakeLists.txt"); do
    expected=$((expected + $(compgen -G "$here/tests/$m/*.cpp" | wc -l || true)))
  done
  if [ "$with_tutorials" = 1 ]; then
    expected=$((expected + $(compgen -G "$here/tutorials/[0-9][0-9]_*.cpp" | wc -l)))
  fi
  local listed
  listed=$(ctest --test-dir "$build" -N | sed -n 's/^Total Tests: *//p')
  echo "    CTest lists ${listed:-0} tests; the project defines ${expected}"
  [ "${listed:-0}" -ge "$expected" ] && [ "$expected" -gt 0 ]
}

# syntax_check COMPILE_COMMANDS SOURCE_PREFIX: run every compile command whose source path contains SOURCE_PREFIX
# again with -fsyntax-only (no object written), two at a time; fails naming each source that does not compile.
syntax_check() {
  local db=$1 prefix=$2 n=0 failed=0
  local -a cmds=() files=()
  while IFS=$'\t' read -r dir cmd file; do
    [[ "$file" == *"$prefix"* ]] || continue
    cmds+=("cd '$dir' && ${cmd/ -o / -fsyntax-only -o }"); files+=("$file")
  done < <(python3 -c 'import json,sys
for e in json.load(open(sys.argv[1])): print(e["directory"], e["command"], e["file"], sep="\t")' "$db")
  [ ${#cmds[@]} -gt 0 ] || { echo "no compile command matches ${prefix} in ${db}" >&2; return 1; }
  local -a pids=()
  for i in "${!cmds[@]}"; do
    bash -c "${cmds[$i]}" & pids+=($!)
    if [ ${#pids[@]} -ge "$jobs" ] || [ "$i" -eq $((${#cmds[@]} - 1)) ]; then
      for j in "${!pids[@]}"; do
        local k=$((i - ${#pids[@]} + 1 + j))
        if wait "${pids[$j]}"; then n=$((n + 1)); else echo "does not compile: ${files[$k]}" >&2; failed=1; fi
      done
      pids=()
    fi
  done
  echo "    ${n} of ${#cmds[@]} benchmark sources compile"
  return $failed
}

# build/release, shared by demo, test and bench: Release at -O2. CMake's default Release is -O3, which compiles this
# header-only library about 10% slower; without fast-math both give the same floating-point results (tutorial 05's
# door and drawer trajectories were byte-identical).
# VKC_COMPILED: the tests, tutorials and tools compile against the library compiled once (cmake/VkcCompiled.cmake);
# the header-only form is compiled by the sanitizer pass, the benchmarks' check, the fuzzers and the downstream
# project. Measured at bd1e0b3 (quiet machine): the Release build of tests, tutorials and vkc_plan 205 s instead of
# 421 s at 3603e54 header-only, the demo's build 155 s instead of 79 s (it now builds the library's four units).
release=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG" -DVKC_WERROR=ON -DVKC_COMPILED=ON)

case "$mode" in
  demo)
    build="$here/build/release"
    mkdir -p "$build"
    step "install Debian packages" install_packages
    step "install the replay page's npm packages (three.js)" install_replay
    # Only the options the demo relies on: the rest of build/release (tests, benchmarks, docs) is left as the
    # test command set it, so demo and test share one build folder and run in any order.
    step "configure (Release)" configure "$build" "${release[@]}" -DVKC_BUILD_TUTORIALS=ON
    demo=$(sed -n 's/^# *demo: *//p' "$here/tutorials/DEMO" | head -1)
    step "build the demo (tutorial_${demo})" cmake --build "$build" --target "tutorial_${demo}" -j "$jobs"
    out="$here/vkc_output/${demo}"
    step "run the demo -> ${out}" "$build/tutorials/tutorial_${demo}" "$out"
    echo "vkc: demo done; results and pictures are in ${out}"
    ;;
  test)
    step "install Debian packages" install_packages
    if [ $sanitize -eq 1 ]; then
      build="$here/build/sanitize-clang"
      mkdir -p "$build"
      # The test modules whose cases run in seconds under the sanitizers are compiled at -O0 (tests/CMakeLists.txt):
      # measured with clang 14 (CPU seconds, compile at -O1 with the precompiled header -> -O0 without it; run):
      # test_models 122 -> 62 (run 3 -> 12), test_graph 55 -> 21 (run 1 -> 7), test_model 44 -> 14, test_core 20 -> 13,
      # test_io 13 -> 5 (runs under 1 s). test_kinematics (69 -> 30, but its run 3 -> 34 s), test_search, test_optim,
      # test_collision and test_planning run too long unoptimized and stay at -O1.
      sanitize_o0_modules="models;graph;model;core;io"
      # clang: its ASan + UBSan build of the tests compiles about 3x faster than g++'s (measured on the
      # collision tests), and the tests then run under a second compiler. Header-only, with the tests' precompiled
      # header: measured at bd1e0b3 on the quiet machine, that build took 260 s against 322 s in the compiled mode
      # (clang's -fpch-instantiate-templates already shares the instantiations; the sanitized library is large).
      step "configure (ASan + UBSan, clang)" configure "$build" -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1" -DVKC_SANITIZE=ON -DVKC_WERROR=ON -DVKC_UNITY_TESTS=ON \
        "-DVKC_TEST_O0_MODULES=${sanitize_o0_modules}" \
        -DVKC_BUILD_TESTS=ON -DVKC_BUILD_TUTORIALS=OFF -DVKC_BUILD_BENCHMARKS=OFF -DVKC_BUILD_DOCS=OFF -DVKC_BUILD_TOOLS=OFF
      step "build the tests (ASan + UBSan)" cmake --build "$build" -j "$jobs"
      step "check that CTest has every test the project defines" check_test_count "$build" 0
      step "run the tests (ASan + UBSan)" env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
        UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --test-dir "$build" -j "$jobs" --output-on-failure \
        --no-tests=error
    else
      build="$here/build/release"
      mkdir -p "$build"
      step "install the replay page's npm packages (three.js, glTF-Validator)" install_replay
      step "configure (Release)" configure "$build" "${release[@]}" -DVKC_SANITIZE=OFF \
        -DVKC_BUILD_TESTS=ON -DVKC_BUILD_TUTORIALS=ON -DVKC_BUILD_BENCHMARKS=OFF -DVKC_BUILD_DOCS=ON -DVKC_BUILD_TOOLS=ON \
        -DVKC_UNITY_TESTS=ON -DVKC_TEST_COMPILE_OPTIONS=-O1
      # The downstream project needs only the installed headers (vkc is header-only), so it is installed and built
      # beside the main build: its single translation unit would otherwise leave a core idle at the end.
      echo "==> vkc: downstream find_package(vkc) project (in the background, log: $build/downstream.log)"
      downstream_start=$SECONDS
      downstream_check "$build" >"$build/downstream.log" 2>&1 &
      downstream_pid=$!
      step "build tests, tutorials and vkc_plan" cmake --build "$build" -j "$jobs"
      step "check that CTest has every test the project defines" check_test_count "$build" 1
      step "run the tests and tutorials (CTest)" ctest --test-dir "$build" -j "$jobs" --output-on-failure --no-tests=error
      step "check the glTF files (glTF-Validator) and the replay pages (headless Chromium)" \
        "$here/scripts/check_replay.sh" "$build/tutorials/output/05_door_drawer" "$build/tests/gltf_output"
      step "build the API docs (Doxygen, zero warnings)" cmake --build "$build" --target docs
      step "check the docs render offline (headless Chromium: every formula typeset)" \
        "$here/scripts/check_docs.sh" "$build/docs/html"
      step "downstream find_package(vkc) project (wait for it)" wait_downstream "$downstream_pid" "$build"
      echo "    (downstream, from its start: $((SECONDS - downstream_start)) s)"
    fi
    echo "vkc: all test steps passed"
    ;;
  bench)
    step "install Debian packages" install_packages
    if [ "$bench_arg" = "--check" ]; then
      # Every benchmark translation unit through clang's front end only (parse, templates, semantics): it proves the
      # programs still compile against the library, for a fraction of an optimized build. Link and run: `bench`.
      build="$here/build/bench-check"
      mkdir -p "$build"
      step "configure (benchmarks, clang, compile commands)" configure "$build" -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DVKC_BUILD_BENCHMARKS=ON -DVKC_WERROR=ON \
        -DVKC_BUILD_TESTS=OFF -DVKC_BUILD_TUTORIALS=OFF -DVKC_BUILD_DOCS=OFF -DVKC_BUILD_TOOLS=OFF
      step "compile every benchmark (clang -fsyntax-only)" syntax_check "$build/compile_commands.json" benchmarks/bench_
    else
      build="$here/build/release"
      mkdir -p "$build"
      # Only the options the benchmarks rely on; tests, tutorials and docs stay as the other commands set them.
      step "configure (Release, benchmarks)" configure "$build" "${release[@]}" -DVKC_SANITIZE=OFF \
        -DVKC_BUILD_BENCHMARKS=ON
      targets=()
      for f in "$here"/benchmarks/bench_*.cpp; do targets+=("$(basename "$f" .cpp)"); done
      step "build the benchmarks (${targets[*]})" cmake --build "$build" -j "$jobs" --target "${targets[@]}"
      for t in "${targets[@]}"; do
        step "run ${t}" "$build/benchmarks/${t}" ${bench_arg:+--benchmark_filter="$bench_arg"}
      done
    fi
    echo "vkc: all bench steps passed"
    ;;
  *)
    echo "usage: $0 demo | test [--sanitize] | bench [--check | REGEX]" >&2
    exit 2
    ;;
esac
