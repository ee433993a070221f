#!/usr/bin/env bash
# compare_llvmpipe.sh — time softvs and Mesa's llvmpipe side by side, on this machine, in one run.
#
# Usage: tools/compare_llvmpipe.sh [--rounds N] [--workloads LIST] [--threads LIST] [--frames F]
#                                  [--softvs PATH] [--help]
#
#   --rounds N        N separate processes per renderer and configuration (default 3)
#   --workloads LIST  comma separated, from a,b,c,d,e,s,startup (default: all of them)
#   --threads LIST    thread counts of the frame workloads (default 1,2)
#   --frames F        timed frames per process for every workload (default: per workload, below)
#   --softvs PATH     the softvs binary (default: build/bin/softvs of this checkout)
#   --help            print this text and exit
#
# Environment:
#   SOFTVS_SHARED_DIR   the shared folder holding anchors/llvmpipe
#                       (default: the `shared` folder beside the checkout, "$(dirname "$0")/../../shared")
#
# What it does:
#   * copies $SOFTVS_SHARED_DIR/anchors/llvmpipe to a temporary directory and builds lpbench there
#     with `make` (the temporary directory is removed on exit);
#   * the workloads of `softvs bench` (its --help lists them), each with every thread count:
#       a  sphere 64x32, 1920x1080             lpbench --seg 64,32 --size 1920x1080            30 frames
#       b  1,032,192 triangles, 1920x1080      lpbench --seg 128,64 --grid 8 --size 1920x1080  15 frames
#       c  16 fill quads b2f, 1920x1080        lpbench --mesh quads --layers 16 --order b2f    15 frames
#       d  sphere 64x32, 640x480               lpbench --seg 64,32 --size 640x480              60 frames
#       e  sphere 64x32, 3840x2160             lpbench --seg 64,32 --size 3840x2160            15 frames
#       s  sphere 512x256 (261,120 small triangles), 640x480
#                                              lpbench --seg 512,256 --size 640x480            15 frames
#     softvs:   softvs bench --workload W --threads T --frames F
#     llvmpipe: lpbench ARGS --frames F, with LP_NUM_THREADS=0 for 1 thread (everything in the calling
#               thread: the fair single-core reference) and LP_NUM_THREADS=T for T > 1;
#     both: 2 untimed warm-up frames, then F timed; a frame is clear + all draws + finish (glFinish);
#     both 1-thread runs pinned to the same CPU (taskset -c: the last this script may run on), since
#     the vCPUs of a VM can differ in speed (this one's two by up to 1.45x in the same minute) and an
#     unpinned run would land on either;
#     the process's median frame time is its CSV column ms_per_frame_median. The two CSV lines must
#     agree on mesh, tris, width and height (else the workloads differ: exit 1);
#   * startup: the whole process, start to a 640x480 PNG written, wall clock, 2 threads:
#     `lpbench --size 640x480 --frames 1 --png F` (3 frames: 2 warm-up + 1) with LP_NUM_THREADS=2
#     against `softvs render scenes/lpbench_sphere.json -o F.png --threads 2` (1 frame);
#   * the N rounds are interleaved round-robin over all configurations and both renderers (which
#     renderer goes first alternates from round to round); each cell is the median of the N
#     per-process medians, with their min..max when N > 1.
#
# Output (stdout): one line with CPU model, nproc, date, git commit and the command, then a Markdown
# table: workload | threads | llvmpipe ms | softvs ms | softvs/llvmpipe (< 1: softvs is faster).
# Progress and diagnostics go to stderr. Needs the Debian packages listed in NEEDED_PKGS below
# (exit 2 with the apt-get command if any is missing) and /usr/bin/python3. softvs must already be
# built (e.g. `cmake --build build -j2 --target softvs`).
set -euo pipefail

usage() { sed -n '2,/^set -euo pipefail/{/^set -euo pipefail/d;s/^# \{0,1\}//;p}' "$0"; }
die() { echo "error: $*" >&2; exit 1; }

COMMAND="$0${*:+ $*}"
ROUNDS=3 WORKLOADS=a,b,c,d,e,s,startup THREAD_LIST=1,2 FRAMES="" SOFTVS=""
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds|--workloads|--threads|--frames|--softvs)
      [ $# -ge 2 ] || die "$1 needs a value"
      case "$1" in
        --rounds) ROUNDS="$2" ;; --workloads) WORKLOADS="$2" ;; --threads) THREAD_LIST="$2" ;;
        --frames) FRAMES="$2" ;; --softvs) SOFTVS="$2" ;;
      esac
      shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
