#!/bin/sh
# Job lists and merge (docs/jobs.md): a tiny sweep (two ladders at 160x120,
# libdof at 4 and 16 spp, POV-Ray at 4) run serially, then as a job list
# through GNU Parallel (-j 2), through the Slurm wrapper run locally for
# each line, and through Parallel's --sshloginfile with a stand-in for ssh;
# each merged table must equal the serial run's in every column but the
# times.  A job whose render fails and a job killed halfway must be named
# by merge (exit 2) until --resume-failed (or the line run again) has rerun
# them; corrupt, foreign and mismatched result files must get a clear error.
# Usage: tests/jobs_check.sh [BUILD_DIR]
set -u
B=${1:-build}
PC=$(cd "$B/bin" && pwd)/povcompare
REAL_DOFTRACE=$(cd "$B/bin" && pwd)/doftrace
HERE=$(cd "$(dirname "$0")/.." && pwd)
cd "$HERE" || exit 2
T=$(mktemp -d "${TMPDIR:-/tmp}/jobs_check.XXXXXX")
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "jobs: ok: $*"; }
bad() { echo "jobs: FAIL: $*"; fails=$((fails + 1)); }

command -v parallel > /dev/null || { echo "jobs: GNU Parallel not found (scripts/deps.sh check)"; exit 2; }

# doftrace behind a wrapper the test can break: with $T/break present the
# ladder-f22 renders fail; with $T/hang present every render waits (it is
# then killed).
cat > "$T/doftrace" <<EOF
#!/bin/sh
case " \$* " in *" --version "*) exec "$REAL_DOFTRACE" "\$@" ;; esac
case " \$* " in *ladder-f22*) [ -e "$T/break" ] && { echo "doftrace: broken on purpose" >&2; exit 1; } ;; esac
[ -e "$T/hang" ] && { touch "$T/hanging"; sleep 60; }
exec "$REAL_DOFTRACE" "\$@"
EOF
chmod +x "$T/doftrace"

ARGS="scenes/ladder-disk.pov scenes/ladder-f22.pov --size 160x120 --spp 4,16 --povray-spp 4
      --methods libdof-disk-jittered,povray-disk --repeat 1 --quiet --doftrace $T/doftrace"

# the tables without their times: sweep.csv without wall_s and cpu_s
# (columns 5, 6), sweep.md without its "wall s" and "CPU s" columns
strip() {
    cut -d, -f1-4,7- "$1/sweep.csv"
    sed -E 's/^((\| [^|]* ){4})\| [^|]* \| [^|]* /\1/' "$1/sweep.md"
}
same_as_serial() {   # DIR WHAT
    if [ -s "$1/sweep.csv" ] && [ -s "$1/sweep.svg" ] && strip "$1" | cmp -s - "$T/serial.txt"; then
        ok "$2: merged tables equal the serial run's but for times"
    else
        bad "$2: merged tables differ from the serial run's"
        strip "$1" | diff - "$T/serial.txt" | head -20
    fi
}

# 1. the serial run: every job, then the merge
# shellcheck disable=SC2086
"$PC" sweep $ARGS --out "$T/serial" > "$T/serial.out" || { bad "the serial sweep failed"; exit 1; }
strip "$T/serial" > "$T/serial.txt"
rows=$(tail -n +2 "$T/serial/sweep.csv" | wc -l)
cards=$(tail -n +2 "$T/serial/sweep.csv" | awk -F, '$10 > 0' | wc -l)
[ "$rows" -eq 6 ] && [ "$cards" -eq 6 ] && ok "serial sweep: 6 rows, each with measured cards" ||
    bad "serial sweep: $rows rows, $cards with measured cards (expected 6 and 6)"

