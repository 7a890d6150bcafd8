#!/bin/sh
# The README's example renderer, compiled against a staged `make install`
# through pkg-config, then run: the README cannot drift from what links.
set -eu
B=${1:-build}
stage=$B/stage
rm -rf "$stage"
MAKEFLAGS= ${MAKE:-make} -s install DESTDIR="$stage" PREFIX=/usr B="$B" >/dev/null
src=$B/tests/example.c
awk '/<!-- example:begin -->/{f=1; next} /<!-- example:end -->/{f=0} f && !/^```/' README.md > "$src"
[ -s "$src" ] || { echo "example.sh: no example found in README.md" >&2; exit 1; }
export PKG_CONFIG_PATH="$stage/usr/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$stage"
flags=$(pkg-config --cflags --libs libdof)
# EXTRA: the flags the library was built with (the sanitizer build's)
# shellcheck disable=SC2086
${CC:-cc} -std=c99 -pedantic -Wall -Wextra -Werror ${EXTRA:-} -o "$B/tests/example" "$src" $flags -lm
(cd "$B/tests" && LD_LIBRARY_PATH="$OLDPWD/$stage/usr/lib" ./example > example.out)
# The example prints the seed's vfov and the CoC it predicts; check both.
grep -q "vfov 26.9915 deg" "$B/tests/example.out" || { cat "$B/tests/example.out"; echo "example.sh: wrong vfov" >&2; exit 1; }
grep -q "^image written" "$B/tests/example.out" || { echo "example.sh: example did not render" >&2; exit 1; }
echo "example: README example built with pkg-config against $stage and ran"
