#!/usr/bin/env bash
# vkc fuzzing campaign (issue #16): build the libFuzzer targets of tests/fuzz with clang (ASan + UBSan) in
# build/fuzz, generate their seed corpora from the shipped models and the bad-input reproducers, and run each
# target for SECONDS_EACH seconds (default 60).
#   scripts/fuzz.sh [SECONDS_EACH]
# Installs nothing: it checks that clang++ and libFuzzer (Debian: clang, libclang-rt-14-dev) are there.
# Idempotent: the corpora in build/fuzz/corpus/ grow from run to run; seeds are refreshed every time.
# Exits non-zero on any finding (crash, sanitizer report, timeout, out-of-memory, leaked exception) and prints the
# path of the input that triggered it; rerun one with  build/fuzz/fuzz_<target> <input>.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
jobs=${VKC_JOBS:-$(nproc)}
build="${here}/build/fuzz"
case "${seconds}" in (''|*[!0-9]*) echo "fuzz.sh: SECONDS_EACH must be a whole number, got '${seconds}'" >&2; exit 2;; esac

say() { echo "==> vkc fuzz: $*"; }
die() { echo "vkc fuzz: $*" >&2; exit 1; }

# ---------------------------------------------------------------- prerequisites (checked, never installed)
CXX_FUZZ=${CXX_FUZZ:-clang++}
CC_FUZZ=${CC_FUZZ:-clang}
command -v "${CXX_FUZZ}" >/dev/null || die "clang++ not found (install the Debian package 'clang')"
command -v cmake >/dev/null || die "cmake not found"
rt=$("${CXX_FUZZ}" -print-file-name=libclang_rt.fuzzer-x86_64.a 2>/dev/null || true)
if [ ! -f "${rt}" ]; then
  rt=$(find /usr/lib/llvm-*/lib/clang -name 'libclang_rt.fuzzer*.a' 2>/dev/null | head -n 1 || true)
fi
[ -n "${rt}" ] && [ -f "${rt}" ] || die "libFuzzer runtime not found (install the Debian package 'libclang-rt-14-dev')"

# ---------------------------------------------------------------- build
mkdir -p "${build}"
say "configure ${build}"
CC=${CC_FUZZ} CXX=${CXX_FUZZ} cmake -S "${here}/tests/fuzz" -B "${build}" >"${build}/configure.log" 2>&1 ||
  { cat "${build}/configure.log"; die "configure FAILED"; }
say "build (-j${jobs})"
cmake --build "${build}" -j "${jobs}" || die "build FAILED"

# ---------------------------------------------------------------- seed corpora
corpus="${build}/corpus"
seeds="${build}/seeds"
rm -rf "${seeds}"
mkdir -p "${corpus}/urdf" "${corpus}/stl" "${corpus}/scene" "${seeds}/urdf" "${seeds}/stl" "${seeds}/scene" \
  "${build}/artifacts"
