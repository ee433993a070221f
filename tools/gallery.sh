#!/usr/bin/env bash
# gallery.sh — a contact sheet of every shared glTF model as softvs draws it by default (the
# automatic camera, lambert_wit, no animation): each 200x150 and labelled, 6 across.
# Usage: tools/gallery.sh [MODELS_DIR] [OUT.png]   (defaults: ../shared/models, docs/gallery.png)
# Needs build/bin/softvs (or $SOFTVS) and oiiotool (openimageio-tools, tools/install-deps.sh).
set -euo pipefail
models=${1:-../shared/models}
out=${2:-docs/gallery.png}
softvs=${SOFTVS:-build/bin/softvs}
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tiles=()
for dir in "$models"/*/; do
    name=$(basename "$dir")
    file=$(find "$dir" -maxdepth 1 \( -iname '*.gltf' -o -iname '*.glb' \) | sort | head -n 1)
    [ -n "$file" ] || continue
    "$softvs" render "$file" -o "$tmp/$name.png" --size 200x150 --quiet
    oiiotool "$tmp/$name.png" --text:x=4:y=144:size=12:color=1,1,1:font="$font" "$name" -o "$tmp/$name.png"
    tiles+=("$tmp/$name.png")
done
[ ${#tiles[@]} -gt 0 ] || { echo "gallery.sh: no glTF model under $models" >&2; exit 2; }
oiiotool "${tiles[@]}" --mosaic:pad=2 "6x$(((${#tiles[@]} + 5) / 6))" -o "$out"
echo "$out: ${#tiles[@]} models"
