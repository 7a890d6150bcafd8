#!/bin/sh
# doftrace's automatic margin (--reconstruct, --margin auto): traced where
# the pixels near the border are blurred (seed-spheres: the blurred spheres
# reach it), none where every pixel near it keeps its own mean anyway
# (shadow-sharp: an in-focus wall, moves below sharp_px; mirror-blurred: its
# border sees the mirror or is sharp), and --margin 0 none at all; and
# what the reconstruction cost said where it took more than a quarter of
# the render.  (shadow-sharp and mirror-blurred reconstruct with
# --fallback-below 0: by default their pilot falls back, tests/fallback.sh.)
set -eu
B=${1:-build}
DT=$B/bin/doftrace
out=$B/tests/margin
rm -rf "$out"
mkdir -p "$out"
fail=0
# margin NAME SCENE ARGS...: the margin doftrace reports (0 when none)
margin() {
    name=$1; scene=$2; shift 2
    "$DT" "$scene" -L scenes -W 160 -H 120 --spp 4 --reconstruct --threads 2 \
        -o "$out/$name.exr" "$@" 2> "$out/$name.log" || { cat "$out/$name.log"; echo "FAIL margin: doftrace $name"; exit 1; }
    sed -n 's/.*traced \([0-9]*\) px beyond every border.*/\1/p' "$out/$name.log" | grep . || echo 0
}
check() { # name, condition, got
    if [ "$2" ]; then echo "ok   margin.$1 ($3 px)"; else echo "FAIL margin.$1 ($3 px)"; fail=$((fail + 1)); fi
}
m=$(margin seed-spheres scenes/seed-spheres.pov); check seed-spheres-traced "$([ "$m" -gt 2 ] && echo y)" "$m"
m=$(margin seed-spheres-0 scenes/seed-spheres.pov --margin 0); check seed-spheres-margin-0 "$([ "$m" -eq 0 ] && echo y)" "$m"
m=$(margin shadow-sharp scenes/bench/shadow-sharp.pov --fallback-below 0); check shadow-sharp-none "$([ "$m" -eq 0 ] && echo y)" "$m"
m=$(margin mirror-blurred scenes/bench/mirror-blurred.pov --fallback-below 0); check mirror-blurred-none "$([ "$m" -eq 0 ] && echo y)" "$m"
# where no margin is traced the render is the one --margin 0 gives, bit for bit
"$DT" scenes/bench/shadow-sharp.pov -L scenes -W 160 -H 120 --spp 4 --reconstruct --threads 2 \
    --margin 0 --fallback-below 0 -o "$out/shadow-sharp-0.exr" 2> "$out/shadow-sharp-0.log"
if scripts/exr-digest.py "$out/shadow-sharp.exr" "$out/shadow-sharp-0.exr" | awk '{print $1}' | uniq | sed -n 2p | grep -q .; then
    echo "FAIL margin.shadow-sharp-bits: differs from --margin 0"; fail=$((fail + 1))
else
    echo "ok   margin.shadow-sharp-bits"
fi
# and where the reconstruction took more than a quarter of the render's
# time (K times it), doftrace says that it must reach uniform's error with
# more than 1 + K times fewer rays to save wall time: the message is there
# whenever the printed times show it must be (the reconstruction at least
# 0.02 s and half the render: rounding to 0.01 s cannot hide a quarter),
# and its two figures differ by 1
log=$out/seed-spheres.log
rs=$(sed -n 's/.*camera rays (.*), \([0-9.]*\) s$/\1/p' "$log")
re=$(sed -n 's/.*reconstruction \([0-9.]*\) s (.*/\1/p' "$log")
k=$(sed -n 's/.*the reconstruction took \([0-9.e+]*\)x the render.*more than \([0-9.e+]*\)x fewer camera rays.*/\1 \2/p' "$log")
if awk -v rs="$rs" -v re="$re" 'BEGIN { exit !(re >= 0.02 && re >= 0.5 * rs) }'; then
    if [ -n "$k" ] && echo "$k" | awk '{ exit !($2 > $1 && ($2 - $1 - 1) * ($2 - $1 - 1) < 1e-4 * $2 * $2) }'; then
        echo "ok   margin.says-the-cost (render $rs s, reconstruction $re s: $k)"
    else
        echo "FAIL margin.says-the-cost: render $rs s, reconstruction $re s, message figures '$k'"; fail=$((fail + 1))
    fi
else
    echo "ok   margin.says-the-cost skipped (render $rs s, reconstruction $re s: too close to tell)"
fi
[ "$fail" = 0 ] || { echo "margin: $fail failed"; exit 1; }
echo "margin: all checks passed"
