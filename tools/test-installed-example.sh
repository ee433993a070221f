#!/usr/bin/env bash
# test-installed-example.sh BUILD_DIR SCRATCH_DIR — softvs as another project meets it: installs the
# (already built) softvs build in BUILD_DIR into a fresh prefix under SCRATCH_DIR, then configures,
# builds and tests examples/lighting-tests against that prefix alone. Fails on any error, and when
# the example's compile commands reach into the softvs source or build tree: it must compile from the
# installed headers only. The ctest test InstalledPackageExample runs it (tests/CMakeLists.txt).
set -euo pipefail

if [[ $# -ne 2 ]]; then
    echo "usage: $0 BUILD_DIR SCRATCH_DIR" >&2
    exit 2
fi
build=$(realpath "$1")
scratch=$(realpath -m "$2")
source_dir=$(realpath "$(dirname "$0")/..")
example=$source_dir/examples/lighting-tests
prefix=$scratch/prefix
example_build=$scratch/build

# The example is built the way the softvs build was: same compiler, build type and that type's flags
# (the sanitizer presets' -O1 -g1, not CMake's -O2 -g).
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
compiler=$(cache_value CMAKE_CXX_COMPILER)
build_type=$(cache_value CMAKE_BUILD_TYPE)
config=$(echo "${build_type:-Release}" | tr '[:lower:]' '[:upper:]')
config_flags=$(cache_value "CMAKE_CXX_FLAGS_$config")

rm -rf "$scratch"
mkdir -p "$scratch"

echo "== installing $build into $prefix"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log"

echo "== configuring $example against $prefix only"
# No package registry either: the example must find softvs in the prefix, not where it was built.
cmake -S "$example" -B "$example_build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$compiler" \
    -DCMAKE_BUILD_TYPE="${build_type:-Release}" "-DCMAKE_CXX_FLAGS_$config=$config_flags" \
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF

found=$(sed -n 's/^softvs_DIR:PATH=//p' "$example_build/CMakeCache.txt")
if [[ "$found" != "$prefix"/* ]]; then
    echo "FAIL: the example found softvs in '$found', not in $prefix" >&2
    exit 1
fi

# Every include directory of every compile: none in the softvs sources or build tree, except the
# prefix, the example's own folder and its build (the scratch directory may be inside the build).
inside() { [[ "$1" == "$2" || "$1" == "$2"/* ]]; }
allowed_include() {
    inside "$1" "$prefix" || inside "$1" "$example" || inside "$1" "$example_build" ||
        { ! inside "$1" "$source_dir" && ! inside "$1" "$build"; }
}
includes=$(grep -oE -- '(-I|-isystem )[^ "]+' "$example_build/compile_commands.json" |
    sed -E 's/^(-I|-isystem )//' | sort -u)
echo "== include directories of the example:"
echo "$includes" | sed 's/^/   /'
while IFS= read -r dir; do
    [[ -z "$dir" ]] && continue
    if ! allowed_include "$(realpath -m "$dir")"; then
        echo "FAIL: the example compiles with $dir, outside the installed package" >&2
        exit 1
    fi
done <<<"$includes"

echo "== building"
cmake --build "$example_build" -j2

echo "== testing"
ctest --test-dir "$example_build" --output-on-failure -j2
