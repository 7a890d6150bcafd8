#!/bin/sh
# Tracer throughput, measured side by side in one run (make bench):
#  1. libdof against POV-Ray on the same scene, size, samples and threads:
#     camera rays per second of wall time (POV-Ray also without its start-up,
#     timed by rendering the same scene at 1 x 1);
#  2. cost against pixels x samples;
#  3. cost against object count, 1 to 10000 spheres, with the hierarchy,
#     without it (every ray tests every object), and in POV-Ray.
# Each timing is the median of three rounds, the renderers interleaved.
set -eu
B=${1:-build}
out=$B/bench/throughput
mkdir -p "$out"
DT=$B/bin/doftrace
T=2
now() { date +%s.%N; }
# median wall time of three runs of a command
timed() {
    for i in 1 2 3; do
        t0=$(now); "$@" > /dev/null 2>&1; t1=$(now)
        echo "$t0 $t1" | awk '{printf "%.4f\n", $2 - $1}'
    done | sort -n | sed -n 2p
}
pov() { povray -D -GA -A +WT$T "$@"; }

echo "## Tracer throughput ($T threads; median of 3)"
echo
echo "| scene | size | spp | camera rays | libdof s | POV-Ray s | POV-Ray start-up s | libdof Mrays/s | POV-Ray Mrays/s | ratio | ratio without POV-Ray's start-up |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for s in ladder-disk seed-spheres; do
    W=640; H=480
    [ "$s" = seed-spheres ] && W=720
    S=64
    rays=$((W * H * S))
    tl=$(timed "$DT" scenes/$s.pov -o "$out/l.exr" -W $W -H $H -s $S -t $T -q -L scenes)
    tp=$(timed pov +W$W +H$H Declare=DOF_Samples=$S +FE +O"$out/p.exr" +Lscenes scenes/$s.pov)
    t0=$(timed pov +W1 +H1 Declare=DOF_Samples=$S +FE +O"$out/p1.exr" +Lscenes scenes/$s.pov)
    echo "$s $W $H $S $rays $tl $tp $t0" | awk '{
        lr = $5 / $6 / 1e6; pr = $5 / $7 / 1e6; pe = $5 / ($7 - $8) / 1e6;
        printf "| %s | %sx%s | %s | %d | %.2f | %.2f | %.2f | %.1f | %.1f | %.2f | %.2f |\n",
               $1, $2, $3, $4, $5, $6, $7, $8, lr, pr, lr / pr, lr / pe }'
done

echo
echo "## Cost against pixels x samples (libdof, ladder-disk, $T threads)"
echo
echo "| size | spp | camera rays | s | ns per camera ray |"
echo "|---|---:|---:|---:|---:|"
for size in 160x120 320x240 640x480; do
    W=${size%x*}; H=${size#*x}
    for S in 4 16 64; do
        t=$(timed "$DT" scenes/ladder-disk.pov -o "$out/l.exr" -W $W -H $H -s $S -t $T -q -L scenes)
        echo "$size $W $H $S $t" | awk '{ r = $2 * $3 * $4;
            printf "| %s | %s | %d | %.3f | %.1f |\n", $1, $4, r, $5, $5 / r * 1e9 * '"$T"' }'
    done
done

echo
echo "## Cost against object count (random lit spheres, 320x240, 16 spp, $T threads)"
echo
echo "| spheres | libdof s | libdof without hierarchy s | POV-Ray s | libdof Mrays/s | POV-Ray/libdof |"
echo "|---:|---:|---:|---:|---:|---:|"
for n in 1 10 100 1000 10000; do
    f=$out/spheres-$n.pov
    {
        echo "// $n random spheres in view, lit by one light (a benchmark scene)"
        echo '#version 3.7;'
        echo 'global_settings { assumed_gamma 1.0 }'
        echo '#declare DOF_Focal = 0.050; #declare DOF_FNumber = 2.8; #declare DOF_Focus = 6;'
        echo '#declare DOF_Samples = 16;'
        echo '#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;'
        echo '#include "libdof.inc"'
        echo 'light_source { <5, 8, -5> color rgb 1 }'
        awk -v n=$n 'BEGIN { srand(7); r = 0.6 / (n ^ (1 / 3));
            for (i = 0; i < n; i++) { z = 3 + 6 * rand(); x = (rand() - 0.5) * 0.66 * z; y = (rand() - 0.5) * 0.44 * z;
                printf "sphere { <%.5f, %.5f, %.5f>, %.5f pigment { rgb <%.3f, %.3f, %.3f> } }\n", x, y, z, r * (0.5 + rand()), rand(), rand(), rand() } }'
    } > "$f"
    tl=$(timed "$DT" "$f" -o "$out/l.exr" -W 320 -H 240 -s 16 -t $T -q -L scenes)
    if [ $n -le 1000 ]; then
        tb=$(timed "$DT" "$f" -o "$out/l.exr" -W 320 -H 240 -s 16 -t $T -q -L scenes --no-accel)
    else
        tb="-"
    fi
    tp=$(timed pov +W320 +H240 +FE +O"$out/p.exr" +Lscenes "$f")
    echo "$n $tl $tb $tp" | awk '{ printf "| %s | %.3f | %s | %.3f | %.1f | %.2f |\n", $1, $2, $3, $4, 320 * 240 * 16 / $2 / 1e6, $4 / $2 }'
done