positive() { case "$2" in ''|*[!0-9]*|0*) die "$1 must be a positive integer, got '$2'" ;; esac; }
positive --rounds "$ROUNDS"
[ -z "$FRAMES" ] || positive --frames "$FRAMES"
IFS=, read -r -a THREADS <<<"$THREAD_LIST"
[ ${#THREADS[@]} -gt 0 ] || die "--threads needs at least one count"
for t in "${THREADS[@]}"; do positive --threads "$t"; done
IFS=, read -r -a CHOSEN <<<"$WORKLOADS"
for w in "${CHOSEN[@]}"; do
  case "$w" in a|b|c|d|e|s|startup) ;; *) die "--workloads: unknown workload '$w' (a,b,c,d,e,s,startup)" ;; esac
done

SCRIPT_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$SCRIPT_DIR/.." && pwd)"
SHARED="${SOFTVS_SHARED_DIR:-$SCRIPT_DIR/../../shared}"
LP_SRC="$SHARED/anchors/llvmpipe"
SOFTVS="${SOFTVS:-$REPO/build/bin/softvs}"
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
if [ ! -f "$LP_SRC/lpbench.cpp" ] || [ ! -f "$LP_SRC/Makefile" ]; then
  die "no lpbench sources in '$LP_SRC' (set SOFTVS_SHARED_DIR)"
fi
[ -x "$SOFTVS" ] || die "'$SOFTVS' not found; build it with: cmake --build '$REPO/build' -j2 --target softvs"
"$SOFTVS" bench --help >/dev/null 2>&1 || die "'$SOFTVS' has no 'bench' subcommand; rebuild it"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

# ---- build lpbench in the temp dir ---------------------------------------------------------
cp -r "$LP_SRC" "$tmp/llvmpipe"
chmod -R u+w "$tmp/llvmpipe"
rm -f "$tmp/llvmpipe/lpbench" "$tmp/llvmpipe/f32diff"   # never reuse a copied binary
echo "building lpbench in $tmp/llvmpipe ..." >&2
if ! make -C "$tmp/llvmpipe" >"$tmp/make.log" 2>&1; then
  cat "$tmp/make.log" >&2; die "building lpbench failed"
fi
LPBENCH="$tmp/llvmpipe/lpbench"

# ---- the workloads -------------------------------------------------------------------------
lpbench_args() {  # workload -> lpbench arguments of the same frame
  case "$1" in
    a) echo "--mesh sphere --seg 64,32 --size 1920x1080" ;;
    b) echo "--mesh sphere --seg 128,64 --grid 8 --size 1920x1080" ;;
    c) echo "--mesh quads --layers 16 --order b2f --size 1920x1080" ;;
    d) echo "--mesh sphere --seg 64,32 --size 640x480" ;;
    e) echo "--mesh sphere --seg 64,32 --size 3840x2160" ;;
    s) echo "--mesh sphere --seg 512,256 --size 640x480" ;;
  esac
}
default_frames() { case "$1" in a) echo 30 ;; d) echo 60 ;; *) echo 15 ;; esac; }

CONFIGS=()                                    # "workload threads"
for w in "${CHOSEN[@]}"; do
  if [ "$w" = startup ]; then CONFIGS+=("startup 2"); continue; fi
  for t in "${THREADS[@]}"; do CONFIGS+=("$w $t"); done
done

# ---- one process each; print "ms mesh tris width height" -----------------------------------
# The CSV line's fields: 3 mesh, 4 tris, 5 width, 6 height, 8 ms_per_frame_median.
csv_fields() { awk -F, -v want="$1" '$1 == want { print $8, $3, $4, $5, $6; found = 1 } END { exit !found }'; }

# The command prefix that pins a 1-thread run (see above); nothing for more threads.
PIN_CPU="$(taskset -cp $$ | sed 's/.*[,: -]//')"
pinned() {  # threads
  if [ "$1" = 1 ]; then echo "taskset -c $PIN_CPU"; fi
}

run_softvs() {  # workload threads
  local out frames="${FRAMES:-$(default_frames "$1")}"
  # shellcheck disable=SC2046  # the prefix is words
  out="$($(pinned "$2") "$SOFTVS" bench --scenes "$REPO/scenes" --workload "$1" --threads "$2" --frames "$frames" \
          2>"$tmp/err.log")" || { cat "$tmp/err.log" >&2; die "softvs bench failed ($*)"; }
  csv_fields softvs <<<"$out" || { printf '%s\n' "$out" >&2; die "no softvs CSV line ($*)"; }
}

