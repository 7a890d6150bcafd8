#!/bin/sh
# Renders every scene in scenes/ (and each variant its header lists) with
# doftrace at its defaults (640 x 480, the scene's samples, uniform sampling,
# seed 0) and prints one line per render: the SHA-256 of the EXR file with its
# time attributes zeroed (scripts/exr-digest.py: the values that change from run to
# run), and the render's name.  Two builds whose digests agree write
# bit-identical files: the same pixels and the same header.  Needs python3.
#   scripts/render-digest.sh [BUILD_DIR] > digests.txt
set -eu
B=${1:-build}
digest() {
    python3 scripts/exr-digest.py "$1"
}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for s in scenes/*.pov; do
    name=$(basename "$s" .pov)
    "$B/bin/doftrace" "$s" -o "$out/$name.exr" -q
    echo "$(digest "$out/$name.exr")  $name"
    sed -n 's|^// *variant: *||p' "$s" | while read -r var decls; do
        args=""
        for d in $decls; do args="$args Declare=$d"; done
        # shellcheck disable=SC2086
        "$B/bin/doftrace" "$s" -o "$out/$name@$var.exr" -q $args
        echo "$(digest "$out/$name@$var.exr")  $name@$var"
    done
done
