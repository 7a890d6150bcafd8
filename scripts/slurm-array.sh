#!/bin/sh
# One task of a Slurm job array runs one line of a povcompare job list
# (`povcompare compare|sweep|corpus ... --emit-jobs FILE`): task i runs line
# i, counted from 1, with sh, and exits with its status.
#
#   povcompare corpus ... --out DIR --emit-jobs jobs.txt
#   sbatch --array=1-$(wc -l < jobs.txt) --cpus-per-task=2 scripts/slurm-array.sh jobs.txt
#   povcompare merge DIR                      # once every task has ended
#
# Slurm starts each task in the directory sbatch ran in, so a relative
# jobs.txt works; every line begins with its own `cd`, and needs the hosts
# to see that directory and the tools at the same paths (a shared file
# system).  Without Slurm the same script runs a line locally:
#   SLURM_ARRAY_TASK_ID=3 scripts/slurm-array.sh jobs.txt
#SBATCH --job-name=povcompare
#SBATCH --output=povcompare-%A_%a.log
set -eu

if [ $# -ne 1 ] || [ "$1" = "--help" ] || [ "$1" = "-h" ]; then
    sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
    [ $# -eq 1 ] && exit 0
    exit 2
fi
list=$1
[ -r "$list" ] || { echo "slurm-array.sh: cannot read the job list '$list'" >&2; exit 2; }
task=${SLURM_ARRAY_TASK_ID:-}
case "$task" in
'' ) echo "slurm-array.sh: SLURM_ARRAY_TASK_ID is not set (submit with sbatch --array=1-N, or set it)" >&2; exit 2 ;;
*[!0-9]* ) echo "slurm-array.sh: SLURM_ARRAY_TASK_ID '$task' is not a line number" >&2; exit 2 ;;
esac
lines=$(wc -l < "$list")
if [ "$task" -lt 1 ] || [ "$task" -gt "$lines" ]; then
    echo "slurm-array.sh: task $task, but $list has lines 1-$lines (sbatch --array=1-$lines)" >&2
    exit 2
fi
line=$(sed -n "${task}p" "$list")
echo "slurm-array.sh: task $task of $lines on $(hostname)" >&2
exec sh -c "$line"
