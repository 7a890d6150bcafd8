#!/bin/sh
# doftrace --reconstruct's pilot (--fallback-below, docs/reconstruction.md,
# "Falling back"): where the pilot's tiles allow at most 1.1x fewer rays
# (shadow-sharp: an in-focus wall) the image is uniform sampling's bit for
# bit on any thread count, every pixel kind 6, reach 1, and no sample is
# kept past the pilot; with --adaptive the plan's (--adaptive's own, also
# with --reconstruction-plan where the two differ); forced on a scene where
# reconstruction helps (ladder-disk, a margin traced) the same; where it
# helps the pilot changes no bit of the reconstruction (against
# --fallback-below 0, no pilot); and bad values are refused.
set -eu
B=${1:-build}
DT=$B/bin/doftrace
PR=$B/tests/exr_probe
out=$B/tests/fallback
rm -rf "$out"
mkdir -p "$out"
fail=0
ok() { echo "ok   fallback.$1"; }
bad() { echo "FAIL fallback.$1"; fail=$((fail + 1)); }
# render NAME SCENE ARGS...: doftrace at 160 x 120, 4 spp, seed 5
render() {
    name=$1; scene=$2; shift 2
    "$DT" "$scene" -L scenes -W 160 -H 120 --spp 4 --seed 5 -o "$out/$name.exr" "$@" \
        2> "$out/$name.log" || { cat "$out/$name.log"; echo "FAIL fallback: doftrace $name"; exit 1; }
}
# same NAME A B CHANNELS...: the channels' hashes agree
same() {
    name=$1; a=$2; b=$3; shift 3
    if [ "$("$PR" "$out/$a.exr" "$@")" = "$("$PR" "$out/$b.exr" "$@")" ]; then ok "$name"
    else bad "$name: $a and $b differ in $*"; "$PR" "$out/$a.exr" "$@"; "$PR" "$out/$b.exr" "$@"; fi
}
attr() { "$PR" "$out/$1.exr" "@$2" | awk '{print $2}'; }
# every_kind_6 NAME: kind 6 and reach 1 everywhere, the attribute says it fell back
fell_back() {
    k=$("$PR" "$out/$1.exr" kind reach | awk '{printf "%s %s ", $3, $4}')
    if [ "$k" = "6 6 1 1 " ] && [ "$(attr "$1" libdofReconstructFellBack)" = 1 ] &&
       grep -q "reconstruction skipped" "$out/$1.log"; then ok "$1-fell-back"
    else bad "$1-fell-back: kind, reach ranges '$k', fell back $(attr "$1" libdofReconstructFellBack)"; fi
}

render shadow-sharp-u scenes/bench/shadow-sharp.pov --threads 1
render shadow-sharp-r scenes/bench/shadow-sharp.pov --reconstruct --threads 3
render shadow-sharp-r1 scenes/bench/shadow-sharp.pov --reconstruct --threads 1
fell_back shadow-sharp-r
same shadow-sharp-uniform-bits shadow-sharp-u shadow-sharp-r R G B Z id
same shadow-sharp-threads shadow-sharp-r1 shadow-sharp-r R G B Z id kind reach
if [ "$(attr shadow-sharp-r libdofCameraRays)" = "$(attr shadow-sharp-u libdofCameraRays)" ]; then
    ok "shadow-sharp-rays ($(attr shadow-sharp-r libdofCameraRays))"
else bad "shadow-sharp-rays: $(attr shadow-sharp-r libdofCameraRays) against uniform's $(attr shadow-sharp-u libdofCameraRays)"; fi
b=$(attr shadow-sharp-r libdofReconstructPilotBound)
if awk -v b="$b" 'BEGIN { exit !(b >= 1 && b < 1.1) }'; then ok "shadow-sharp-pilot-bound ($b)"
else bad "shadow-sharp-pilot-bound: $b, not in [1, 1.1)"; fi

render shadow-sharp-a scenes/bench/shadow-sharp.pov --adaptive
render shadow-sharp-ar scenes/bench/shadow-sharp.pov --adaptive --reconstruct
fell_back shadow-sharp-ar
same shadow-sharp-adaptive-bits shadow-sharp-a shadow-sharp-ar R G B Z id

# with --adaptive --reconstruction-plan the pilot's tiles take the plain
# plan's counts and, when it falls back (forced here: the mirror's samples
# move), the rest too: the image is
# --adaptive's, though the plan for reconstruction differs on this scene
# (its blurred walls; without a pilot it is traced everywhere); without
# the option the plain plan is traced.  No margin: with one, the plan is made
# over the grown image.
render mirror-a scenes/bench/mirror-blurred.pov --adaptive --spp 16
render mirror-ar scenes/bench/mirror-blurred.pov --adaptive --reconstruct --margin 0 --spp 16 \
    --reconstruction-plan --fallback-below 1e6
render mirror-a0 scenes/bench/mirror-blurred.pov --adaptive --reconstruct --margin 0 --spp 16 \
    --fallback-below 0 --reconstruction-plan
