#!/bin/sh
# The README's three example programs, compiled against a staged `make install`
# through pkg-config, then run: the camera example through `libdof` (dof.h
# alone), the scene example through `libdof-scene` on a scene of scenes/, the
# reconstruction example through `libdof-scene` on a scene it traces itself.
# The README cannot drift from what links.
set -eu
B=${1:-build}
stage=$B/stage
rm -rf "$stage"
MAKEFLAGS= ${MAKE:-make} -s install DESTDIR="$stage" PREFIX=/usr B="$B" >/dev/null
export PKG_CONFIG_PATH="$stage/usr/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$stage"
# build NAME MARKER PKG: the README's block between <!-- MARKER:begin --> and
# <!-- MARKER:end --> into $B/tests/NAME, with PKG's flags.
build() {
    src=$B/tests/$1.c
    awk -v b="<!-- $2:begin -->" -v e="<!-- $2:end -->" \
        '$0 == b {f=1; next} $0 == e {f=0} f && !/^```/' README.md > "$src"
    [ -s "$src" ] || { echo "example.sh: no $2 block found in README.md" >&2; exit 1; }
    flags=$(pkg-config --cflags --libs "$3")
    # EXTRA: the flags the library was built with (the sanitizer build's)
    # shellcheck disable=SC2086
    ${CC:-cc} -std=c99 -pedantic -Wall -Wextra -Werror ${EXTRA:-} -o "$B/tests/$1" "$src" $flags -lm
}
build example example libdof
build example_scene example-scene libdof-scene
build example_reconstruct example-reconstruct libdof-scene
(cd "$B/tests" && LD_LIBRARY_PATH="$OLDPWD/$stage/usr/lib" ./example > example.out)
# The example prints the write-up's vfov and the CoC it predicts; check both,
# the CoC against the thin-lens formula computed here: A f |d - s| / (d s) on
# the film (fixed FOV), A = f/N, times 64 px over the 24 mm film height, for
# f = 50 mm, N = 2, s = 0.5 m, d = 2 m: 5.0 px.
grep -q "vfov 26.9915 deg" "$B/tests/example.out" || { cat "$B/tests/example.out"; echo "example.sh: wrong vfov" >&2; exit 1; }
want=$(awk 'BEGIN { f = 0.05; a = f / 2; s = 0.5; d = 2; printf "%.1f", a * f * (d - s) / (d * s) / 0.024 * 64 }')
grep -q "far sphere blurs by $want px" "$B/tests/example.out" ||
    { cat "$B/tests/example.out"; echo "example.sh: the predicted CoC is not $want px" >&2; exit 1; }
grep -q "^image written" "$B/tests/example.out" || { echo "example.sh: example did not render" >&2; exit 1; }
# The scene example: the disk ladder (its cards, DOF_Samples 64) renders.
LD_LIBRARY_PATH="$stage/usr/lib" "$B/tests/example_scene" scenes/ladder-disk.pov > "$B/tests/example_scene.out"
grep -q " objects, 64 samples per pixel, mean green " "$B/tests/example_scene.out" ||
    { cat "$B/tests/example_scene.out"; echo "example.sh: the scene example did not render" >&2; exit 1; }
# The reconstruction example: its RMSE below half the plain mean's (each
# pixel of the card's 7.1-px blur draws on the samples of about 40 pixels;
# measured 0.0054 against 0.0268).
LD_LIBRARY_PATH="$stage/usr/lib" "$B/tests/example_reconstruct" > "$B/tests/example_reconstruct.out"
awk '/RMSE at 4 spp/ { gsub(",", ""); for (i = 1; i <= NF; i++) { if ($i == "plain") p = $(i + 1); if ($i == "reconstructed") r = $(i + 1) } }
     END { exit !(p > 0 && r > 0 && r < 0.5 * p) }' "$B/tests/example_reconstruct.out" ||
    { cat "$B/tests/example_reconstruct.out"; echo "example.sh: the reconstruction example is not below half the plain mean's RMSE" >&2; exit 1; }
echo "example: README examples built with pkg-config (libdof, libdof-scene) against $stage and ran"
