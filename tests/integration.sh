#!/bin/sh
# A renderer of the project's own (tests/minirt.c: right-handed, float
# vectors) built the ways a renderer author would take libdof, each run
# from an empty environment (env -i), each measuring its discs' blur
# against dof_coc_px (0.1 px + 1 %):
#   1. the single-file drop-in alone ($B/dist/dof.h), as C99 and as C++17;
#   2. the installed libdof.so (make install PREFIX=<temp>) through
#      pkg-config and the rpath line of README "Linking"; the same link
#      without the rpath must fail to start (the reason for the line);
#   3. the installed libdof.a: a -static program through pkg-config
#      --static, and libdof's archive by its path in a dynamic program.
# (-lm on the shared links: minirt calls libm itself.)  Then README's drop-in
# example, compiled against the drop-in alone.
set -eu
B=${1:-build}
CC=${CC:-cc}
CXX=${CXX:-c++}
root=$(pwd)
work=$root/$B/tests/integration
rm -rf "$work"
mkdir -p "$work/dropin" "$work/installed"
fail() { echo "integration.sh: $*" >&2; exit 1; }
[ -f "$B/dist/dof.h" ] || fail "no $B/dist/dof.h (make dist)"
WFLAGS="-Wall -Wextra -Werror -O2"
# run NAME: the program from an empty environment; its lines go to the log
run() {
    (cd "$work" && env -i "$1" > "$1.out" 2>&1) || { cat "$work/$1.out" >&2; fail "$1 failed"; }
    sed "s|^|  $(basename "$1"): |" "$work/$1.out"
}

# The drop-in is generated deterministically: again from the same sources,
# the same bytes.
scripts/amalgamate.sh "$work/dof-again.h"
cmp -s "$B/dist/dof.h" "$work/dof-again.h" || fail "$B/dist/dof.h differs from a fresh scripts/amalgamate.sh (stale or not deterministic)"

# 1. nothing but the drop-in and the program in one directory
cp "$B/dist/dof.h" tests/minirt.c "$work/dropin/"
cp tests/minirt.c "$work/dropin/minirt.cpp"
# EXTRA: the flags the library was built with (the sanitizer build's)
# shellcheck disable=SC2086
(cd "$work/dropin" &&
    $CC -std=c99 -pedantic $WFLAGS ${EXTRA:-} -DMINIRT_DROPIN -o minirt-c minirt.c -lm &&
    $CXX -std=c++17 -pedantic $WFLAGS ${EXTRA:-} -DMINIRT_DROPIN -o minirt-cxx minirt.cpp)
run dropin/minirt-c
run dropin/minirt-cxx

# 2. and 3. an installed copy under a non-system prefix
prefix=$work/prefix
MAKEFLAGS= ${MAKE:-make} -s install PREFIX="$prefix" B="$B" > /dev/null
PKG_CONFIG_PATH=$prefix/lib/pkgconfig
export PKG_CONFIG_PATH
unset PKG_CONFIG_SYSROOT_DIR || true
libdir=$(pkg-config --variable=libdir libdof)
[ "$libdir" = "$prefix/lib" ] || fail "pkg-config's libdir is $libdir, not $prefix/lib"
cflags=$(pkg-config --cflags libdof)
libs=$(pkg-config --libs libdof)
static=$(pkg-config --static --libs libdof)
case " $static " in *" -lm "*) ;; *) fail "pkg-config --static --libs libdof lacks -lm: $static" ;; esac
out=$work/installed
# shellcheck disable=SC2086
$CC -std=c99 -pedantic $WFLAGS ${EXTRA:-} $cflags -o "$out/minirt-so" tests/minirt.c $libs -Wl,-rpath,"$libdir" -lm
# shellcheck disable=SC2086
$CC -std=c99 -pedantic $WFLAGS ${EXTRA:-} $cflags -o "$out/minirt-norpath" tests/minirt.c $libs -lm
# Static: the whole program through pkg-config --static and -static (the
# sanitizers' runtimes cannot be linked so: that build skips it), and
# libdof alone by the archive's path.  (-Wl,-Bstatic around pkg-config's
# flags would make libm an archive too, and glibc's libm.a does not link
# into a dynamic program.)
static_whole=yes
case " ${EXTRA:-} " in *-fsanitize*) static_whole=no ;; esac
if [ $static_whole = yes ]; then
    # shellcheck disable=SC2086
    $CC -static -std=c99 -pedantic $WFLAGS $cflags -o "$out/minirt-static" tests/minirt.c $static
    readelf -d "$out/minirt-static" | grep -q NEEDED && fail "minirt-static is not static"
fi
# shellcheck disable=SC2086
$CC -std=c99 -pedantic $WFLAGS ${EXTRA:-} $cflags -o "$out/minirt-archive" tests/minirt.c \
    "$libdir/libdof.a" -lm
# what each one links: the .so by its soname and the run path; the static
# one no libdof at all
needed() { readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' '; }
case " $(needed "$out/minirt-so") " in *" libdof.so.0 "*) ;; *) fail "minirt-so does not need libdof.so.0" ;; esac
readelf -d "$out/minirt-so" | grep -q "R*PATH.*\[$libdir\]" || fail "minirt-so has no run path $libdir"
case " $(needed "$out/minirt-archive") " in *libdof*) fail "minirt-archive needs $(needed "$out/minirt-archive")" ;; esac
if (cd "$work" && env -i installed/minirt-norpath > installed/minirt-norpath.out 2>&1); then
    fail "minirt-norpath started without the rpath line: not the installed .so?"
fi
grep -q "libdof.so.0" "$out/minirt-norpath.out" || { cat "$out/minirt-norpath.out" >&2; fail "minirt-norpath failed for another reason"; }
run installed/minirt-so
[ $static_whole = no ] || run installed/minirt-static
run installed/minirt-archive

# One camera code, however it was linked: every build prints the same.
for b in dropin/minirt-cxx installed/minirt-so installed/minirt-archive; do
    cmp -s "$work/dropin/minirt-c.out" "$work/$b.out" || fail "$b printed other numbers than dropin/minirt-c"
done

# README's drop-in example: the user's lines, the drop-in, nothing else.
awk '$0 == "<!-- example-dropin:begin -->" {f=1; next} $0 == "<!-- example-dropin:end -->" {f=0}
     f && !/^```/' README.md > "$work/dropin/example.c"
[ -s "$work/dropin/example.c" ] || fail "no example-dropin block in README.md"
# shellcheck disable=SC2086
(cd "$work/dropin" && $CC -std=c99 -pedantic $WFLAGS ${EXTRA:-} -o example example.c -lm)
run dropin/example
grep -q "rays ok" "$work/dropin/example.out" || fail "README's drop-in example did not finish"
echo "integration: minirt built from the drop-in (C99, C++17), the installed .so (pkg-config + rpath) and .a (-static with pkg-config --static; the archive by path); blur within 0.1 px + 1 % in each"
