#!/usr/bin/env bash
# The paper's experiments at the paper's scale (Sec. IV-B, IV-C, IV-D), each in SHARDS processes and a merge, then
# the figures:
#   scripts/experiments.sh [OUTPUT (vkc_output/experiments)] [SHARDS (nproc)]
# Needs the tutorials built in build/release (./scripts/vkc.sh demo or test builds them; or VKC_BUILD=folder).
# Rerunning resumes from the CSV files in OUTPUT (delete a folder to start it over). Prints each experiment's wall
# time. The same commands on several machines: give each machine its --shard i/N, copy the shard CSVs into one
# folder, and run the --merge line.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-vkc_output/experiments}
shards=${2:-$(nproc)}
bin=${VKC_BUILD:-$here/build/release}/tutorials
for t in tutorial_06_vkc_vs_baselines tutorial_07_initialization tutorial_08_household; do
  [ -x "$bin/$t" ] || { echo "experiments.sh: $bin/$t is not built (run ./scripts/vkc.sh demo first)" >&2; exit 1; }
done
mkdir -p "$out"

run() {  # run NAME PROGRAM ARGS...: the shards in parallel, then the merge (which prints the table)
  local name=$1 program=$2; shift 2
  local start=$SECONDS pids=() i
  for i in $(seq 1 "$shards"); do
    "$bin/$program" "$out/$name" "$@" --shard "$i/$shards" --quiet >"$out/$name.shard-$i.log" 2>&1 & pids+=($!)
  done
  for i in "${!pids[@]}"; do
    wait "${pids[$i]}" || { echo "experiments.sh: $name shard $((i + 1)) failed:" >&2; cat "$out/$name.shard-$((i + 1)).log" >&2; exit 1; }
  done
  "$bin/$program" "$out/$name" "$@" --merge | tee "$out/$name.log" | sed -n '/^|/p'
  echo "== $name: $((SECONDS - start)) s of wall time with $shards shards"
}

echo "== Sec. IV-C: door and drawer, VKC / VKC+pull / B1 / B2, 50 starts, one try each"
run ivc tutorial_06_vkc_vs_baselines --starts 50
echo "== Sec. IV-C again, five tries each (the authors' nruns)"
run ivc_tries5 tutorial_06_vkc_vs_baselines --starts 50 --tries 5
echo "== Sec. IV-C in the authors' rooms (models/scenes/*_room_authors.json), one try and five"
for task in door drawer; do
  for tries in 1 5; do
    run "ivc_authors_${task}_tries${tries}" tutorial_06_vkc_vs_baselines --starts 50 --tries "$tries" \
      --tasks "open_$task" "--$task-scene" "$here/models/scenes/${task}_room_authors.json"
  done
done
echo "== Sec. IV-B: 3 scenarios x 3 initializations x 50 starts"
run ivb tutorial_07_initialization --starts 50
echo "== Sec. IV-D: 6 household tasks x VKC / VKC+pull x (nominal + 20 starts)"
run ivd tutorial_08_household --starts 20
"$here/scripts/figures.py" --ivc "$out/ivc" --ivb "$out/ivb" --ivd "$out/ivd" --format both
echo "== done: tables in $out/*/iv?.md, figures in $out/*/fig*.{svg,png}, commit $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
