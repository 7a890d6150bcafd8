#!/bin/sh
# povcompare measure's exit status and verdict on real doftrace renders of
# ladder-polygon (720 x 480, 64 spp): the right image passes (exit 0), the
# aperture turned by 36 deg and a doubled aperture fail (exit 1) and name
# the cause, --report-only turns the verdict off (exit 0), the spp comes
# from the EXR or --spp, and --renderer names the columns.
# Usage: tests/measure_cli.sh BUILD_DIR
set -u
B=${1:-build}
PC=$B/bin/povcompare
DT=$B/bin/doftrace
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
pass=0
fail=0
check() { # name, condition status
    if [ "$2" -eq 0 ]; then pass=$((pass + 1)); echo "PASS $1"; else fail=$((fail + 1)); echo "FAIL $1"; fi
}
render() { # out, extra declares
    out=$1
    shift
    "$DT" scenes/ladder-polygon.pov -o "$out" -W 720 -H 480 -s 64 -L scenes "$@" > /dev/null 2>&1
}
render "$W/right.exr" || { echo "FAIL doftrace"; exit 1; }
render "$W/turned.exr" Declare=DOF_Rotation=36
render "$W/wide.exr" Declare=DOF_FNumber=0.7

"$PC" measure scenes/ladder-polygon.pov "$W/right.exr" -L scenes --renderer mine --out "$W/o" > "$W/right.txt"
s=$?
check "right image: exit 0 ($s)" $([ $s -eq 0 ] && grep -q '^verdict: pass' "$W/right.txt"; echo $?)
check "spp read from the EXR" $(grep -q '^renderer mine, 64 spp' "$W/right.txt"; echo $?)
check "--renderer names the columns" $(head -1 "$W/o/table.csv" | grep -q 'mine_coc_px,mine_err_px'; echo $?)
check "table.json names the renderer" $(grep -q '"renderer": "mine", "spp": 64' "$W/o/table.json"; echo $?)

"$PC" measure scenes/ladder-polygon.pov "$W/turned.exr" -L scenes > "$W/turned.txt"
s=$?
check "turned aperture: exit 1 ($s)" $([ $s -eq 1 ]; echo $?)
check "turned aperture named" $(grep -q '^aperture: wrong aperture rotation.*36 deg = 180/5' "$W/turned.txt"; echo $?)

"$PC" measure scenes/ladder-polygon.pov "$W/turned.exr" -L scenes --report-only --spp 99 > "$W/ro.txt"
s=$?
check "--report-only: exit 0 ($s)" $([ $s -eq 0 ] && grep -q '^verdict: FAIL (--report-only' "$W/ro.txt"; echo $?)
check "--spp is what the table shows" $(grep -q '^renderer measured, 99 spp' "$W/ro.txt"; echo $?)

"$PC" measure scenes/ladder-polygon.pov "$W/wide.exr" -L scenes > "$W/wide.txt"
s=$?
check "doubled aperture: exit 1 ($s)" $([ $s -eq 1 ] && grep -q '^verdict: FAIL' "$W/wide.txt"; echo $?)

"$PC" measure scenes/ladder-polygon.pov "$W/right.exr" -L scenes --renderer 'Bad Name' > /dev/null 2>&1
s=$?
check "bad --renderer: exit 2 ($s)" $([ $s -eq 2 ]; echo $?)

echo "measure CLI tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