shopt -s nullglob
for f in "${here}"/models/*.urdf "${here}"/models/objects/*.urdf "${here}"/tests/data/bad_input/*.urdf; do
  cp "${f}" "${seeds}/urdf/"
done
for f in "${here}"/models/*.stl "${here}"/models/**/*.stl "${here}"/tests/data/bad_input/*.stl; do
  cp "${f}" "${seeds}/stl/"
done
for f in "${here}"/models/scenes/*.json; do
  cp "${f}" "${seeds}/scene/"
done
shopt -u nullglob
# Small generated seeds: an ASCII and a binary tetrahedron facet, and a URDF with every geometry type.
printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' \
  >"${seeds}/stl/ascii_triangle.stl"
{
  head -c 80 /dev/zero
  printf '\001\000\000\000'                                     # one facet
  printf '\000\000\000\000\000\000\000\000\000\000\200\077'     # normal 0 0 1
  printf '\000\000\000\000\000\000\000\000\000\000\000\000'     # 0 0 0
  printf '\000\000\200\077\000\000\000\000\000\000\000\000'     # 1 0 0
  printf '\000\000\000\000\000\000\200\077\000\000\000\000'     # 0 1 0
  printf '\000\000'
} >"${seeds}/stl/binary_triangle.stl"
cat >"${seeds}/urdf/all_geometry.urdf" <<'URDF'
<?xml version="1.0"?>
<robot name="r">
  <link name="a">
    <collision><origin xyz="0 0 0.1" rpy="0 0 1"/><geometry><box size="1 2 3"/></geometry></collision>
    <collision><geometry><cylinder radius="0.1" length="0.5"/></geometry></collision>
    <visual><geometry><sphere radius="0.2"/></geometry></visual>
    <visual><geometry><mesh filename="package://p/m.stl" scale="1 1 1"/></geometry></visual>
  </link>
  <link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="0.2"/></joint>
</robot>
URDF

# ---------------------------------------------------------------- run
# fuzz_one TARGET: replay earlier findings of TARGET, then fuzz it; exit status 1 on any finding.
fuzz_one() {
  local target=$1 status=0 exe prefix log old before after rc a
  exe="${build}/fuzz_${target}"
  prefix="${build}/artifacts/${target}-"
  log="${build}/fuzz_${target}.log"
  # Findings of earlier runs are replayed first, so that an unfixed one is never forgotten.
  shopt -s nullglob
  old=("${build}/artifacts/${target}-"*)
  shopt -u nullglob
  for a in "${old[@]}"; do
    if ! "${exe}" -timeout=10 -rss_limit_mb=2048 "${a}" >"${build}/replay_${target}.log" 2>&1; then
      status=1
      echo "vkc fuzz: an earlier finding still fails: ${a}  (rerun: ${exe} ${a})" >&2
    fi
  done
  [ "${#old[@]}" -eq 0 ] || say "fuzz_${target}: replayed ${#old[@]} earlier finding(s)"
  before=$(ls "${build}/artifacts" | grep -c "^${target}-" || true)
  say "fuzz_${target} for ${seconds} s (log: ${log})"
  rc=0
  (cd "${build}" && "${exe}" -max_total_time="${seconds}" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
      -dict="${here}/tests/fuzz/${target}.dict" -artifact_prefix="${prefix}" "${corpus}/${target}" \
      "${seeds}/${target}") >"${log}" 2>&1 || rc=$?
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "${log}" | sed 's/^/    /' || true
  after=$(ls "${build}/artifacts" | grep -c "^${target}-" || true)
  if [ "${rc}" -ne 0 ] || [ "${after}" -gt "${before}" ]; then
    status=1
    echo "vkc fuzz: fuzz_${target} FOUND A PROBLEM (exit ${rc}); last lines of ${log}:" >&2
    tail -n 40 "${log}" >&2
    grep -E 'Test unit written to|artifact_prefix' "${log}" >&2 || true
    for a in $(ls -t "${build}/artifacts" | grep "^${target}-" | head -n $((after - before > 0 ? after - before : 1))); do
      echo "vkc fuzz: crashing input: ${build}/artifacts/${a}  (rerun: ${exe} ${build}/artifacts/${a})" >&2
    done
  else
    say "fuzz_${target}: no finding"
  fi
  return "${status}"
}

# The targets run side by side (at most VKC_JOBS at a time), or one after the other with VKC_JOBS=1.
pids=()
status=0
for target in urdf stl scene; do
  if [ "${jobs}" -ge 2 ] && [ "${#pids[@]}" -ge "${jobs}" ]; then  # a core is free again when one ends
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
  if [ "${jobs}" -ge 2 ]; then
    fuzz_one "${target}" &
    pids+=($!)
  else
    fuzz_one "${target}" || status=1
  fi
done
for pid in "${pids[@]}"; do
  wait "${pid}" || status=1
done
[ "${status}" -eq 0 ] || die "findings above"
say "done, no findings"
