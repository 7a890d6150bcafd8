#!/bin/sh
# Renders every scene in scenes/ (and each variant its header lists) with
# doftrace at its defaults (640 x 480, the scene's samples, uniform sampling,
# seed 0) and prints one line per render: the SHA-256 of the EXR file and the
# render's name.  Two builds whose digests agree render bit-identical images.
#   scripts/render-digest.sh [BUILD_DIR] > digests.txt
set -eu
B=${1:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for s in scenes/*.pov; do
    name=$(basename "$s" .pov)
    "$B/bin/doftrace" "$s" -o "$out/$name.exr" -q
    echo "$(sha256sum < "$out/$name.exr" | cut -c1-64)  $name"
    sed -n 's|^// *variant: *||p' "$s" | while read -r var decls; do
        args=""
        for d in $decls; do args="$args Declare=$d"; done
        # shellcheck disable=SC2086
        "$B/bin/doftrace" "$s" -o "$out/$name@$var.exr" -q $args
        echo "$(sha256sum < "$out/$name@$var.exr" | cut -c1-64)  $name@$var"
    done
done
