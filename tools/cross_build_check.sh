#!/usr/bin/env bash
# cross_build_check.sh — are the images the same whoever compiles softvs, however optimised?
#
# Builds the `softvs` binary four times (GCC and Clang, -O0 and -O2; all with the project's own
# -ffp-contract=off and no fast-math), renders the lesson and lpbench scenes with each of the
# lesson's programs as 8-bit PNG and float EXR with every build and every span-kernel instruction
# set this CPU has (SOFTVS_SPAN_ISA: sse2, avx2, avx512; rasterizer/span_kernel.hpp), and compares
# the SHA-1 of the pixels (`oiiotool --hash`: of the pixel data, not of the file, so that metadata
# cannot differ). Prints one line per image with its hash and whether all runs agree; exits 1 if
# any image differs.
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

isas=(sse2)
grep -qw avx2 /proc/cpuinfo && isas+=(avx2)
grep -qw avx512f /proc/cpuinfo && grep -qw avx512vl /proc/cpuinfo && grep -qw avx512dq /proc/cpuinfo &&
    grep -qw avx512bw /proc/cpuinfo && isas+=(avx512)
echo "== span kernels: ${isas[*]}" >&2

status=0
for scene in lesson_three_programs lesson_nonuniform_sphere lpbench_sphere lpbench_sphere_512 lpbench_torus; do
    for program in lambert_world lambert_wit half_lambert; do
        for ext in png exr; do
            hashes=()
            for name in "${builds[@]}"; do
                for isa in "${isas[@]}"; do
                    out="$work/$name-$isa-$scene-$program.$ext"
                    SOFTVS_SPAN_ISA=$isa "$work/$name/bin/softvs" render "$src/scenes/$scene.json" \
                        --program "$program" -q -o "$out"
                    hashes+=("$(oiiotool --hash --printinfo "$out" | sed -n 's/.*SHA-1: *\([0-9A-Fa-f]*\).*/\1/p')")
                done
            done
            same=yes
            for h in "${hashes[@]}"; do [ "$h" = "${hashes[0]}" ] || same=no; done
            [ "$same" = yes ] || status=1
            printf '%-26s %-14s %-4s %s %s\n' "$scene" "$program" "$ext" "${hashes[0]}" \
                "$([ "$same" = yes ] && echo "identical in ${builds[*]} x ${isas[*]}" || echo "DIFFERENT: ${hashes[*]}")"
        done
    done
done
exit $status