# 2. the job list: deterministic, one line a scene
emit() {   # DIR LIST
    # shellcheck disable=SC2086
    "$PC" sweep $ARGS --out "$1" --emit-jobs "$2" 2> /dev/null
}
emit "$T/par" "$T/jobs.txt" && emit "$T/par" "$T/jobs2.txt"
if [ "$(wc -l < "$T/jobs.txt")" -eq 2 ] && cmp -s "$T/jobs.txt" "$T/jobs2.txt" && [ ! -e "$T/par/sweep.csv" ]; then
    ok "--emit-jobs: 2 lines, the same twice, nothing rendered"
else
    bad "--emit-jobs: $(wc -l < "$T/jobs.txt") lines, or not deterministic, or it rendered"
fi

# 3. GNU Parallel, two local job slots
parallel -j 2 --joblog "$T/par.log" < "$T/jobs.txt" || bad "parallel -j 2: a job failed"
"$PC" merge "$T/par" > /dev/null || bad "merge after parallel -j 2 failed"
same_as_serial "$T/par" "parallel -j 2"
# a job run twice changes nothing
sh -c "$(sed -n 1p "$T/jobs.txt")" && "$PC" merge "$T/par" > /dev/null && same_as_serial "$T/par" "a job run twice"

# 4. the Slurm wrapper, run locally for each line
emit "$T/slurm" "$T/slurm.txt"
n=$(wc -l < "$T/slurm.txt")
i=1
while [ "$i" -le "$n" ]; do
    SLURM_ARRAY_TASK_ID=$i scripts/slurm-array.sh "$T/slurm.txt" 2> /dev/null || bad "slurm-array.sh task $i failed"
    i=$((i + 1))
done
"$PC" merge "$T/slurm" > /dev/null || bad "merge after the Slurm tasks failed"
same_as_serial "$T/slurm" "Slurm wrapper"
SLURM_ARRAY_TASK_ID=$((n + 1)) scripts/slurm-array.sh "$T/slurm.txt" 2> "$T/err" &&
    bad "slurm-array.sh ran task $((n + 1)) of $n" || { grep -q "lines 1-$n" "$T/err" && ok "slurm-array.sh refuses task $((n + 1))" || bad "slurm-array.sh: $(cat "$T/err")"; }

# 5. --sshloginfile, each "host" one slot, ssh replaced by a local stand-in
emit "$T/ssh" "$T/ssh.txt"
printf '1/node-a\n1/node-b\n' > "$T/logins"
# SHELL unset here, as in a service's environment: the stand-in must set it
# as sshd does, or GNU Parallel's remote wrapper runs nothing and exits 0
JOBS_SSH_LOG=$T/ssh.hosts env -u SHELL parallel --ssh "$HERE/tests/jobs_ssh.sh" --sshloginfile "$T/logins" \
    --joblog "$T/ssh.log" < "$T/ssh.txt" || bad "parallel --sshloginfile: a job failed"
"$PC" merge "$T/ssh" > /dev/null || bad "merge after parallel --sshloginfile failed"
same_as_serial "$T/ssh" "parallel --sshloginfile"
hosts=$(awk 'NR > 1 { print $2 }' "$T/ssh.log" | sort -u | tr '\n' ' ')
[ "$hosts" = "node-a node-b " ] && ok "--sshloginfile: the jobs went to $hosts" || bad "--sshloginfile: joblog hosts '$hosts'"

# 6. a job whose render fails: merge names it; --resume-failed reruns it alone
emit "$T/fail" "$T/fail.txt"
touch "$T/break"
parallel -j 2 --joblog "$T/fail.log" < "$T/fail.txt" 2> /dev/null && bad "parallel: the broken job did not fail"
"$PC" merge "$T/fail" > /dev/null 2> "$T/err"
rc=$?
if [ $rc -eq 2 ] && grep -q "0002-ladder-f22: failed: libdof-disk-jittered failed" "$T/err" && [ ! -e "$T/fail/sweep.csv" ]; then
    ok "merge names the failed job (exit 2) and writes no table"
else
    bad "merge of a run with a failed job: exit $rc: $(cat "$T/err")"
