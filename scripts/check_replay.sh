#!/usr/bin/env bash
# check_replay.sh [--screenshots DIR] PATH... — check the 3D files vkc writes (vkc/viz/gltf.hpp): every glTF file
# against the Khronos glTF-Validator, every replay page in headless Chromium.
#
# PATH: a .glb file, a *_replay.html page, or a folder (its *.glb and *_replay.html). The check fails, naming the
# file, when
#   - the glTF-Validator (npm gltf-validator, tools/replay/validate.mjs) reports an error for a .glb;
#   - a replay page, opened from disk (file://, no server, no network), does not load, or logs an error (its own
#     error count: uncaught errors, rejected promises, console.error; and Chromium's console lines that say error);
#   - its frames at t = 0 and t = end differ in fewer than MIN_DIFFER pixels, or the robot covers fewer than
#     MIN_ROBOT pixels in either (the page's ?check mode: it renders both times, and the robot alone in flat red), or
#     its 'obstacles' or 'path and regions' check box, clicked, changes no pixel.
# All pages load in one Chromium run, as frames of one generated harness page. With --screenshots DIR, each page is
# also captured at t = 0, mid-way and t = end as DIR/<page>_t0.png, _tmid.png, _tend.png (the docs' pictures; other
# instants: SCREENSHOT_TIMES, e.g. "0 8 end", seconds or mid), and the t = 0 and t = end captures must differ.
# Needs: node and `npm ci` in tools/replay (scripts/vkc.sh does both), Chromium (Debian package: chromium).
# Environment: CHROMIUM (default: chromium, else chromium-headless-shell), CHECK_REPLAY_TIMEOUT (seconds per
# Chromium run, default 90), MIN_ROBOT (default 500), MIN_DIFFER (default 500), SCREENSHOT_TIMES (default "0 mid end").
set -u