fell_back mirror-ar
same mirror-blurred-adaptive-bits mirror-a mirror-ar R G B Z id
if [ "$(attr mirror-a0 libdofCameraRays)" != "$(attr mirror-a libdofCameraRays)" ]; then
    ok "mirror-blurred-plans-differ ($(attr mirror-a0 libdofCameraRays) against $(attr mirror-a libdofCameraRays))"
else bad "mirror-blurred-plans-differ: the plan for reconstruction traced $(attr mirror-a0 libdofCameraRays) rays, the plain plan as many"; fi
render mirror-pp scenes/bench/mirror-blurred.pov --adaptive --reconstruct --margin 0 --spp 16 \
    --fallback-below 0
if [ "$(attr mirror-pp libdofCameraRays)" = "$(attr mirror-a libdofCameraRays)" ]; then ok "plain-plan-by-default"
else bad "plain-plan-by-default: $(attr mirror-pp libdofCameraRays) rays against --adaptive's $(attr mirror-a libdofCameraRays)"; fi

# forced where reconstruction helps: a margin is traced where the pilot's
# tiles meet it, the rest is clipped to the image (unclipped, the margin
# would add 5 % of the rays)
render ladder-u scenes/ladder-disk.pov --threads 2
render ladder-f scenes/ladder-disk.pov --reconstruct --fallback-below 1e6 --threads 2
render ladder-f1 scenes/ladder-disk.pov --reconstruct --fallback-below 1e6 --threads 1
fell_back ladder-f
same ladder-forced-uniform-bits ladder-u ladder-f R G B Z id
same ladder-forced-threads ladder-f1 ladder-f R G B Z id kind reach
m=$(attr ladder-f libdofReconstructMargin)
ru=$(attr ladder-u libdofCameraRays); rf=$(attr ladder-f libdofCameraRays)
if awk -v m="$m" -v u="$ru" -v f="$rf" 'BEGIN { exit !(m > 0 && f >= u && f < 1.02 * u) }'; then
    ok "ladder-forced-rays (margin $m px: $rf against $ru)"
else bad "ladder-forced-rays: margin $m px, $rf rays against uniform's $ru"; fi

# where it helps: reconstructed, the same bits as without a pilot
render ladder-r scenes/ladder-disk.pov --reconstruct --threads 2
render ladder-0 scenes/ladder-disk.pov --reconstruct --fallback-below 0 --threads 2
b=$(attr ladder-r libdofReconstructPilotBound)
if [ "$(attr ladder-r libdofReconstructFellBack)" = 0 ] && awk -v b="$b" 'BEGIN { exit !(b > 2) }' &&
   grep -q "the pilot's tiles .* allow at most about .*: reconstructed" "$out/ladder-r.log"; then
    ok "ladder-reconstructed (pilot's bound $b)"
else bad "ladder-reconstructed: fell back $(attr ladder-r libdofReconstructFellBack), pilot's bound $b"; fi
same ladder-pilot-bits ladder-0 ladder-r R G B Z id kind reach
if [ "$(attr ladder-0 libdofReconstructPilotBound)" = 0 ]; then ok "no-pilot"
else bad "no-pilot: --fallback-below 0 has a pilot's bound $(attr ladder-0 libdofReconstructPilotBound)"; fi

# bad values: exit 2 and a message naming the option
for v in -1 abc 1e7 nan; do
    if "$DT" scenes/ladder-disk.pov -W 16 -H 12 --reconstruct --fallback-below "$v" -o "$out/x.exr" \
        2> "$out/bad.log"; then bad "refuses-$v: accepted"
    elif [ $? -eq 2 ] && grep -q -- "--fallback-below expects" "$out/bad.log" && [ ! -e "$out/x.exr" ]; then
        ok "refuses-$v"
    else bad "refuses-$v: $(cat "$out/bad.log")"; fi
done
if "$DT" scenes/ladder-disk.pov -W 16 -H 12 --fallback-below 2 -o "$out/x.exr" 2> "$out/bad.log"; then
    bad "needs-reconstruct: accepted"
elif grep -q "are for --reconstruct" "$out/bad.log"; then ok "needs-reconstruct"
else bad "needs-reconstruct: $(cat "$out/bad.log")"; fi
if "$DT" scenes/ladder-disk.pov -W 16 -H 12 --reconstruct --reconstruction-plan -o "$out/x.exr" 2> "$out/bad.log"; then
    bad "reconstruction-plan-needs-adaptive: accepted"
elif grep -q -- "--reconstruction-plan is for --adaptive --reconstruct" "$out/bad.log"; then ok "reconstruction-plan-needs-adaptive"
else bad "reconstruction-plan-needs-adaptive: $(cat "$out/bad.log")"; fi
[ "$fail" = 0 ] || { echo "fallback: $fail failed"; exit 1; }
echo "fallback: all checks passed"