run_llvmpipe() {  # workload threads
  local out frames="${FRAMES:-$(default_frames "$1")}" lp="$2"
  [ "$2" = 1 ] && lp=0
  # shellcheck disable=SC2046  # the arguments are words
  out="$($(pinned "$2") env -u GALLIUM_DRIVER LP_NUM_THREADS="$lp" "$LPBENCH" $(lpbench_args "$1") --frames "$frames" \
          2>"$tmp/err.log")" || { cat "$tmp/err.log" >&2; die "lpbench failed ($*)"; }
  csv_fields llvmpipe <<<"$out" || { printf '%s\n' "$out" >&2; die "no llvmpipe CSV line ($*)"; }
}

now_ms() { local t="${EPOCHREALTIME/[.,]/}"; echo "$((t / 1000)).$(printf '%03d' $((t % 1000)))"; }

startup() {  # renderer -> "ms - - - -": wall time of the whole process, start to the PNG written
  local png="$tmp/startup_$1.png" t0 t1
  rm -f "$png"
  t0="$(now_ms)"
  if [ "$1" = softvs ]; then
    "$SOFTVS" render "$REPO/scenes/lpbench_sphere.json" -o "$png" --threads 2 2>"$tmp/err.log" >/dev/null
  else
    env -u GALLIUM_DRIVER LP_NUM_THREADS=2 "$LPBENCH" --size 640x480 --frames 1 --png "$png" \
      2>"$tmp/err.log" >/dev/null
  fi || { cat "$tmp/err.log" >&2; die "$1 start-up run failed"; }
  t1="$(now_ms)"
  [ -s "$png" ] || die "$1 wrote no $png"
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f - - - -\n", b - a }'
}

# ---- interleaved rounds --------------------------------------------------------------------
RESULTS="$tmp/results.tsv"
: >"$RESULTS"
start=$SECONDS
for ((r = 1; r <= ROUNDS; r++)); do
  if ((r % 2)); then order=(softvs llvmpipe); else order=(llvmpipe softvs); fi
  for c in "${CONFIGS[@]}"; do
    read -r w t <<<"$c"
    for rend in "${order[@]}"; do
      if [ "$w" = startup ]; then fields="$(startup "$rend")"; else fields="$(run_"$rend" "$w" "$t")"; fi
      read -r ms mesh tris width height <<<"$fields"
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$w" "$t" "$rend" "$ms" "$mesh" "$tris" "$width" "$height" \
        >>"$RESULTS"
      shape="$mesh $tris ${width}x$height"
      [ "$mesh" = - ] && shape="whole process"
      printf '[round %d/%d] %-7s threads %s %-8s %9s ms  %s\n' "$r" "$ROUNDS" "$w" "$t" "$rend" "$ms" "$shape" >&2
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
echo "CPU: $cpu · nproc: $(nproc) · date: $(date -u '+%Y-%m-%d %H:%M UTC') · softvs commit: $commit · command: $COMMAND"
echo

"$PY" - "$RESULTS" "$ROUNDS" <<'EOF'
import sys
from statistics import median

path, rounds = sys.argv[1], int(sys.argv[2])
LABELS = {
    "a": "(a) sphere 64×32, 1920×1080", "b": "(b) 1,032,192 triangles (8×8 spheres 128×64), 1920×1080",
    "c": "(c) 16 fill quads back to front, 1920×1080", "d": "(d) sphere 64×32, 640×480",
    "e": "(e) sphere 64×32, 3840×2160", "s": "(s) sphere 512×256, 261,120 small triangles, 640×480",
    "startup": "start-up: process start to a 640×480 PNG written",
}
cells, order, shapes = {}, [], {}
with open(path) as f:
    for line in f:
        w, t, rend, ms, *shape = line.rstrip("\n").split("\t")
        if (w, t) not in cells:
            cells[(w, t)] = {"softvs": [], "llvmpipe": []}
            order.append((w, t))
        cells[(w, t)][rend].append(float(ms))
        shapes.setdefault((w, t), {}).setdefault(rend, set()).add(tuple(shape))
for key, by in shapes.items():  # both renderers must have drawn the same workload
    if by["softvs"] != by["llvmpipe"]:
        sys.exit(f"error: {key[0]}: softvs drew {sorted(by['softvs'])}, llvmpipe {sorted(by['llvmpipe'])} "
                 "(mesh, tris, width, height)")

def cell(v):
    fmt = (lambda x: f"{x:.0f}") if median(v) >= 100 else (lambda x: f"{x:.2f}")
    return fmt(median(v)) + (f" ({fmt(min(v))}..{fmt(max(v))})" if rounds > 1 else "")

print("| workload | threads | llvmpipe ms | softvs ms | softvs/llvmpipe |")
print("|---|---:|---:|---:|---:|")
for w, t in order:
    s, l = cells[(w, t)]["softvs"], cells[(w, t)]["llvmpipe"]
    print(f"| {LABELS[w]} | {t} | {cell(l)} | {cell(s)} | {median(s) / median(l):.2f} |")
EOF
