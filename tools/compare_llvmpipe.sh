#!/usr/bin/env bash
# compare_llvmpipe.sh — time softvs and Mesa's llvmpipe side by side, on this machine, in one run.
#
# Usage: tools/compare_llvmpipe.sh [--rounds N] [--help]
#
#   --rounds N   run every configuration as N separate processes per renderer (default 3)
#   --help       print this text and exit
#
# Environment:
#   SOFTVS_SHARED_DIR   the shared folder holding anchors/llvmpipe
#                       (default: the `shared` folder beside the checkout, "$(dirname "$0")/../../shared")
#
# What it does:
#   * copies $SOFTVS_SHARED_DIR/anchors/llvmpipe to a temporary directory and builds lpbench there
#     with `make` (the temporary directory is removed on exit);
#   * configurations: sphere 640x480, sphere 1920x1080, torus 1920x1080 (64x32 segments), and grid8
#     1920x1080 (1,032,192 triangles: 8x8 spheres of 128x64; softvs: scenes/stress_1m.json) (the scenes of
#     anchors/llvmpipe/README.md), each with 1 thread and with all cores ($(nproc));
#   * softvs:   build/bin/softvs render scenes/lpbench_<mesh>.json --stats --frames 31 --threads T --size WxH
#               (1 warm-up + 30 timed frames; "frame ms median" line);
#     llvmpipe: lpbench --mesh <mesh> --seg 64,32 --size WxH --frames 30 (2 warm-up + 30 timed frames;
#               CSV column ms_per_frame_median), with LP_NUM_THREADS=0 for 1 thread (everything in the
#               calling thread) and LP_NUM_THREADS unset for all cores;
#     a frame is clear + draws in both;
#   * the N rounds are interleaved round-robin over all configurations and both renderers (which
#     renderer goes first alternates from round to round); each cell reports the median of the N
#     per-process medians and their min..max.
#
# Output (stdout): one line with CPU model, nproc, date and git commit, then a Markdown table.
# Progress and diagnostics go to stderr.  Needs the Debian packages listed in NEEDED_PKGS below
# (exit 2 with the apt-get command if any is missing) and /usr/bin/python3.
# softvs must already be built (cmake build dir `build`, e.g. `make -C build -j2 softvs`).
set -euo pipefail

usage() { sed -n '2,/^set -euo pipefail/{/^set -euo pipefail/d;s/^# \{0,1\}//;p}' "$0"; }

ROUNDS=3
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) [ $# -ge 2 ] || { echo "error: --rounds needs a value" >&2; exit 1; }
              ROUNDS="$2"; shift 2 ;;
    --rounds=*) ROUNDS="${1#--rounds=}"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "error: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
done
case "$ROUNDS" in ''|*[!0-9]*) echo "error: --rounds must be a positive integer" >&2; exit 1 ;; esac
[ "$ROUNDS" -ge 1 ] || { echo "error: --rounds must be >= 1" >&2; exit 1; }

SCRIPT_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$SCRIPT_DIR/.." && pwd)"
SHARED="${SOFTVS_SHARED_DIR:-$SCRIPT_DIR/../../shared}"
LP_SRC="$SHARED/anchors/llvmpipe"
SOFTVS="$REPO/build/bin/softvs"
PY=/usr/bin/python3

# ---- prerequisites -------------------------------------------------------------------------
NEEDED_PKGS=(g++ make libegl-dev libgl1-mesa-dev libosmesa6-dev libglm-dev libstb-dev
             libegl-mesa0 libgl1-mesa-dri libosmesa6)
missing=()
for p in "${NEEDED_PKGS[@]}"; do
  dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed' || missing+=("$p")
