#!/bin/sh
# Blur-metric tests: the ladder scenes rendered by libdof and POV-Ray and
# measured against the predicted circle of confusion (README, "Tolerances").
#   libdof:  |measured - predicted| <= 0.1 px + 1 % of predicted
#   POV-Ray: |measured - expected| <= 0.15 px + 1.5 % of predicted, where
#            expected = predicted x povray_blur_ratio(spp) models its lens
#            sample pattern (hexagonal grid, jitter, Halton fill)
# and two negative controls that must fail: POV-Ray given aperture f/N instead
# of 2 f/N, and a libdof image rendered at another f-number than measured.
set -eu
B=${1:-build}
PC=$B/bin/povcompare
out=$B/tests/blur-metric
rm -rf "$out"
mkdir -p "$out"
fail=0
run() { # name, expected exit, command...
    name=$1; want=$2; shift 2
    if "$@" > "$out/$name.md" 2> "$out/$name.log"; then got=0; else got=$?; fi
    if [ "$got" = "$want" ]; then
        echo "ok   blur-metric.$name"
    else
        echo "FAIL blur-metric.$name (exit $got, expected $want)"; cat "$out/$name.md" "$out/$name.log"
        fail=$((fail + 1))
    fi
}
for s in ladder-disk ladder-square ladder-polygon ladder-wide ladder-f22 ladder-f0025 ladder-infinity; do
    run "$s" 0 "$PC" compare scenes/$s.pov --out "$out/$s" --quiet \
        --tolerance 0.1,0.01 --povray-tolerance 0.15,0.015
done
# The extremes where POV-Ray breaks down (README, "Extremes"): libdof must
# still meet its tolerance, and POV-Ray must be seen to miss its own -- the
# camera 1.7e6 m from the origin (its blur goes wrong by up to half), and a
# ladder 10^4 times smaller (its nearest cards fall inside POV-Ray's minimum
# hit distance, 1e-4 m, and vanish).
for s in ladder-far-origin ladder-micro; do
    run "$s-libdof" 0 "$PC" compare scenes/$s.pov --out "$out/$s" --quiet --only libdof \
        --tolerance 0.1,0.01
    run "$s-povray-breaks-down" 1 "$PC" compare scenes/$s.pov --out "$out/$s-pov" --quiet \
        --only povray --povray-tolerance 0.15,0.015
done
# Adaptive sampling must not cost blur accuracy: the ladders rendered with
# --adaptive (at their 64 samples, 640 x 480) meet libdof's tolerance too.
for s in ladder-disk ladder-square; do
    "$B/bin/doftrace" scenes/$s.pov -o "$out/$s-adaptive.exr" -q --adaptive \
        2> "$out/$s-adaptive.log" || { echo "FAIL blur-metric: doftrace --adaptive $s"; exit 1; }
    run "$s-adaptive" 0 "$PC" measure scenes/$s.pov "$out/$s-adaptive.exr" --tolerance 0.1,0.01
done
# Reconstruction must not cost it either: the same two ladders at 16 spp,
# from uniform samples and from the plan's (whose one-sample pixels, left
# as they are, read the 16-px card 0.27 px small).
for s in ladder-disk ladder-square; do
    for m in reconstruct "adaptive --reconstruct"; do
        tag=$(echo "$m" | tr -d ' -')
        "$B/bin/doftrace" scenes/$s.pov -o "$out/$s-$tag.exr" -q --spp 16 --$m \
            2> "$out/$s-$tag.log" || { echo "FAIL blur-metric: doftrace --$m $s"; exit 1; }
        run "$s-$tag" 0 "$PC" measure scenes/$s.pov "$out/$s-$tag.exr" --tolerance 0.1,0.01
    done
done
# Negative control 1: POV-Ray's aperture set to f/N (its lens radius is then
# half): every blurred card reads half its expected size and must fail.
run wrong-povray-aperture 1 "$PC" compare scenes/ladder-disk.pov --out "$out/wrong-pov" \
    --quiet --only povray --declare DOF_PovApertureScale=1 --povray-tolerance 0.15,0.015
# Negative control 2: an image rendered at f/2.8 measured as the scene's f/1.4.
"$B/bin/doftrace" scenes/ladder-disk.pov -o "$out/f2.8.exr" -q Declare=DOF_FNumber=2.8 \
    Declare=DOF_Samples=16 2> "$out/f2.8.log" || { echo "FAIL blur-metric: doftrace"; exit 1; }
run wrong-libdof-fnumber 1 "$PC" measure scenes/ladder-disk.pov "$out/f2.8.exr" --tolerance 0.1,0.01
if [ "$fail" -ne 0 ]; then
    echo "blur-metric tests: $fail failed"; exit 1
fi
echo "blur-metric tests: passed"
