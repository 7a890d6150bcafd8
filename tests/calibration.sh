#!/bin/sh
# The blur estimator's accuracy promise, checked over many seeds.
#
#   tests/calibration.sh [-b BUILD] [-n SEEDS] [-s SPP] [-t A,B] [--check] SCENE.pov
#
# Renders SCENE with doftrace at seeds 0 .. SEEDS-1 (default 32) and SPP lens
# samples (default 64), measures each image with `povcompare measure`, and
# prints one row per card: how often the reading met the promise
#     |measured - predicted| <= A + B x predicted   (default 0.1 px + 1 %)
#     or |z| <= 3,  z = (measured^2 - predicted^2) / se(measured^2)
# (the same rule as `compare --tolerance` and `measure --tolerance`), the mean
# and spread of the reading over the seeds, and the spread of z, which is 1
# when the standard errors are honest (README, "The accuracy promise").
# With --check it exits 1 unless every card met the promise at every seed but
# at most one in 16, the in-focus card's mean reading is within three
# standard errors of its mean of 0, and z's spread is within 0.6 .. 1.6 on
# every card.
set -eu
B=build; N=32; SPP=64; TOL=0.1,0.01; CHECK=0
while [ $# -gt 1 ]; do
    case $1 in
        -b) B=$2; shift 2 ;;
        -n) N=$2; shift 2 ;;
        -s) SPP=$2; shift 2 ;;
        -t) TOL=$2; shift 2 ;;
        --check) CHECK=1; shift ;;
        *) echo "calibration.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
[ $# -eq 1 ] || { echo "usage: tests/calibration.sh [-b BUILD] [-n SEEDS] [-s SPP] [-t A,B] [--check] SCENE.pov" >&2; exit 2; }
scene=$1
name=$(basename "$scene" .pov)
out=$B/tests/calibration/$name
rm -rf "$out"
mkdir -p "$out"
A=${TOL%,*}; BR=${TOL#*,}
i=0
while [ "$i" -lt "$N" ]; do
    printf 'calibration: %s seed %d of %d\r' "$name" $((i + 1)) "$N" >&2
    "$B/bin/doftrace" "$scene" -o "$out/seed$i.exr" -q -s "$SPP" --seed "$i"
    # exit 1 means a card was off tolerance: that is what is being counted
    "$B/bin/povcompare" measure "$scene" "$out/seed$i.exr" --renderer libdof --out "$out/seed$i" > /dev/null || [ $? -eq 1 ]
    rm -f "$out/seed$i.exr"
    i=$((i + 1))
done
echo >&2
for i in $(seq 0 $((N - 1))); do tail -n +2 "$out/seed$i/table.csv"; done > "$out/all.csv"
head -n 1 "$out/seed0/table.csv" > "$out/header.csv"
awk -F, -v A="$A" -v B="$BR" -v check="$CHECK" -v scene="$name" -v spp="$SPP" '
NR == FNR {
    for (k = 1; k <= NF; k++) col[$k] = k
    if (!("libdof_coc_px" in col) || !("libdof_z" in col) || !("predicted_coc_px" in col)) {
        print "calibration: the table has no libdof_coc_px, libdof_z or predicted_coc_px column" > "/dev/stderr"
        exit 2
    }
    next
}
{
    t = $col["target"]; p = $col["predicted_coc_px"] + 0
    if (!(t in n)) { order[++cards] = t; pred[t] = p }
    n[t]++
    if ($col["libdof_coc_px"] == "") { failed[t]++; next }
    c = $col["libdof_coc_px"] + 0; z = $col["libdof_z"] + 0
    e = c - p
    ok = (e < 0 ? -e : e) <= A + B * p || (z < 0 ? -z : z) <= 3
    pass[t] += ok
    s[t] += c; ss[t] += c * c; zs[t] += z; zss[t] += z * z
    z1[t] += (z < 0 ? -z : z) <= 1; z3[t] += (z < 0 ? -z : z) <= 3
    m[t]++
}
END {
    printf "%s, %d seeds at %d spp; promise |error| <= %s px + %s x predicted, or |z| <= 3\n\n", scene, n[order[1]], spp, A, B
    print "| card | predicted CoC (px) | passed | mean reading (px) | sd | mean error | z mean | z sd | \\|z\\| <= 1 | \\|z\\| <= 3 |"
    print "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    bad = 0
    for (i = 1; i <= cards; i++) {
        t = order[i]; k = m[t]
        mean = k ? s[t] / k : 0
        sd = k > 1 ? sqrt((ss[t] - k * mean * mean) / (k - 1)) : 0
        zm = k ? zs[t] / k : 0
        zsd = k > 1 ? sqrt((zss[t] - k * zm * zm) / (k - 1)) : 0
        printf "| %s | %.3f | %d/%d | %.4f | %.4f | %+.4f | %+.2f | %.2f | %d %% | %d %% |\n", t, pred[t], pass[t], n[t], mean, sd, mean - pred[t], zm, zsd, k ? 100 * z1[t] / k + 0.5 : 0, k ? 100 * z3[t] / k + 0.5 : 0
        if (pass[t] < n[t] - int(n[t] / 16)) { bad++; why = why sprintf("\n  %s: passed %d of %d", t, pass[t], n[t]) }
        if (zsd < 0.6 || zsd > 1.6) { bad++; why = why sprintf("\n  %s: z spread %.2f", t, zsd) }
        if (pred[t] == 0) {
            se = k > 1 ? sd / sqrt(k) : 0
            printf "\nin-focus %s: mean reading %+.4f px, standard error of the mean %.4f px\n", t, mean, se
            if ((mean < 0 ? -mean : mean) > 3 * se) { bad++; why = why sprintf("\n  %s: in-focus mean %+.4f beyond 3 x %.4f", t, mean, se) }
        }
    }
    if (check && bad) { printf "calibration: FAILED%s\n", why; exit 1 }
    if (check) print "calibration: passed"
}' "$out/header.csv" "$out/all.csv"
