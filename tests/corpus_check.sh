#!/bin/sh
# One small run of `povcompare corpus` end to end (seed-spheres at 80 x 60:
# a rendered reference in two halves, libdof uniform and adaptive, POV-Ray
# uniform and one adaptive setting, libdof reconstruct, alone and from
# adaptive's samples): summary.csv must have exactly the
# summary's columns and one row whose numbers are finite (a cell may be
# empty only where a front or curve does not reach the RMSE), points.csv a
# row a render with on_front 0/1, and the plot must be drawn.  A --spp list
# without 64 (where the summary is read) must be refused with exit 2.  A
# second run checks --extend (below).
set -eu
B=${1:-build}
PC=$B/bin/povcompare
out=$B/tests/corpus
rm -rf "$out"
status=0
fail() { echo "FAIL corpus: $*"; status=1; }
"$PC" corpus scenes/seed-spheres.pov --out "$out" --size 80x60 --spp 4,64 --povray-spp 16,256 \
    --povray-grid min=4:max=64:conf=0.9:var=1e-3 --reference-spp 256 --quiet > /dev/null \
    || fail "povcompare corpus exited $?"
want="scene,rmse,uniform_rays,adaptive_rays,adaptive_ray_ratio,libdof_s,povray_s,povray_best_time_ratio,povray_best_setting,reconstruct_ray_ratio,reconstruct_ray_cap,reconstruct_kept_share,reconstruct_time_ratio,adaptive_reconstruct_ray_ratio,adaptive_reconstruct_time_ratio,ray_us,reconstruct_breakeven,adaptive_reconstruct_breakeven,reconstruct_reach_cap"
[ -f "$out/summary.csv" ] || fail "no summary.csv"
if [ -f "$out/summary.csv" ]; then
    [ "$(head -n 1 "$out/summary.csv")" = "$want" ] || fail "summary.csv header: $(head -n 1 "$out/summary.csv")"
    [ "$(wc -l < "$out/summary.csv")" -eq 2 ] || fail "summary.csv: $(wc -l < "$out/summary.csv") lines, want 2"
    # the setting (last column) is quoted when it has a comma; the numbers
    # are columns 2-8: the RMSE, uniform's rays and libdof's time always
    # there, the others finite or empty
    tail -n 1 "$out/summary.csv" | awk -F, '
        { for (i = 2; i <= 8; i++) {
              v = $i
              if (v == "" && (i == 2 || i == 3 || i == 6)) { print "column " i " empty"; bad = 1 }
              if (v != "" && (v !~ /^[0-9.eE+-]+$/ || v + 0 <= 0)) { print "column " i " not a finite number > 0: " v; bad = 1 }
          }
          if ($1 != "seed-spheres") { print "scene " $1; bad = 1 }
          if ($9 == "") { print "no POV-Ray setting"; bad = 1 } }
        END { exit bad }' || fail "summary.csv row: $(tail -n 1 "$out/summary.csv")"
fi
# 4 libdof methods (uniform, adaptive, reconstruct, adaptive-reconstruct)
# x 2 spp + 2 POV-Ray uniform + 1 adaptive setting
rows=$(($(wc -l < "$out/points.csv") - 1))
[ "$rows" -eq 11 ] || fail "points.csv has $rows renders, want 11"
# start-up on every row; libdof's own render seconds on its rows, its
# reconstruction seconds on its reconstructing rows alone (by the header's
# names: the setting before them may hold a comma, the last two may be empty)
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; nf = NF; next }
    { su = $(NF - nf + col["startup_s"]); rs = $(NF - nf + col["render_s"]); rc = $(NF - nf + col["reconstruct_s"])
      if (su !~ /^[0-9.]+$/) { print "no start-up: " $0; bad = 1 }
      lib = $3 == "libdof"; recon = $4 ~ /reconstruct/
      if (lib != (rs ~ /^[0-9.]+$/)) { print "render_s: " $0; bad = 1 }
      if ((lib && recon) != (rc ~ /^[0-9.]+$/)) { print "reconstruct_s: " $0; bad = 1 } }
    END { exit bad }' "$out/points.csv" || fail "points.csv: start-up, render or reconstruction seconds missing or misplaced"