fi
rm -f "$T/break"
parallel -j 2 --joblog "$T/fail.log" --resume-failed < "$T/fail.txt" || bad "parallel --resume-failed failed"
[ "$(grep -c 0001-ladder-disk "$T/fail.log")" -eq 1 ] && [ "$(grep -c 0002-ladder-f22 "$T/fail.log")" -eq 2 ] &&
    ok "--resume-failed reran the failed job only" || bad "--resume-failed: $(cat "$T/fail.log")"
"$PC" merge "$T/fail" > /dev/null || bad "merge after --resume-failed failed"
same_as_serial "$T/fail" "after --resume-failed"

# 7. a job killed halfway leaves no result that looks complete
emit "$T/kill" "$T/kill.txt"
cp "$T/par/jobs/0002-ladder-f22.json" "$T/kill/jobs/"   # job 2, as it ran above
touch "$T/hang"
setsid sh -c "$(sed -n 1p "$T/kill.txt")" > /dev/null 2>&1 &
job=$!
k=0
while [ ! -e "$T/hanging" ] && [ $k -lt 100 ]; do sleep 0.1; k=$((k + 1)); done
kill -9 "-$job" 2> /dev/null
wait "$job" 2> /dev/null
rm -f "$T/hang"
"$PC" merge "$T/kill" > /dev/null 2> "$T/err"
rc=$?
if [ -e "$T/hanging" ] && [ $rc -eq 2 ] && grep -q "0001-ladder-disk: missing" "$T/err" && [ ! -e "$T/kill/jobs/0001-ladder-disk.json" ]; then
    ok "a killed job: no result, and merge names it missing (exit 2)"
else
    bad "killed job: exit $rc: $(cat "$T/err")"
fi
sh -c "$(sed -n 1p "$T/kill.txt")" && "$PC" merge "$T/kill" > /dev/null && same_as_serial "$T/kill" "the killed job run again"

# 8. corrupt, foreign and mismatched result files: a clear error, exit 2
R=$T/par/jobs/0001-ladder-disk.json
cp "$R" "$T/good.json"
refused() {   # WHAT PATTERN
    "$PC" merge "$T/par" > /dev/null 2> "$T/err"
    rc=$?
    if [ $rc -eq 2 ] && grep -q -- "$2" "$T/err"; then
        ok "$1: exit 2, \"$(head -1 "$T/err" | cut -c1-110)\""
    else
        bad "$1: exit $rc: $(cat "$T/err")"
    fi
    cp "$T/good.json" "$R"
}
head -c 700 "$T/good.json" > "$R"
refused "a truncated result" "0001-ladder-disk.json: invalid JSON at byte"
sed 's/"version": 5,/"version": 6,/' "$T/good.json" > "$R"
refused "a result of another format version" "0001-ladder-disk.json: format version 6; this povcompare reads version 5"
sed 's/"format": "povcompare job result"/"format": "something else"/' "$T/good.json" > "$R"
refused "a file that is not a result" "0001-ladder-disk.json: not a povcompare job result"
sed 's/"threads": 2/"threads": 3/' "$T/good.json" > "$R"
refused "a result with other settings" "0001-ladder-disk: other settings than the plan's (threads: 2 against 3)"
sed 's/"doftrace": "doftrace (libdof) /"doftrace": "doftrace (libdof) 0.0-other /' "$T/good.json" > "$R"
refused "a result from another doftrace" "different tool versions"
sed 's/"spp": 16,/"spp": "16",/' "$T/good.json" > "$R"
refused "a result with a field of the wrong type" "0001-ladder-disk.json: result: expected an integer 'spp'"
printf '{}' > "$R"
refused "an empty object" "0001-ladder-disk.json: not a povcompare job result"
"$PC" merge "$T/par" > /dev/null || bad "merge of the restored results failed"