done
[ -x "$PY" ] || missing+=(python3)
if [ ${#missing[@]} -gt 0 ]; then
  echo "error: missing packages: ${missing[*]}" >&2
  echo "install them with (as root):" >&2
  echo "  apt-get update && apt-get install -y ${missing[*]}" >&2
  exit 2
fi
[ -f "$LP_SRC/lpbench.cpp" ] && [ -f "$LP_SRC/Makefile" ] || {
  echo "error: no lpbench sources in '$LP_SRC' (set SOFTVS_SHARED_DIR)" >&2; exit 1; }
[ -x "$SOFTVS" ] || {
  echo "error: '$SOFTVS' not found; build it with: make -C '$REPO/build' -j2 softvs" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

# ---- build lpbench in the temp dir ---------------------------------------------------------
cp -r "$LP_SRC" "$tmp/llvmpipe"
rm -f "$tmp/llvmpipe/lpbench" "$tmp/llvmpipe/f32diff"   # never reuse a copied binary
echo "building lpbench in $tmp/llvmpipe ..." >&2
if ! make -C "$tmp/llvmpipe" >"$tmp/make.log" 2>&1; then
  cat "$tmp/make.log" >&2; echo "error: building lpbench failed" >&2; exit 1
fi
LPBENCH="$tmp/llvmpipe/lpbench"

NPROC="$(nproc)"
THREADS=(1)
[ "$NPROC" -gt 1 ] && THREADS+=("$NPROC")
CONFIGS=()                                    # "mesh size threads"
for t in "${THREADS[@]}"; do
  for ms in "sphere 640x480" "sphere 1920x1080" "torus 1920x1080" "grid8 1920x1080"; do CONFIGS+=("$ms $t"); done
done

# ---- one process each; print its median frame time in ms -----------------------------------
run_softvs() {  # mesh size threads
  local out scene="$REPO/scenes/lpbench_$1.json" frames=31
  # grid8: lpbench's 1M-triangle scene (64 spheres of 128x64) is softvs's scenes/stress_1m.json.
  [ "$1" = grid8 ] && scene="$REPO/scenes/stress_1m.json" frames=11
  out="$("$SOFTVS" render "$scene" -o "$tmp/x.png" --stats --frames "$frames" \
          --threads "$3" --size "$2" 2>"$tmp/err.log")" || {
    cat "$tmp/err.log" >&2; echo "error: softvs failed ($*)" >&2; return 1; }
  awk '/^frame ms median/ { print $4; found = 1 } END { exit !found }' <<<"$out" || {
    printf '%s\n' "$out" >&2; echo "error: no 'frame ms median' line from softvs ($*)" >&2; return 1; }
}

run_llvmpipe() {  # mesh size threads
  local out
  local -a envs=(env -u LP_NUM_THREADS -u GALLIUM_DRIVER)
  [ "$3" = 1 ] && envs+=(LP_NUM_THREADS=0)
  local -a mesh=(--mesh "$1" --seg 64,32 --frames 30)
  [ "$1" = grid8 ] && mesh=(--mesh sphere --seg 128,64 --grid 8 --frames 10)
  out="$("${envs[@]}" "$LPBENCH" "${mesh[@]}" --size "$2" --header \
          2>"$tmp/err.log")" || {
    cat "$tmp/err.log" >&2; echo "error: lpbench failed ($*)" >&2; return 1; }
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "ms_per_frame_median") m = i;
                                                if ($i == "driver") d = i }; next }
           NR == 2 && m { if ($d != "llvmpipe") { print "driver is " $d > "/dev/stderr"; exit 1 }
                          print $m; found = 1 }
           END { exit !found }' <<<"$out" || {
    printf '%s\n' "$out" >&2; echo "error: no llvmpipe CSV line from lpbench ($*)" >&2; return 1; }
}

# ---- interleaved rounds --------------------------------------------------------------------
RESULTS="$tmp/results.tsv"
: >"$RESULTS"
start=$SECONDS
for ((r = 1; r <= ROUNDS; r++)); do
  if ((r % 2)); then order=(softvs llvmpipe); else order=(llvmpipe softvs); fi
  for c in "${CONFIGS[@]}"; do
    read -r mesh size t <<<"$c"
    for rend in "${order[@]}"; do
      ms="$(run_"$rend" "$mesh" "$size" "$t")"
      printf '%s\t%s\t%s\t%s\t%s\n' "$mesh" "$size" "$t" "$rend" "$ms" >>"$RESULTS"
      printf '[round %d/%d] %-6s %-9s threads %-3s %-8s %8.3f ms\n' \
             "$r" "$ROUNDS" "$mesh" "$size" "$t" "$rend" "$ms" >&2
    done
  done
done
echo "measured in $((SECONDS - start)) s" >&2

# ---- report --------------------------------------------------------------------------------
cpu="$(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo)"
[ -n "$cpu" ] || cpu="unknown CPU"
commit="$(git -C "$REPO" rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ "$commit" != unknown ] && [ -n "$(git -C "$REPO" status --porcelain --untracked-files=no 2>/dev/null)" ]; then
  commit="$commit (working tree modified)"
fi
echo "CPU: $cpu · nproc: $NPROC · date: $(date -u '+%Y-%m-%d %H:%M UTC') · softvs commit: $commit · rounds: $ROUNDS"
echo

"$PY" - "$RESULTS" "$NPROC" <<'EOF'
import sys
from statistics import median

path, nproc = sys.argv[1], sys.argv[2]
cells, order = {}, []
with open(path) as f:
    for line in f:
        mesh, size, t, rend, ms = line.rstrip("\n").split("\t")
        key = (mesh, size, t)
        if key not in cells:
            cells[key] = {"softvs": [], "llvmpipe": []}
            order.append(key)
        cells[key][rend].append(float(ms))

def cell(v):
    return f"{median(v):.2f} ({min(v):.2f}..{max(v):.2f})"

print("| scene | size | threads | softvs ms (median, range) | llvmpipe ms (median, range) "
      "| llvmpipe/softvs (>1: softvs faster) |")
print("|---|---|---:|---:|---:|---:|")
for mesh, size, t in order:
    s, l = cells[(mesh, size, t)]["softvs"], cells[(mesh, size, t)]["llvmpipe"]
    label = t if t == "1" else f"{t} (all)"
    print(f"| {mesh} | {size} | {label} | {cell(s)} | {cell(l)} | {median(l) / median(s):.2f} |")
EOF