grep -q 'on_front' "$out/points.csv" || fail "points.csv has no on_front column"
grep -q "^## 80 × 60" "$out/summary.md" || fail "summary.md has no table for 80 x 60"
# reconstruction's ratios: at 64 spp it is below uniform's RMSE, alone and
# from adaptive's samples, so all four read off (rays, the ninth column
# from the end; wall time, the sixth; from adaptive's samples, the fifth
# and fourth; each one further for the reach cap), doftrace's cost a ray
# (the fourth) is a number > 0, the two break-even factors (the third and
# second) are numbers > 0, bounds ("<=") or "inf", and the cap within
# reach (the last column) is a number >= 1; and its goals are stated
# (from the end: the POV-Ray setting before them may hold a comma)
tail -n 1 "$out/summary.csv" | awk -F, '{ split("9 6 5 4 3", back, " "); for (k = 1; k <= 5; k++) { i = NF - back[k]; if ($i !~ /^[0-9.eE+-]+$/ || $i + 0 <= 0) { print "column " i ": " $i; bad = 1 } }
        if ($NF !~ /^[0-9.eE+-]+$/ || $NF + 0 < 1) { print "reach cap: " $NF; bad = 1 }
        for (i = NF - 2; i <= NF - 1; i++) { v = $i; sub(/^<=/, "", v); if (v != "inf" && (v !~ /^[0-9.eE+-]+$/ || v + 0 <= 0)) { print "break-even column " i ": " $i; bad = 1 } } } END { exit bad }' \
    || fail "summary.csv: reconstruction's ratios: $(tail -n 1 "$out/summary.csv")"
grep -Eq "^- reconstruction never slower than uniform at equal RMSE \(its better way per scene\): (met|not met) \(slower on [0-9]+, not reached on [0-9]+ of 1 scenes\)" "$out/summary.md" \
    && grep -Eq "^- geometric mean of the reconstruct ray ratio ≥ 16 \(per scene the better of reconstruction from uniform's samples and from adaptive's\): (met|not met) .*; the samples within each pixel's reach allow at most [0-9.]+ over 1 of 1 scenes" "$out/summary.md" \
    || fail "summary.md: reconstruction's goals not stated"
[ -s "$out/seed-spheres-80x60.svg" ] || fail "no plot seed-spheres-80x60.svg"
[ -e "$out/images" ] && fail "rendered images left in $out/images"
if "$PC" corpus scenes/seed-spheres.pov --out "$out/bad" --spp 4,16 > /dev/null 2> "$out/bad.log"; then got=0; else got=$?; fi
[ "$got" -eq 2 ] && grep -q "must hold 64" "$out/bad.log" || fail "--spp without 64: exit $got, $(cat "$out/bad.log")"
# --extend: lists of one count (4 spp) for the three other libdof methods;
# a method whose renders all have more error than uniform's 64-spp render
# renders again at 4x its largest count, up to 3 times.  So per method the
# counts go 4, 16, 64, ... by 4x, every render but the last is above the
# target (else it would have stopped), and the last is at or below it
# unless all 3 extensions ran.
"$PC" corpus scenes/seed-spheres.pov --out "$out/ext" --size 80x60 --spp 4,64 --adaptive-spp 4 \
    --reconstruct-spp 4 --adaptive-reconstruct-spp 4 --povray-spp 16 --povray-grid none \
    --reference-spp 256 --extend 3 > /dev/null 2> "$out/ext.log" \
    || fail "povcompare corpus --extend exited $?: $(tail -n 3 "$out/ext.log")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; nf = NF; next }
    { o = NF - nf; m = $4; spp = $(o + col["spp"]); e = $(o + col["rmse"]) + 0
      if ($3 == "libdof" && m == "uniform" && spp == 64) target = e
      if ($3 != "libdof" || m == "uniform") next
      n[m]++; sp[m, n[m]] = spp; er[m, n[m]] = e }
    END { if (target == "") { print "no uniform 64-spp render"; exit 1 }
          split("adaptive reconstruct adaptive-reconstruct", ms, " ")
          for (k = 1; k <= 3; k++) { m = ms[k]
              if (!(n[m] >= 1 && n[m] <= 4)) { print m ": " n[m] " renders"; bad = 1; continue }
              for (i = 1; i <= n[m]; i++) {
                  if (sp[m, i] != 4 * 4 ^ (i - 1)) { print m ": render " i " at " sp[m, i] " spp"; bad = 1 }
                  if (i < n[m] && !(er[m, i] > target)) { print m ": extended past a render at the target (" er[m, i] " <= " target ")"; bad = 1 } }
              if (n[m] < 4 && er[m, n[m]] > target) { print m ": stopped above the target"; bad = 1 }
              if (n[m] > 1) extended++ }
          if (!extended) { print "no method was extended: the test tests nothing"; bad = 1 }
          exit bad }' "$out/ext/points.csv" || fail "--extend: the renders it added are not the ones it should add"
grep -q -- '--extend renders it at 16 spp' "$out/ext.log" && grep -q '(`--extend`;' "$out/ext/summary.md" \
    || fail "--extend: not said on stderr or in summary.md"
[ $status -eq 0 ] && echo "corpus: summary.csv, points.csv and the plot of an 80x60 run are complete; --extend adds the renders it should"
exit $status