"$PC" merge "$T/nothing" 2> "$T/err"; rc=$?
[ $rc -eq 2 ] && grep -q "plan.json not found" "$T/err" && ok "merge of a directory without a plan: exit 2" || bad "merge of no plan: exit $rc"
# shellcheck disable=SC2086
"$PC" sweep $ARGS --out "$T/par" --job 0009-nothing 2> "$T/err"; rc=$?
[ $rc -eq 2 ] && grep -q "plans no job '0009-nothing'" "$T/err" && ok "--job with an unknown id: exit 2" || bad "--job unknown: exit $rc"

# 9. compare and corpus as job lists through GNU Parallel: the same tables
# as their serial runs but for the times (compare: the render seconds;
# corpus: the times, the fronts and what is read off them, which follow
# from the times)
dropcols() {   # FILE COLUMN... : the CSV without those columns
    python3 - "$@" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline='')))
keep = [i for i, h in enumerate(rows[0]) if h not in sys.argv[2:]]
w = csv.writer(sys.stdout, lineterminator='\n')
for r in rows:
    w.writerow([r[i] for i in keep])
PY
}
CMP="scenes/ladder-disk.pov scenes/ladder-square.pov --size 640x480 --spp 4 --quiet"
COR="scenes/seed-spheres.pov scenes/ladder-disk.pov --size 80x60 --spp 4,64 --povray-spp 16 --povray-grid none
     --reference-spp 128 --quiet"
for cmd in compare corpus; do
    if [ $cmd = compare ]; then a=$CMP; else a=$COR; fi
    # shellcheck disable=SC2086
    "$PC" $cmd $a --out "$T/$cmd-serial" > /dev/null || bad "serial $cmd failed"
    # shellcheck disable=SC2086
    "$PC" $cmd $a --out "$T/$cmd-par" --emit-jobs "$T/$cmd.txt" 2> /dev/null &&
        parallel -j 2 --joblog "$T/$cmd.log" < "$T/$cmd.txt" && "$PC" merge "$T/$cmd-par" > /dev/null ||
        bad "$cmd through parallel -j 2 failed"
done
for d in compare-serial compare-par; do
    dropcols "$T/$d/table.csv" libdof_s povray_s libdof_cpu_s povray_cpu_s > "$T/$d.txt"
    cat "$T/$d/scenes.json" >> "$T/$d.txt"
done
[ "$(wc -l < "$T/compare-par/table.csv")" -eq 25 ] && cmp -s "$T/compare-serial.txt" "$T/compare-par.txt" &&
    ok "compare through parallel -j 2: table.csv (24 cards) and scenes.json equal the serial run's but for times" ||
    bad "compare through parallel: the tables differ from the serial run's"
for d in corpus-serial corpus-par; do
    dropcols "$T/$d/points.csv" wall_s wall_s_without_startup cpu_s startup_s on_front render_s \
        reconstruct_s > "$T/$d.txt"
    dropcols "$T/$d/summary.csv" libdof_s povray_s povray_best_time_ratio povray_best_setting \
        reconstruct_time_ratio adaptive_reconstruct_time_ratio ray_us reconstruct_breakeven \
        adaptive_reconstruct_breakeven >> "$T/$d.txt"
done
# 2 scenes x (libdof uniform, adaptive, reconstruct and adaptive-reconstruct
# at 4 and 64 spp, POV-Ray at 16)
[ "$(wc -l < "$T/corpus-par/points.csv")" -eq 19 ] && [ -s "$T/corpus-par/summary.md" ] &&
    [ -s "$T/corpus-par/seed-spheres-80x60.svg" ] && cmp -s "$T/corpus-serial.txt" "$T/corpus-par.txt" &&
    ok "corpus through parallel -j 2: points.csv (18 renders) and summary.csv equal the serial run's but for times" ||
    bad "corpus through parallel: the tables differ from the serial run's"

if [ $fails -ne 0 ]; then
    echo "jobs: $fails checks failed"
    exit 1
fi
echo "jobs: all checks passed"
