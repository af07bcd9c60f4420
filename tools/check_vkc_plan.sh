#!/usr/bin/env bash
# CTest cases of vkc_plan (tools/CMakeLists.txt): run the program and check its exit status, messages and files.
#   check_vkc_plan.sh CASE VKC_PLAN SCENE.json OUTDIR
# CASE: door (open_door plans, the three files exist, the CSVs have rows), unknown_task, missing_file, bad_scene (a
# copy of SCENE.json with a 2-vector position), bad_start (exit status 2 and the message each must give). OUTDIR is
# emptied first.
set -u

case_name=$1 vkc_plan=$2 scene=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
log=$out/log.txt

fail() {
  echo "FAIL ($case_name): $*"
  echo "--- output of vkc_plan:"
  cat "$log" 2>/dev/null
  exit 1
}

# Run vkc_plan with the given arguments; stdout and stderr go to the log, the exit status to $status.
run() {
  "$vkc_plan" "$@" >"$log" 2>&1
  status=$?
}

expect_status() {
  [ "$status" -eq "$1" ] || fail "exit status $status, expected $1"
}

expect_message() {
  grep -q -F -- "$1" "$log" || fail "the output does not say '$1'"
}

# A file that exists and has at least `min` lines.
expect_lines() {
  local file=$1 min=$2
  [ -f "$file" ] || fail "no file $file"
  local n
  n=$(wc -l <"$file")
  [ "$n" -ge "$min" ] || fail "$file has $n line(s), expected at least $min"
}

case $case_name in
  door)
    run "$scene" open_door "$out/plan"
    expect_status 0
    expect_message "Success"
    expect_lines "$out/plan/open_door_trajectory_1.csv" 3   # header + at least 2 waypoints
    expect_lines "$out/plan/open_door_summary.csv" 2        # header + the one start
    expect_lines "$out/plan/open_door.svg" 3
    head -n 1 "$out/plan/open_door_trajectory_1.csv" | grep -q "^step,base_x,base_y,base_yaw," ||
      fail "the trajectory's header is not step,base_x,base_y,base_yaw,..."
    sed -n 2p "$out/plan/open_door_summary.csv" | grep -q "^1,nominal,.*,Success,1," ||
      fail "the summary's line is not that of a nominal start that succeeded"
    grep -q "<svg" "$out/plan/open_door.svg" || fail "open_door.svg is not an SVG"
    ;;
  unknown_task)
    run "$scene" no_such_task "$out/plan"
    expect_status 2
    expect_message "has no task 'no_such_task'"
    expect_message "its tasks are:"
    expect_message "open_door"
    ;;
  missing_file)
    run "$scene" open_door "$out/plan"
    expect_status 2
    expect_message "cannot read the scene file '$scene'"
    ;;
  bad_scene)
    sed 's/"xyz": \[5.0, 0.0, 0.0\]/"xyz": [5.0, 0.0]/' "$scene" >"$out/bad.json"
    grep -q '"xyz": \[5.0, 0.0\]' "$out/bad.json" || fail "$scene no longer has the door at \"xyz\": [5.0, 0.0, 0.0]"
    run "$out/bad.json" open_door "$out/plan"
    expect_status 2
    expect_message "scene file '$out/bad.json', line "
    expect_message "at 'objects[0].pose.xyz': expected an array of 3 numbers"
    ;;
  bad_start)
    run "$scene" open_door "$out/plan" --start 1,2
    expect_status 2
    expect_message "bad argument '--start 1,2'"
    expect_message "usage: vkc_plan"
    run "$scene" open_door "$out/plan" --start 1,x,0
    expect_status 2
    expect_message "bad argument '--start 1,x,0'"
    ;;
  *)
    echo "check_vkc_plan.sh: unknown case '$case_name' (door, unknown_task, missing_file, bad_scene, bad_start)"
    exit 2
    ;;
esac
echo "PASS ($case_name)"
