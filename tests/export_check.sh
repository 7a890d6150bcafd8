#!/bin/sh
# povcompare export and the installed tools.
#  - every ladder: the JSON read back and written again gives the same text;
#    libdof's camera renders the ladder from the JSON alone
#    (tests/json_render.cpp: lens and pose from the JSON, cards as emissive
#    quads) and `povcompare measure` reads it against the original scene
#    within the accuracy promise (its default verdict);
#  - the renderer exports, as far as the tools here check them: the Cycles
#    script compiles (python3 -m py_compile), the Mitsuba XML parses, the
#    pbrt file tokenises with balanced brackets and blocks; pbrt and Mitsuba
#    refuse a polygon aperture (exit 2) with a sentence;
#  - make install into a temporary PREFIX: a ladder copied elsewhere renders
#    and exports with the installed tools and no -L (libdof.inc from
#    PREFIX/share/libdof), and make uninstall leaves no file behind.
# Usage: tests/export_check.sh BUILD_DIR
set -u
B=${1:-build}
PC=$B/bin/povcompare
JR=$B/tests/json_render
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
pass=0
fail=0
check() { # name, status
    if [ "$2" -eq 0 ]; then pass=$((pass + 1)); echo "PASS $1"; else fail=$((fail + 1)); echo "FAIL $1"; fi
}
for f in scenes/ladder-*.pov; do
    s=$(basename "$f" .pov)
    "$PC" export "$f" -L scenes --format json -o "$W/$s.json" > /dev/null
    check "$s: export json" $?
    "$JR" --roundtrip "$W/$s.json" -o "$W/$s.again.json" && cmp -s "$W/$s.json" "$W/$s.again.json"
    check "$s: the JSON reads back to the same text" $?
    "$JR" "$W/$s.json" -o "$W/$s.exr"
    check "$s: rendered from the JSON alone" $?
    "$PC" measure "$f" "$W/$s.exr" -L scenes --renderer json > "$W/$s.txt" 2>&1
    st=$?
    check "$s: measures as the original scene (exit $st)" $([ $st -eq 0 ] && grep -q '^verdict: pass' "$W/$s.txt"; echo $?)
    [ $st -eq 0 ] || cat "$W/$s.txt"
    "$PC" export "$f" -L scenes --format cycles -o "$W/$s.py" > /dev/null && python3 -m py_compile "$W/$s.py"
    check "$s: the Cycles script compiles" $?
    ap=$(sed -n 's/.*"aperture": "\([a-z]*\)".*/\1/p' "$W/$s.json")
    for fmt in mitsuba pbrt; do
        "$PC" export "$f" -L scenes --format $fmt -o "$W/$s.$fmt" > /dev/null 2> "$W/$s.$fmt.err"
        st=$?
        if [ "$ap" = disk ] || [ "$ap" = pinhole ]; then
            check "$s: export $fmt" $st
        else
            check "$s: $fmt refuses the $ap aperture (exit $st)" \
                $([ $st -eq 2 ] && grep -q 'disk aperture only' "$W/$s.$fmt.err" && [ ! -e "$W/$s.$fmt" ]; echo $?)
        fi
    done
    if [ -e "$W/$s.mitsuba" ]; then
        python3 -c "import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); \
assert r.tag == 'scene' and r.find('sensor/film') is not None and len(r.findall('shape')) > 0" "$W/$s.mitsuba"
        check "$s: the Mitsuba XML parses" $?
    fi
    if [ -e "$W/$s.pbrt" ]; then
        python3 - "$W/$s.pbrt" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = re.sub(r'#[^\n]*', '', text)
tokens = re.findall(r'"[^"]*"|\[|\]|[A-Za-z][A-Za-z0-9]*|[-+0-9.eE]+|\S', text)
known = {'LookAt', 'Camera', 'Sampler', 'PixelFilter', 'Film', 'Integrator', 'WorldBegin', 'LightSource',
         'AttributeBegin', 'AttributeEnd', 'AreaLightSource', 'Material', 'Shape', 'ConcatTransform'}
depth = attrs = 0
for t in tokens:
    if t == '[':
        depth += 1
    elif t == ']':
        depth -= 1
        assert depth == 0, 'nested or unbalanced brackets'
    elif t[0].isalpha() and t not in ('true', 'false'):
        assert depth == 0 and t in known, 'unknown directive ' + t
        attrs += t == 'AttributeBegin'
        attrs -= t == 'AttributeEnd'
        assert attrs >= 0
    elif t[0] != '"' and t not in ('true', 'false'):
        float(t)
assert depth == 0 and attrs == 0 and 'WorldBegin' in tokens
PY
        check "$s: the pbrt file tokenises" $?
    fi
done

# The installed tools, on a scene outside scenes/.
P=$W/prefix
MAKEFLAGS= ${MAKE:-make} -s install PREFIX="$P" B="$B" > "$W/install.log" 2>&1
check "make install PREFIX=$P" $?
for f in bin/doftrace bin/povcompare share/libdof/libdof.inc share/libdof/ladder.inc share/libdof/ladder-disk.pov; do
    [ -e "$P/$f" ]
    check "installed $f" $?
done
mkdir -p "$W/elsewhere"
cp scenes/ladder-disk.pov "$W/elsewhere/mine.pov"
"$P/bin/doftrace" "$W/elsewhere/mine.pov" -o "$W/elsewhere/mine.exr" -W 64 -H 48 -s 1 -q
check "installed doftrace finds libdof.inc for a scene elsewhere, no -L" $?
"$P/bin/povcompare" export "$W/elsewhere/mine.pov" --format json -o "$W/elsewhere/mine.json" > /dev/null
check "installed povcompare finds libdof.inc for a scene elsewhere, no -L" $?
"$B/bin/povcompare" export "$W/elsewhere/mine.pov" --format json -o "$W/elsewhere/b.json" > /dev/null 2>&1
check "the build's povcompare (PREFIX compiled in) finds it too" $?
MAKEFLAGS= ${MAKE:-make} -s uninstall PREFIX="$P" B="$B" > /dev/null 2>&1
left=$(find "$P" -type f | wc -l)
check "make uninstall removes every file ($left left)" $([ "$left" -eq 0 ]; echo $?)

echo "export tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
