#!/bin/sh
# Parity of the two renderers on every scene in scenes/ (README, "Tolerances"):
#  - pinhole: the same ray through every pixel centre in both; PSNR >= 65 dB
#    over the pixels away from silhouettes and creases.  POV-Ray writes half
#    floats, whose rounding alone (up to 4.9e-4 below 2.0) limits the PSNR to
#    about 71 dB; anything shading differently shows up far below 65.
#  - focal blur, on the ladders at 256 samples per pixel (where POV-Ray's
#    sample pattern reads within 0.1 % of the true radius): image means within
#    0.1 % (blur moves light, it neither makes nor loses it), and every card's
#    measured CoC within 0.05 px + 1.5 % of the other renderer's (the two
#    measurements' noise, 3 x sqrt(2) x se with se <= 0.08 px at CoC 30 px,
#    plus the pattern model's 0.5 %).
set -eu
B=${1:-build}
PC=$B/bin/povcompare
out=$B/tests/parity
rm -rf "$out"
mkdir -p "$out"
status=0
"$PC" parity scenes/*.pov --size 320x240 --min-psnr 65 --out "$out" > "$out/pinhole.md" || status=1
cat "$out/pinhole.md"
"$PC" parity --blur --spp 256 --size 320x240 --mean-tolerance 0.001 --blur-tolerance 0.05,0.015 \
    --out "$out" scenes/ladder-disk.pov scenes/ladder-square.pov > "$out/blur.md" || status=1
cat "$out/blur.md"
if [ "$status" -ne 0 ]; then echo "parity tests: FAILED"; exit 1; fi
echo "parity tests: passed"
