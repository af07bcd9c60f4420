#!/usr/bin/env bash
# The QP solver on the public LP/QP samples that Debian ships (issue #17): Netlib's afiro, brandy, e226, finnis and
# the infeasible galenet, MIPLIB's LP relaxations (p0033, p0201, p0548, lseu, ...) and CoinUtils' share2qp, from
# the package coinor-libcoinutils-dev (/usr/share/coin/Data/Sample). The package is downloaded with
# `apt-get download` and unpacked into the build folder: nothing is installed, no root needed. Then vkc_qp_bench
# (tools/) runs every method at the three accuracies of qpbenchmark and prints one summary line each.
#   scripts/qp_public_set.sh [BUILD (build/release)]
# Integer markers are read as the continuous relaxation; spec_sections.mps (an SOS section) and the stochastic and
# .lp files are not QPS, so they are skipped. The seven fixed-format MPS examples of glpk-utils
# (/usr/share/doc/glpk-utils/examples: alloy, furnace, icecream, murtagh, plan, samp1, samp2) come the same way;
# murtagh is a maximization written without OBJSENSE, so read as a minimization it is unbounded.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"${here}/build/release"}
say() { echo "==> vkc qp_public_set: $*"; }
die() { echo "vkc qp_public_set: $*" >&2; exit 1; }

[ -f "${build}/CMakeCache.txt" ] || die "no configured build in ${build} (run ./scripts/vkc.sh test first, or pass BUILD)"
command -v apt-get >/dev/null || die "apt-get not found (the samples come from Debian's coinor-libcoinutils-dev)"
work="${build}/qp_public_set"
data="${work}/problems"
mkdir -p "${work}" "${data}"
if ! ls "${work}"/coinor-libcoinutils-dev_*.deb >/dev/null 2>&1; then
  say "downloading coinor-libcoinutils-dev (apt-get download, not installed)"
  (cd "${work}" && apt-get download coinor-libcoinutils-dev) || die "apt-get download coinor-libcoinutils-dev failed"
fi
if ! ls "${work}"/glpk-utils_*.deb >/dev/null 2>&1; then
  say "downloading glpk-utils (apt-get download, not installed)"
  (cd "${work}" && apt-get download glpk-utils) || die "apt-get download glpk-utils failed"
fi
deb=$(ls "${work}"/coinor-libcoinutils-dev_*.deb | head -n 1)
rm -rf "${work}/unpacked" && dpkg-deb -x "${deb}" "${work}/unpacked"
sample="${work}/unpacked/usr/share/coin/Data/Sample"
[ -d "${sample}" ] || die "${deb} has no ${sample#"${work}/unpacked"}"
rm -f "${data}"/*.QPS
for f in "${sample}"/*.mps; do
  name=$(basename "${f}" .mps)
  case "${name}" in spec_sections|conic) continue;; esac  # an SOS section; a conic (not QP) section
  cp "${f}" "${data}/${name}.QPS"
done
glpk=$(ls "${work}"/glpk-utils_*.deb | head -n 1)
rm -rf "${work}/unpacked_glpk" && dpkg-deb -x "${glpk}" "${work}/unpacked_glpk"
examples="${work}/unpacked_glpk/usr/share/doc/glpk-utils/examples"
[ -d "${examples}" ] || die "${glpk} has no ${examples#"${work}/unpacked_glpk"}"
for f in "${examples}"/*.mps; do cp "${f}" "${data}/glpk_$(basename "${f}" .mps).QPS"; done
say "$(ls "${data}" | wc -l) problems from $(basename "${deb}") and $(basename "${glpk}")"

say "building vkc_qp_bench in ${build}"
cmake -DVKC_BUILD_TOOLS=ON "${build}" >/dev/null
cmake --build "${build}" --target vkc_qp_bench -j "${VKC_JOBS:-$(nproc)}" >/dev/null
bench="${build}/tools/vkc_qp_bench"

for method in prox ipm admm; do
  for settings in default high low; do
    printf '%-5s %-8s ' "${method}" "${settings}"
    "${bench}" "${data}" --method "${method}" --settings "${settings}" --time-limit 60 | tail -n 1
  done
done
say "per-problem lines: ${bench} ${data} --method prox --settings default"
