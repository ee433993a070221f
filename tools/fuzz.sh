#!/bin/sh
# Runs one libFuzzer target of the ASan build (build it first: cmake --preset asan && cmake --build
# --preset asan):
#
#   tools/fuzz.sh TARGET SECONDS [extra libFuzzer arguments]     TARGET: fuzz_scene, fuzz_gltf, ...
#
# The seed corpus is assembled afresh into build-asan/fuzz/corpus/TARGET from the repository
# (tests/bad_input, tests/gltf_cases, scenes, tests/fuzz/seeds) and from ../shared/models (glTF and
# .glb files under 1 MB; external buffers are embedded as data URIs so the models load on their
# own); the inputs libFuzzer finds accumulate in build-asan/fuzz/work/TARGET across runs; crash,
# timeout, leak and out-of-memory reproducers go to build-asan/fuzz/findings/TARGET/. Exits with
# libFuzzer's status: non-zero when it found something.
#
# SOFTVS_FUZZ_BUILD overrides the build directory, SOFTVS_SHARED_DIR the shared folder.
set -eu

if [ $# -lt 2 ]; then
    echo "usage: $0 TARGET SECONDS [extra libFuzzer arguments]" >&2
    exit 2
fi
target=$1
seconds=$2
shift 2

root=$(cd "$(dirname "$0")/.." && pwd)
build=${SOFTVS_FUZZ_BUILD:-$root/build-asan}
shared=${SOFTVS_SHARED_DIR:-$root/../shared}
bin=$build/bin/$target
if [ ! -x "$bin" ]; then
    echo "fuzz.sh: $bin is not built (cmake --preset asan && cmake --build --preset asan)" >&2
    exit 2
fi

corpus=$build/fuzz/corpus/$target
work=$build/fuzz/work/$target
findings=$build/fuzz/findings/$target
log=$build/fuzz/logs/$target.log
rm -rf "$corpus"
mkdir -p "$corpus" "$work" "$findings" "$(dirname "$log")"

count() { find "$1" -type f | wc -l; }

# seed DIR PREFIX FILE...: copies each existing FILE as DIR/PREFIX-NAME.
seed() {
    dir=$1 prefix=$2
    shift 2
    for f in "$@"; do
        [ -f "$f" ] && cp "$f" "$dir/$prefix-$(basename "$f")"
    done
    return 0
}

# The glTF target reads one kind byte before the file: even for .gltf, odd for .glb.
gltf_seed() {
    case $1 in
        *.glb | *.GLB) printf '\001' > "$corpus/$2" ;;
        *) printf '\000' > "$corpus/$2" ;;
    esac
    cat "$1" >> "$corpus/$2"
}

shared_models() {
    if [ ! -d "$shared/models" ]; then
        echo "fuzz.sh: SKIPPED the shared models: $shared/models does not exist; the seed corpus has only" \
             "the repository's files" >&2
        return 0
    fi
    # Self-contained copies in a scratch directory (never in the repository), under 1 MB each.
    models=$build/fuzz/shared-models
    rm -rf "$models"
    mkdir -p "$models"
    python3 - "$shared/models" "$models" <<'EOF'
import base64, json, os, sys, urllib.parse
src, out = sys.argv[1], sys.argv[2]
limit = 1 << 20
for top, _, files in sorted(os.walk(src, followlinks=True)):
    for name in sorted(files):
        path = os.path.join(top, name)
        ext = os.path.splitext(name)[1].lower()
        if ext not in (".gltf", ".glb") or os.path.getsize(path) >= limit:
            continue
        data = open(path, "rb").read()
        if ext == ".gltf":
            try:
                doc = json.loads(data)
                for b in doc.get("buffers", []):
                    uri = b.get("uri", "")
                    if uri and not uri.startswith("data:"):
                        raw = open(os.path.join(top, urllib.parse.unquote(uri)), "rb").read()
                        b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(raw).decode()
                embedded = json.dumps(doc).encode()
                if len(embedded) < limit:
                    data = embedded
            except (OSError, ValueError):
                pass  # kept as it is: a model that does not load is still a seed
        rel = os.path.relpath(path, src).replace(os.sep, "-")
        open(os.path.join(out, rel), "wb").write(data)
EOF
}

dict=
case $target in
    fuzz_scene)
        dict=$root/tests/fuzz/json.dict
        seed "$corpus" scenes "$root"/scenes/*.json
        seed "$corpus" models "$root"/scenes/models/*.json
        seed "$corpus" bad_input "$root"/tests/bad_input/*.json
        seed "$corpus" seeds "$root"/tests/fuzz/seeds/scene/*
        ;;
    fuzz_gltf)
        dict=$root/tests/fuzz/gltf.dict
        for f in "$root"/tests/bad_input/*.gltf "$root"/tests/bad_input/*.glb "$root"/tests/gltf_cases/*.gltf \
                 "$root"/tests/gltf_cases/*.glb "$root"/tests/fuzz/seeds/gltf/*; do
            [ -f "$f" ] && gltf_seed "$f" "$(basename "$(dirname "$f")")-$(basename "$f")"
        done
        shared_models
        if [ -d "${models:-}" ]; then
            for f in "$models"/*; do
                [ -f "$f" ] && gltf_seed "$f" "shared-$(basename "$f")"
            done
        fi
        ;;
    fuzz_raster)
        seed "$corpus" seeds "$root"/tests/fuzz/seeds/raster/*
        ;;
    fuzz_cli)
        dict=$root/tests/fuzz/cli.dict
        seed "$corpus" seeds "$root"/tests/fuzz/seeds/cli/*
        ;;
    *)
        echo "fuzz.sh: no seed corpus is defined for $target" >&2
        ;;
esac
echo "fuzz.sh: $target: $(count "$corpus") seeds, $(count "$work") inputs in the working corpus," \
     "$seconds s"

: "${ASAN_OPTIONS:=detect_leaks=1:abort_on_error=1}"
: "${UBSAN_OPTIONS:=print_stacktrace=1:halt_on_error=1}"
export ASAN_OPTIONS UBSAN_OPTIONS

# From the source tree: the command-line target checks that the files it is given exist.
cd "$root"
status=0
"$bin" -max_total_time="$seconds" ${dict:+-dict="$dict"} -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$@" "$work" "$corpus" > "$log" 2>&1 || status=$?

# The log's head (what was loaded) and, on a finding, the report; then the totals.
if [ "$status" -ne 0 ]; then
    cat "$log" >&2
    echo "fuzz.sh: $target FOUND SOMETHING (exit $status): reproducer in $findings/, log in $log" >&2
fi
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
[ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -n 1)  # -fork=N
echo "fuzz.sh: $target: ${execs:-unknown} executions in $seconds s; $(count "$work") inputs in $work;" \
     "log $log"
exit "$status"
