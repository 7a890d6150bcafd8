#!/bin/sh
# Parity of the two renderers on every scene in scenes/ and in the benchmark
# corpus scenes/bench/ (README, "Tolerances"):
#  - pinhole: the same ray through every pixel centre in both; PSNR >= 65 dB
#    over the pixels away from silhouettes and creases.  POV-Ray writes half
#    floats, whose rounding alone (up to 4.9e-4 below 2.0) limits the PSNR to
#    about 71 dB; anything shading differently shows up far below 65.
#  - focal blur, on the ladders at 256 samples per pixel (where POV-Ray's
#    sample pattern reads within 0.1 % of the true radius): image means within
#    0.1 % (blur moves light, it neither makes nor loses it), and every card's
#    measured CoC within 4 standard errors of the difference (the two fits'
#    se combined: a false alarm once in ~16000 cards) plus 1 % of the
#    predicted CoC (POV-Ray's pattern at 256 samples reads 0.07 % large, the
#    pattern model itself is good to 0.5 %).
set -eu
B=${1:-build}
PC=$B/bin/povcompare
out=$B/tests/parity
rm -rf "$out"
mkdir -p "$out"
status=0
# Every scene but the two extremes where POV-Ray itself breaks down (README,
# "Extremes"): there the check must fail, or it would not be measuring.
breaks="scenes/ladder-far-origin.pov scenes/ladder-micro.pov"
scenes=""
for f in scenes/*.pov; do
    case " $breaks " in *" $f "*) ;; *) scenes="$scenes $f" ;; esac
done
# shellcheck disable=SC2086
"$PC" parity $scenes --size 320x240 --min-psnr 65 --out "$out" > "$out/pinhole.md" || status=1
cat "$out/pinhole.md"
# The benchmark corpus (scenes/bench/), the same check; dense.pov at 640 x 480,
# where half of its pixels are away from silhouettes (53 %; 25 % at 320 x 240).
bench=""
for f in scenes/bench/*.pov; do
    [ "$f" = scenes/bench/dense.pov ] || bench="$bench $f"
done
# shellcheck disable=SC2086
"$PC" parity $bench --size 320x240 --min-psnr 65 --out "$out" > "$out/bench.md" || status=1
"$PC" parity scenes/bench/dense.pov --size 640x480 --min-psnr 65 --out "$out" \
    > "$out/bench-dense.md" || status=1
tail -n 1 "$out/bench-dense.md" >> "$out/bench.md"
cat "$out/bench.md"
# Breaking down means exit 1, a PSNR below the bound: a crash, a signal or a
# bad command line (exit 2) is a failure of the test, not POV-Ray's.
for f in $breaks; do
    if "$PC" parity "$f" --size 320x240 --min-psnr 65 --out "$out" > "$out/breaks.md" \
        2> "$out/breaks.log"; then got=0; else got=$?; fi
    if [ "$got" -eq 1 ] && grep -q "PSNR" "$out/breaks.md"; then
        tail -n 1 "$out/breaks.md" | sed 's/$/  (POV-Ray breaks down here, as expected)/'
    else
        echo "FAIL: POV-Ray was expected to break down on $f (exit 1 with a PSNR below 65 dB), got exit $got"
        cat "$out/breaks.md" "$out/breaks.log"; status=1
    fi
done
# A PSNR needs pixels: at 4 x 3 every pixel of the Cornell box is next to a
# crease, none is compared, and that must fail rather than read as a perfect
# match; nor may a comparison covering less than --min-fraction pass.
neg() { # name, expected stdout pattern, command...
    name=$1; pat=$2; shift 2
    if "$@" > "$out/$name.md" 2> "$out/$name.log"; then got=0; else got=$?; fi
    if [ "$got" -eq 1 ] && grep -q "$pat" "$out/$name.md" "$out/$name.log"; then
        echo "ok   parity.$name (exit 1: $pat)"
    else
        echo "FAIL parity.$name: expected exit 1 and '$pat', got exit $got"
        cat "$out/$name.md" "$out/$name.log"; status=1
    fi
}
neg no-pixels "no pixels compared" "$PC" parity scenes/seed-cornell.pov --size 4x3 --min-psnr 65 --out "$out"
neg min-fraction "min-fraction 0.99" "$PC" parity scenes/ladder-disk.pov --size 320x240 --min-psnr 65 \
    --min-fraction 0.99 --out "$out"
# The language scenes (tests/lang, docs/language.md): each structured scene
# against POV-Ray, and POV-Ray's own render of it pixel-identical to its
# flat twin's (so the twins doftrace renders bit-identically say what
# POV-Ray means; 8-bit PPM pinhole renders, their comment lines dropped).
lang=""
for f in tests/lang/*.pov; do
    case $f in *-flat.pov) ;; *) lang="$lang $f" ;; esac
done
# shellcheck disable=SC2086
"$PC" parity $lang --size 320x240 --min-psnr 65 --out "$out" > "$out/lang.md" || status=1
cat "$out/lang.md"
ppm_pixels() { grep -av '^#' "$1" | md5sum | cut -d' ' -f1; }
absout=$(cd "$out" && pwd)
for f in $lang; do
    n=$(basename "$f" .pov)
    for v in "$n" "$n-flat"; do
        (cd tests/lang && povray "+I$v.pov" "+O$absout/$v.ppm" +FP +W160 +H120 -D -GA \
            Declare=DOF_Pinhole=1) > "$out/$v.log" 2>&1 || { echo "FAIL: POV-Ray on $v.pov"; status=1; }
    done
    if [ -s "$out/$n.ppm" ] && [ "$(ppm_pixels "$out/$n.ppm")" = "$(ppm_pixels "$out/$n-flat.ppm")" ]; then
        echo "ok   parity.lang.$n (POV-Ray renders it pixel-identical to $n-flat.pov)"
    else
        echo "FAIL parity.lang.$n: POV-Ray renders $n.pov and $n-flat.pov differently"; status=1
    fi
done
"$PC" parity --blur --spp 256 --size 320x240 --mean-tolerance 0.001 --blur-tolerance 4,0.01 \
    --out "$out" scenes/ladder-disk.pov scenes/ladder-square.pov > "$out/blur.md" || status=1
cat "$out/blur.md"
if [ "$status" -ne 0 ]; then echo "parity tests: FAILED"; exit 1; fi
echo "parity tests: passed"
