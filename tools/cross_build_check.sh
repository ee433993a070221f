#!/usr/bin/env bash
# cross_build_check.sh — are the images the same whoever compiles softvs, however optimised?
#
# Builds the `softvs` binary four times (GCC and Clang, -O0 and -O2; all with the project's own
# -ffp-contract=off and no fast-math), renders the lesson and lpbench scenes with each of the
# lesson's programs as 8-bit PNG and float EXR with every build, and compares the SHA-1 of the
# pixels (`oiiotool --hash`: of the pixel data, not of the file, so that metadata cannot differ). Prints one line per image with its hash and whether all builds agree; exits 1
# if any image differs.
#
#   tools/cross_build_check.sh [WORK_DIR]      (default /tmp/softvs-cross; about 10 min on 2 cores)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-/tmp/softvs-cross}
mkdir -p "$work"
builds=()
for compiler in gcc clang; do
    for opt in O0 O2; do
        name=$compiler-$opt
        cxx=$([ "$compiler" = gcc ] && echo g++ || echo clang++)
        echo "== building $name" >&2
        cmake -S "$src" -B "$work/$name" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER="$cxx" \
            -DCMAKE_CXX_FLAGS="-$opt" -DBUILD_TESTING=OFF >"$work/$name.configure.log" 2>&1
        cmake --build "$work/$name" --target softvs -j2 >"$work/$name.build.log" 2>&1 ||
            { echo "build $name failed, see $work/$name.build.log" >&2; exit 1; }
        builds+=("$name")
    done
done

status=0
for scene in lesson_three_programs lesson_nonuniform_sphere lpbench_sphere lpbench_torus; do
    for program in lambert_world lambert_wit half_lambert; do
        for ext in png exr; do
            hashes=()
            for name in "${builds[@]}"; do
                out="$work/$name-$scene-$program.$ext"
                "$work/$name/bin/softvs" render "$src/scenes/$scene.json" --program "$program" -q -o "$out"
                hashes+=("$(oiiotool --hash --printinfo "$out" | sed -n 's/.*SHA-1: *\([0-9A-Fa-f]*\).*/\1/p')")
            done
            same=yes
            for h in "${hashes[@]}"; do [ "$h" = "${hashes[0]}" ] || same=no; done
            [ "$same" = yes ] || status=1
            printf '%-26s %-14s %-4s %s %s\n' "$scene" "$program" "$ext" "${hashes[0]}" \
                "$([ "$same" = yes ] && echo "identical in ${builds[*]}" || echo "DIFFERENT: ${hashes[*]}")"
        done
    done
done
exit $status