die() { echo "check_replay: $*" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
replay="$here/tools/replay"

shots=""
if [ "${1:-}" = "--screenshots" ]; then
  [ $# -ge 2 ] || die "--screenshots needs a folder"
  shots=$2; shift 2
  mkdir -p "$shots" || die "cannot create $shots"
  shots=$(cd "$shots" && pwd)
fi
[ $# -ge 1 ] || die "usage: $0 [--screenshots DIR] PATH... (.glb files, *_replay.html pages, or folders holding them)"

glbs=() pages=()
for p in "$@"; do
  if [ -d "$p" ]; then
    for f in "$p"/*.glb; do [ -f "$f" ] && glbs+=("$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"); done
    for f in "$p"/*_replay.html; do [ -f "$f" ] && pages+=("$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"); done
  elif [ -f "$p" ]; then
    case "$p" in
      *.glb) glbs+=("$(cd "$(dirname "$p")" && pwd)/$(basename "$p")") ;;
      *.html) pages+=("$(cd "$(dirname "$p")" && pwd)/$(basename "$p")") ;;
      *) die "$p: expected a .glb file, an .html page or a folder" ;;
    esac
  else
    die "no such file or folder: $p"
  fi
done
[ ${#glbs[@]} -gt 0 ] || die "no .glb file in: $*"

command -v node >/dev/null || die "node not found (scripts/vkc.sh installs the Debian packages nodejs and npm)"
[ -f "$replay/node_modules/gltf-validator/package.json" ] ||
  die "$replay/node_modules missing: run 'npm ci' in $replay (scripts/vkc.sh does)"
browser=${CHROMIUM:-}
if [ -z "$browser" ]; then
  for b in chromium chromium-headless-shell; do command -v "$b" >/dev/null && { browser=$b; break; }; done
fi
if [ ${#pages[@]} -gt 0 ]; then
  [ -n "$browser" ] && command -v "$browser" >/dev/null || die "no Chromium found (Debian package: chromium)"
fi
limit=${CHECK_REPLAY_TIMEOUT:-90}
min_robot=${MIN_ROBOT:-500}
min_differ=${MIN_DIFFER:-500}
times="${SCREENSHOT_TIMES:-0 mid end}"
case " $times " in *" 0 "*" end "*) ;; *) die "SCREENSHOT_TIMES ('$times') must hold 0 and end, in that order" ;; esac

tmp=$(mktemp -d /tmp/check_replay.XXXXXX) || die "cannot create a temporary folder"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $1: $2" >&2; failures=$((failures + 1)); }

# 1. The glTF-Validator, all files in one node process.
node "$replay/validate.mjs" "${glbs[@]}" || fail "glTF-Validator" "errors in the files above"

# Software WebGL (SwiftShader): headless Chromium has no GPU here. --virtual-time-budget lets the pages' scripts run
# to completion (virtual time runs fast while a page is idle) before the DOM is dumped or the screenshot taken.
chromium_run() {  # chromium_run OUTPUT_FLAG URL: one headless run, console lines to $tmp/chromium.err
  timeout -k 5 "$limit" "$browser" --headless --no-sandbox --no-first-run --disable-extensions --disable-dev-shm-usage \
    --use-angle=swiftshader --enable-unsafe-swiftshader --enable-logging=stderr --v=0 --window-size=1280,800 \
    --user-data-dir="$tmp/profile" --virtual-time-budget=5000 "$1" "$2" 2>"$tmp/chromium.err"
}

# 2. Every page as a frame of one harness page; each page in ?check mode posts its result (or its errors) to it.
if [ ${#pages[@]} -gt 0 ]; then
  {
    echo '<!DOCTYPE html><html><head><meta charset="utf-8"></head><body><pre id="results">[]</pre>'
    echo '<script>const results = []; window.addEventListener("message", (e) => { results.push(e.data);'
    echo 'document.getElementById("results").textContent = JSON.stringify(results); });</script>'
    for p in "${pages[@]}"; do echo "<iframe width=\"1280\" height=\"720\" src=\"file://$p?check\"></iframe>"; done
    echo '</body></html>'
  } >"$tmp/harness.html"
  chromium_run --dump-dom "file://$tmp/harness.html" >"$tmp/harness.dom"
  rc=$?
  [ $rc -eq 0 ] && [ -s "$tmp/harness.dom" ] || fail "Chromium" "the harness run failed (exit $rc): $(tail -2 "$tmp/chromium.err")"
  # Chromium's console lines (the pages' console.* output and uncaught errors): shown, and any that says error fails.
  grep -a 'CONSOLE' "$tmp/chromium.err" | sed 's/^[^]]*] /     console: /' | cut -c1-300 >"$tmp/console"
  cat "$tmp/console"
  bad_console=$(grep -a -i -c -E 'error|uncaught|failed' "$tmp/console" || true)
  [ "${bad_console:-0}" -eq 0 ] || fail "console" "$bad_console console line(s) report an error (above)"
  python3 - "$tmp/harness.dom" "$min_robot" "$min_differ" "${pages[@]}" >"$tmp/verdict" <<'EOF'
import html, json, re, sys
dom, min_robot, min_differ, pages = open(sys.argv[1], encoding="utf-8", errors="replace").read(), int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
m = re.search(r'<pre id="results">(.*?)</pre>', dom, re.S)
results = json.loads(html.unescape(m.group(1))) if m else []
for page in pages:
    mine = [r for r in results if r.get("page") == page]
    errors = [r["error"] for r in mine if "error" in r]
    checks = [r["check"] for r in mine if "check" in r]
    if errors:
        print(f"FAIL {page}: {len(errors)} error(s): " + " | ".join(e[:200] for e in errors[:3]))
    elif not checks:
        print(f"FAIL {page}: did not finish loading (no result from its ?check mode)")
    else:
        c = checks[0]
        bad = []
        if min(c["robot_pixels_start"], c["robot_pixels_end"]) < min_robot:
            bad.append(f"robot pixels {c['robot_pixels_start']} at t = 0, {c['robot_pixels_end']} at t = end (expected >= {min_robot})")
        if c["differing_pixels"] < min_differ:
            bad.append(f"t = 0 and t = end differ in {c['differing_pixels']} pixels (expected >= {min_differ})")
        for box in ("obstacles", "path"):
            if c[f"{box}_toggle_pixels"] == 0:
                bad.append(f"the '{box}' check box changes no pixel")
        state = "FAIL" if bad else "ok  "
        print(f"{state} {page}: loaded, no error, {c['width']}x{c['height']} frame, robot {c['robot_pixels_start']} px "
              f"at t = 0 and {c['robot_pixels_end']} px at t = end, {c['differing_pixels']} pixels differ "
              f"(animation {c['duration']:.2f} s); the check boxes change {c['obstacles_toggle_pixels']} (obstacles) and "
              f"{c['path_toggle_pixels']} (path) pixels" + (": " + "; ".join(bad) if bad else ""))
EOF
  cat "$tmp/verdict"
  n=$(grep -c '^FAIL' "$tmp/verdict" || true)
  failures=$((failures + ${n:-0}))
  [ "$(grep -c '^ok' "$tmp/verdict" || true)" -eq ${#pages[@]} ] || [ "${n:-0}" -gt 0 ] || fail "harness" "no verdict"
fi

# 3. Optional screenshots for the docs: t = 0, mid-way, t = end of each page.
if [ -n "$shots" ]; then
  for p in "${pages[@]}"; do
    name=$(basename "$p" .html)
    for t in $times; do
      chromium_run --screenshot="$shots/${name}_t$t.png" "file://$p?t=$t" >/dev/null ||
        fail "$p" "screenshot at t = $t failed"
    done
    if cmp -s "$shots/${name}_t0.png" "$shots/${name}_tend.png"; then fail "$p" "the screenshots at t = 0 and t = end are identical"
    else echo "ok   $p: screenshots $shots/${name}_t{${times// /,}}.png"; fi
  done
fi

echo "check_replay: ${#glbs[@]} glTF files, ${#pages[@]} replay pages, $failures failures"
[ "$failures" -eq 0 ]
