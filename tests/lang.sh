#!/bin/sh
# tests/lang.sh [BUILD_DIR] - the POV-Ray language pairs (docs/language.md).
#
# Every tests/lang/NAME.pov (written with loops, macros, arrays, declared
# textures and objects, unions) has a twin tests/lang/NAME-flat.pov with the
# same objects written out one by one.  Each is rendered by doftrace with
# depth of field at 160 x 120, 4 samples per pixel, from the same path (the
# EXR header names the scene), and the two files must be bit-identical once
# the render time attribute is zeroed: the same objects, transforms and
# shading to the last bit.  So that the comparison can fail, one flat twin
# with one number changed must differ.  Needs python3.
set -u
B=${1:-build}
DT=$B/bin/doftrace
[ -x "$DT" ] || { echo "lang.sh: $DT not found: build it first" >&2; exit 2; }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/lang.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT INT TERM
# the scenes' own layout, so that camera.inc finds ../../scenes/libdof.inc
mkdir -p "$TMP/tests/lang" "$TMP/scenes"
cp tests/lang/*.inc "$TMP/tests/lang/"
cp scenes/libdof.inc "$TMP/scenes/"
digest() {
    python3 scripts/exr-digest.py "$1"
}
# render FILE: the digest of FILE rendered as $TMP/tests/lang/scene.pov
render() {
    cp "$1" "$TMP/tests/lang/scene.pov"
    if ! "$DT" "$TMP/tests/lang/scene.pov" -o "$TMP/out.exr" -W 160 -H 120 -s 4 -q \
        2> "$TMP/err"; then
        echo "error"
        sed 's/^/    /' "$TMP/err" >&2
        return
    fi
    digest "$TMP/out.exr"
}
pass=0
failed=0
for s in tests/lang/*.pov; do
    case $s in *-flat.pov) continue ;; esac
    flat=${s%.pov}-flat.pov
    name=$(basename "$s" .pov)
    a=$(render "$s")
    b=$(render "$flat")
    if [ "$a" != error ] && [ "$a" = "$b" ]; then
        echo "ok   lang.$name (bit-identical to its flat twin, ${a%"${a#????????????}"})"
        pass=$((pass + 1))
    else
        echo "FAIL lang.$name: $s renders $a, $flat renders $b"
        failed=$((failed + 1))
    fi
done
# the check itself: a flat twin with one card moved by 1/64 m must differ
sed 's/translate <0.5, 0.125, 4>/translate <0.515625, 0.125, 4>/' \
    tests/lang/ladder-array-flat.pov > "$TMP/moved.pov"
if cmp -s "$TMP/moved.pov" tests/lang/ladder-array-flat.pov; then
    echo "FAIL lang.sensitivity: the edit did not apply"; failed=$((failed + 1))
else
    a=$(render tests/lang/ladder-array.pov)
    b=$(render "$TMP/moved.pov")
    if [ "$a" != "$b" ] && [ "$b" != error ]; then
        echo "ok   lang.sensitivity (a card moved by 1/64 m changes the render)"
        pass=$((pass + 1))
    else
        echo "FAIL lang.sensitivity: moving a card left the render unchanged"
        failed=$((failed + 1))
    fi
fi
echo "language pairs: $pass passed, $failed failed"
[ "$failed" -eq 0 ]
