#!/usr/bin/env bash
# stress_determinism.sh — softvs promises bit-identical images for any thread count on every run;
# check it while spin loops keep every core busy, so workers are pre-empted at arbitrary points and
# take and finish their bands in shuffled orders.
#
# Usage: tests/stress_determinism.sh SOFTVS SOURCE_DIR OUT_DIR
#
#   SOFTVS      the softvs binary
#   SOURCE_DIR  the checkout (its scenes/ are rendered)
#   OUT_DIR     emptied at start; keeps hashes.txt (case, threads, run, sha256), the first image of
#               each case and any image that differs from it
#
# Cases: lesson_three_programs and lpbench_sphere at 640x480 (PNG), scenes/models/duck.json at
# 640x480 (PNG; SKIPPED when its ../shared model is absent), and lesson_three_programs with
# --samples 4 at 160x120 to EXR (the float colour buffer). Each PNG case is rendered 20 times with
# each of --threads 1, 2, 3 and 8, runs interleaved, one process per render; the EXR case 5 times
# with each (its process loads OpenImageIO's ~260 libraries, 0.7 s a render). Every image of a case
# must have the same sha256; otherwise each differing one is printed with both hashes and the exit
# status is 1. Every byte counts: softvs writes no time stamp into any format.
set -eu
set -o pipefail

if [ $# -ne 3 ]; then
  echo "usage: $0 SOFTVS SOURCE_DIR OUT_DIR" >&2
  exit 2
fi
softvs=$1
src=$2
out=$3
runs=20
exr_runs=5
thread_counts="1 2 3 8"

[ -x "$softvs" ] || { echo "error: $softvs is not an executable" >&2; exit 2; }
[ -d "$src/scenes" ] || { echo "error: $src/scenes is not a directory" >&2; exit 2; }
case "$out" in
  "" | / ) echo "error: refusing to clean output directory '$out'" >&2; exit 2 ;;
esac
rm -rf -- "$out"
mkdir -p -- "$out"

# Case table, one per line: name|runs|scene|extension|extra render arguments.
cases="lesson_three_programs|$runs|$src/scenes/lesson_three_programs.json|png|--size 640x480
lpbench_sphere|$runs|$src/scenes/lpbench_sphere.json|png|--size 640x480"
skipped=""

# The glTF scenes reference ../shared/models relative to the scene file; a checkout without it
# must still pass, but not silently.
gltf_scene=$src/scenes/models/duck.json
gltf_rel=$(sed -n 's/.*"gltf"[[:space:]]*:[[:space:]]*"\([^"]*\)".*/\1/p' "$gltf_scene" | head -n 1)
gltf_model=$(dirname -- "$gltf_scene")/$gltf_rel
if [ -n "$gltf_rel" ] && [ -f "$gltf_model" ]; then
  cases="$cases
duck|$runs|$gltf_scene|png|--size 640x480"
else
  skipped="duck: SKIPPED, $gltf_scene needs $gltf_model, which is missing"
  echo "$skipped" >&2
fi

cases="$cases
lesson_three_programs_msaa4_exr|$exr_runs|$src/scenes/lesson_three_programs.json|exr|--size 160x120 --samples 4"

image_hash() {
  sha256sum "$1" | cut -d' ' -f1
}

load_pids=""
stop_load() {
  for p in $load_pids; do kill "$p" 2>/dev/null || true; done
  for p in $load_pids; do wait "$p" 2>/dev/null || true; done
  load_pids=""
}
trap stop_load EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ncpu=$(nproc 2>/dev/null || echo 2)
[ "$ncpu" -ge 2 ] || ncpu=2
i=0
while [ "$i" -lt "$ncpu" ]; do
  # Detached from stdout/stderr so ctest does not wait on a pipe held open by a spinner.
  sh -c 'while :; do :; done' </dev/null >/dev/null 2>&1 &
  load_pids="$load_pids $!"
  i=$((i + 1))
done
echo "load: $ncpu spin loops (pids$load_pids)"

declare -A ref_hash ref_label count
case_names=""
while IFS='|' read -r name _ _ _ _; do
  case_names="$case_names $name"
  count[$name]=0
done <<EOF
$cases
EOF

renders=0
failures=0
SECONDS=0
run=1
while [ "$run" -le "$runs" ]; do
  for t in $thread_counts; do
    while IFS='|' read -r name case_runs scene ext extra; do
      [ "$run" -le "$case_runs" ] || continue
      img=$out/${name}_t${t}_r${run}.$ext
      # $extra is split on purpose: it holds several options.
      # shellcheck disable=SC2086
      if ! "$softvs" render "$scene" -o "$img" --threads "$t" --quiet $extra </dev/null; then
        echo "error: render failed: $name threads=$t run=$run" >&2
        exit 1
      fi
      h=$(image_hash "$img")
      echo "$name $t $run $h" >>"$out/hashes.txt"
      renders=$((renders + 1))
      count[$name]=$((count[$name] + 1))
      label="threads=$t run=$run"
      if [ -z "${ref_hash[$name]+set}" ]; then
        ref_hash[$name]=$h
        ref_label[$name]=$label
      elif [ "$h" != "${ref_hash[$name]}" ]; then
        echo "DIFFERS: $name $label sha256 $h, but ${ref_label[$name]} sha256 ${ref_hash[$name]}" >&2
        failures=$((failures + 1))
      else
        rm -f -- "$img"
      fi
    done <<EOF
$cases
EOF
  done
  run=$((run + 1))
done
elapsed=$SECONDS
stop_load

echo "renders: $renders ($runs runs, $exr_runs of the EXR case, x threads {${thread_counts// /,}}) in ${elapsed} s"
status=0
for name in $case_names; do
  distinct=$(awk -v n="$name" '$1 == n { print $4 }' "$out/hashes.txt" | sort -u | wc -l)
  echo "  $name: ${count[$name]} renders, $distinct distinct hash(es), reference ${ref_hash[$name]}"
  [ "$distinct" -eq 1 ] || status=1
done
[ -z "$skipped" ] || echo "  $skipped"
if [ "$failures" -ne 0 ] || [ "$status" -ne 0 ]; then
  echo "FAILED: $failures image(s) differ from their case's first render; kept in $out" >&2
  exit 1
fi
echo "PASSED: every case has 1 distinct hash"
