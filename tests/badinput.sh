#!/bin/sh
# tests/badinput.sh [BUILD_DIR] - the bad-input table of doftrace and povcompare.
#
# Runs both tools on the bad inputs of tests/bad/ and on inputs generated
# here (huge, deeply nested or binary files), and checks for every case:
#   - the exit status is the documented one (doftrace: 1 scene, render or
#     output failure, 2 command line; povcompare: 2 bad input);
#   - no crash: the status is below 128 and stderr has no sanitizer report;
#   - exactly one message on stderr, which names the file and position
#     (FILE:LINE:COLUMN for scene errors) or the option (a pattern per case);
#     where povcompare quotes a failing renderer's log after its message,
#     exactly one line is its own;
#   - nothing is left in the case's working directory: no partial output
#     and no temporary file next to it.
# Prints a Markdown table (case | tool | exit | message) and
# "bad-input tests: N passed, M failed"; exits 1 if any case failed.
# Run from the repository root (make check does).  Needs a built doftrace and
# povcompare in BUILD_DIR/bin (default build).
set -u
B=${1:-build}
DT=$B/bin/doftrace
PC=$B/bin/povcompare
for t in "$DT" "$PC"; do
    if [ ! -x "$t" ]; then
        echo "badinput.sh: $t not found: build it first (make all)" >&2
        exit 2
    fi
done
case $DT in /*) ;; *) DT=$(pwd)/$DT ;; esac
case $PC in /*) ;; *) PC=$(pwd)/$PC ;; esac
ROOT=$(pwd)

TMP=$(mktemp -d "${TMPDIR:-/tmp}/badinput.XXXXXX") || exit 2
trap 'chmod -R u+rwx "$TMP" 2>/dev/null; rm -rf "$TMP"' EXIT INT TERM
chmod 755 "$TMP"

# Every run is limited to 60 s (a hang is a failure, status 124) through
# wrappers that exec the real tools (which name themselves in messages).
REAL_DT=$DT
REAL_PC=$PC
if command -v timeout > /dev/null 2>&1; then
    mkdir -p "$TMP/bin"
    printf '#!/bin/sh\nexec timeout 60 "%s" "$@"\n' "$REAL_DT" > "$TMP/bin/doftrace"
    printf '#!/bin/sh\nexec timeout 60 "%s" "$@"\n' "$REAL_PC" > "$TMP/bin/povcompare"
    chmod 755 "$TMP/bin" "$TMP/bin/doftrace" "$TMP/bin/povcompare"
    DT=$TMP/bin/doftrace
    PC=$TMP/bin/povcompare
fi
export LC_ALL=C
# sanitizer builds: report errors on stderr, where the checks look
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export ASAN_OPTIONS

pass=0
failed=0
n=0
TABLE="$TMP/table.md"
printf '| case | tool | exit | message |\n|---|---|---:|---|\n' > "$TABLE"

# Runs one case.  run NAME TOOL EXPECTED_EXIT PATTERN COMMAND
#   COMMAND is evaluated by the shell with $W set to a fresh, empty working
#   directory; PATTERN is an extended regular expression the (one) message
#   must match.  Set before the call: SETUP, a command run in $W's parent
#   shell first (its files are not "left behind"); LOG=1 to allow a quoted
#   renderer log after povcompare's message; KEEP, a pattern of files the
#   tool may leave (a complete intermediate image).
run() {
    name=$1 tool=$2 want=$3 pat=$4 cmd=$5
    n=$((n + 1))
    W=$TMP/case$n
    mkdir -p "$W"
    chmod 755 "$W"
    if [ -n "${SETUP:-}" ]; then
        ( cd "$ROOT" && eval "$SETUP" ) || echo "badinput.sh: setup of '$name' failed" >&2
    fi
    ( cd "$W" && chmod -R u+rwx . 2>/dev/null; find . -mindepth 1 | sort ) > "$TMP/before"
    if [ -n "${SETUP:-}" ]; then
        ( cd "$ROOT" && eval "$SETUP" ) > /dev/null 2>&1   # modes chmod just undid
    fi
    ( cd "$ROOT" && W=$W && eval "$cmd" ) > "$TMP/out" 2> "$TMP/err" < /dev/null
    got=$?
    why=""
    if [ "$got" -ge 124 ]; then
        case $got in
            124) why="timed out (60 s)" ;;
            126|127) why="could not be run (status $got)" ;;
            *) why="crashed (status $got)" ;;
        esac
    elif [ "$got" -ne "$want" ]; then
        why="exit $got, expected $want"
    fi
    if grep -E -q 'AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:|Segmentation fault|Assertion .* failed|core dumped' "$TMP/err"; then
        why="${why:+$why; }sanitizer or crash report on stderr"
    fi
    lines=$(grep -c . "$TMP/err")
    own=$(grep -c "^$tool: " "$TMP/err")
    first=$(grep -m1 . "$TMP/err")
    shown=$first
    if [ "${LOG:-0}" = 1 ]; then
        # the message and the first line of the quoted log, which says why
        shown="$first $(grep . "$TMP/err" | sed -n 2p)"
    fi
    if [ "${LOG:-0}" = 1 ]; then
        [ "$own" -eq 1 ] || why="${why:+$why; }$own messages of its own on stderr, expected 1"
    elif [ "$lines" -ne 1 ]; then
        why="${why:+$why; }$lines lines on stderr, expected 1"
    fi
    case $first in
        "$tool: "*) ;;
        *) why="${why:+$why; }the message does not start with '$tool: '" ;;
    esac
    if ! printf '%s\n' "$first" | grep -E -q -- "$pat"; then
        why="${why:+$why; }the message does not match /$pat/"
    fi
    chmod -R u+rwx "$W" 2>/dev/null
    ( cd "$W" && find . -mindepth 1 | sort ) > "$TMP/after"
    left=$(comm -13 "$TMP/before" "$TMP/after" | grep -v -E "${KEEP:-^$}" | tr '\n' ' ')
    [ -z "$left" ] || why="${why:+$why; }left behind: $left"
    msg=$(printf '%s' "$shown" | sed -e "s|$TMP/case[0-9]*|\$W|g" -e "s|$TMP|\$TMP|g" \
                                     -e 's/|/\\|/g' | cut -c1-220)
    if [ -z "$why" ]; then
        pass=$((pass + 1))
        printf '| %s | %s | %s | %s |\n' "$name" "$tool" "$got" "$msg" >> "$TABLE"
    else
        failed=$((failed + 1))
        printf '| %s | %s | %s | **FAIL: %s** %s |\n' "$name" "$tool" "$got" "$why" "$msg" >> "$TABLE"
        {
            echo "badinput.sh: FAIL: $name: $why"
            echo "  command: $cmd"
            sed -n '1,8s/^/  stderr: /p' "$TMP/err"
        } >&2
    fi
    LOG=0
    KEEP=""
    SETUP=""
}

# Runs a command as an unprivileged user when we are root (for whom no
# directory is read-only); plain otherwise.
as_user() {
    if [ "$(id -u)" = 0 ]; then
        if command -v setpriv > /dev/null 2>&1; then
            setpriv --reuid=65534 --regid=65534 --clear-groups "$@"
        else
            echo "badinput.sh: running as root without setpriv: cannot test a read-only directory" >&2
            return 99
        fi
    else
        "$@"
    fi
}

# Whether a binary is built with AddressSanitizer (which reserves terabytes
# of address space, so a ulimit -v test cannot run under it).
is_asan() { grep -q -a __asan_init "$1" 2>/dev/null; }

# ------------------------------------------------------------ generated inputs
G=$TMP/gen
mkdir -p "$G"
chmod 755 "$G"
# 4 KiB of binary junk from a fixed-seed linear congruential generator
awk 'BEGIN { x = 12345; for (i = 0; i < 4096; i++) {
    x = (x * 1103515245 + 12345) % 2147483648; printf "%c", int(x / 65536) % 256 } }' > "$G/junk.pov"
head -c 100000 /dev/zero | tr '\0' '{' > "$G/braces.pov"
{ printf '#declare A = '; head -c 100000 /dev/zero | tr '\0' '('; printf '1;\n'; } > "$G/parens.pov"
awk 'BEGIN { for (i = 0; i < 100000; i++) print "#ifndef (X)" }' > "$G/ifdefs.pov"
head -c 100000 /dev/zero | sed 's|\x0|/*|g' > "$G/comments.pov"
# past DOF_MAX_SCENE_BYTES (64 MiB): sparse, so it costs no disk
truncate -s 65M "$G/huge.pov"
printf '#include "%s"\n' "$G/huge.pov" > "$G/huge-include.pov"
# past DOF_MAX_LIGHTS and DOF_MAX_OBJECTS
awk 'BEGIN { for (i = 0; i <= 1024; i++) print "light_source { <0, 5, 0> rgb 1 }" }' > "$G/lights.pov"
awk 'BEGIN { for (i = 0; i <= 1000000; i++) print "box{0,1}" }' > "$G/objects.pov"
# a fake POV-Ray that fails after writing part of its image (+O...)
cat > "$G/povray-fails" <<'EOF'
#!/bin/sh
for a in "$@"; do case $a in +O*) printf 'partial' > "${a#+O}" ;; esac; done
echo "File 'card.pov' line 1: Parse Error: a fake POV-Ray refuses this scene" >&2
exit 1
EOF
# one that exits 0 without writing an image, and one that cannot be executed
printf '#!/bin/sh\nexit 0\n' > "$G/povray-silent"
printf '#!/nonexistent/interpreter\n' > "$G/povray-broken"
chmod 755 "$G/povray-fails" "$G/povray-silent" "$G/povray-broken"

# a real image and broken copies of it, for povcompare measure
if ! "$REAL_DT" tests/bad/card.pov -L scenes -W 160 -H 120 -s 16 -q -o "$G/card.exr" 2> "$TMP/err"; then
    echo "badinput.sh: cannot render tests/bad/card.pov:" >&2
    cat "$TMP/err" >&2
    exit 2
fi
size=$(wc -c < "$G/card.exr")
head -c $((size / 2)) "$G/card.exr" > "$G/truncated.exr"
head -c 100 "$G/card.exr" > "$G/truncated-header.exr"
mkdir -p "$G/dir.exr"
chmod 755 "$G"/*

S="-L scenes -W 32 -H 24"

# ------------------------------------------------------------ doftrace: scenes
run "truncated scene (cut mid-object)" doftrace 1 '^doftrace: tests/bad/truncated\.pov:5:25: expected an expression' \
    '"$DT" tests/bad/truncated.pov $S -o "$W/out.exr"'
run "binary junk (4 KiB, fixed seed)" doftrace 1 '^doftrace: [^ ]*/gen/junk\.pov:1:1: unexpected byte 0xDC' \
    '"$DT" "$G/junk.pov" $S -o "$W/out.exr"'
run "binary data after text (tests/scenes-bad)" doftrace 1 '^doftrace: tests/scenes-bad/binary\.pov:2:[0-9]+: unexpected byte' \
    '"$DT" tests/scenes-bad/binary.pov $S -o "$W/out.exr"'
run "100000 nested '{'" doftrace 1 "^doftrace: [^ ]*/braces\\.pov:1:1: unexpected '\\{'" \
    '"$DT" "$G/braces.pov" $S -o "$W/out.exr"'
run "100000 nested '('" doftrace 1 '^doftrace: [^ ]*/parens\.pov:1:[0-9]+: nesting deeper than 256 .*DOF_MAX_NESTING' \
    '"$DT" "$G/parens.pov" $S -o "$W/out.exr"'
run "100000 nested #ifndef" doftrace 1 '^doftrace: [^ ]*/ifdefs\.pov:257:1: conditionals nested deeper than 256' \
    '"$DT" "$G/ifdefs.pov" $S -o "$W/out.exr"'
run "100000 nested comments" doftrace 1 '^doftrace: [^ ]*/comments\.pov:1:1: unterminated comment' \
    '"$DT" "$G/comments.pov" $S -o "$W/out.exr"'
run "enormous number (1e999)" doftrace 1 "^doftrace: tests/bad/huge-number\\.pov:4:21: number '1e999' is too large" \
    '"$DT" tests/bad/huge-number.pov $S -o "$W/out.exr"'
run "NaN radius (inf - inf)" doftrace 1 "^doftrace: tests/bad/nan-radius\\.pov:6:25: value is not finite" \
    '"$DT" tests/bad/nan-radius.pov $S -o "$W/out.exr"'
run "negative radius" doftrace 1 '^doftrace: tests/bad/negative-radius\.pov:4:21: sphere radius must be .* got -0\.5' \
    '"$DT" tests/bad/negative-radius.pov $S -o "$W/out.exr"'
run "degenerate box" doftrace 1 '^doftrace: tests/bad/degenerate-box\.pov:4:20: degenerate box' \
    '"$DT" tests/bad/degenerate-box.pov $S -o "$W/out.exr"'
run "zero-length plane normal" doftrace 1 "^doftrace: tests/bad/zero-normal\\.pov:4:9: the plane's normal must be non-zero" \
    '"$DT" tests/bad/zero-normal.pov $S -o "$W/out.exr"'
run "unknown keyword (torus)" doftrace 1 "^doftrace: tests/bad/unknown-keyword\\.pov:4:1: unsupported keyword 'torus'" \
    '"$DT" tests/bad/unknown-keyword.pov $S -o "$W/out.exr"'
run "misspelt keyword (pigmnet)" doftrace 1 "^doftrace: tests/bad/misspelt-keyword\\.pov:4:25: undeclared identifier 'pigmnet'" \
    '"$DT" tests/bad/misspelt-keyword.pov $S -o "$W/out.exr"'
run "missing include" doftrace 1 '^doftrace: tests/bad/missing-include\.pov:4:1: cannot find include file "no-such-file\.inc"; searched' \
    '"$DT" tests/bad/missing-include.pov $S -o "$W/out.exr"'
run "include recursion (a -> b -> a)" doftrace 1 '^doftrace: tests/bad/recursion-b\.inc:2:1: include recursion' \
    '"$DT" tests/bad/recursion-a.pov $S -o "$W/out.exr"'
run "includes nested past 16" doftrace 1 ':3:1: includes nested deeper than 16 files \(DOF_MAX_INCLUDE_DEPTH\)' \
    '"$DT" tests/scenes-bad/deep.pov $S -o "$W/out.exr"'
run "scene past 64 MiB (sparse file)" doftrace 1 '^doftrace: [^ ]*/huge\.pov: the scene file is larger than 67108864 bytes' \
    '"$DT" "$G/huge.pov" $S -o "$W/out.exr"'
run "include past 64 MiB" doftrace 1 '^doftrace: [^ ]*/huge-include\.pov:1:1: include file .* is larger than 67108864 bytes' \
    '"$DT" "$G/huge-include.pov" $S -o "$W/out.exr"'
# the language (docs/language.md): every construct's bad forms
run "unterminated #if" doftrace 1 "^doftrace: tests/bad/lang-unterminated-if\\.pov:3:1: unterminated #if: the file ends before its #end" \
    '"$DT" tests/bad/lang-unterminated-if.pov $S -o "$W/out.exr"'
run "unterminated #while" doftrace 1 "^doftrace: tests/bad/lang-unterminated-while\\.pov:3:1: unterminated #while: the file ends before its #end" \
    '"$DT" tests/bad/lang-unterminated-while.pov $S -o "$W/out.exr"'
run "unterminated #macro" doftrace 1 "^doftrace: tests/bad/lang-unterminated-macro\\.pov:2:1: unterminated #macro: the file ends before its #end" \
    '"$DT" tests/bad/lang-unterminated-macro.pov $S -o "$W/out.exr"'
run "macro: too few arguments" doftrace 1 "^doftrace: tests/bad/lang-macro-args\\.pov:5:15: too few arguments: macro 'Card' takes 2, got 1" \
    '"$DT" tests/bad/lang-macro-args.pov $S -o "$W/out.exr"'
run "macro: too many arguments" doftrace 1 "^doftrace: tests/bad/lang-macro-too-many\\.pov:5:17: too many arguments: macro 'Card' takes 1" \
    '"$DT" tests/bad/lang-macro-too-many.pov $S -o "$W/out.exr"'
run "runaway recursion (98 nested calls)" doftrace 1 "^doftrace: tests/bad/lang-recursion\\.pov:3:3: macro calls and include files nested deeper than 98" \
    '"$DT" tests/bad/lang-recursion.pov $S -o "$W/out.exr"'
run "endless #while (1000000 tokens)" doftrace 1 "^doftrace: tests/bad/lang-endless-while\\.pov:4:1: more than 1000000 tokens read in loops and macros" \
    '"$DT" tests/bad/lang-endless-while.pov $S -o "$W/out.exr"'
run "#for with step 0" doftrace 1 "^doftrace: tests/bad/lang-for-step\\.pov:2:17: the #for step must not be 0" \
    '"$DT" tests/bad/lang-for-step.pov $S -o "$W/out.exr"'
run "#break outside #switch" doftrace 1 "^doftrace: tests/bad/lang-break\\.pov:4:3: #break outside a #switch, #while or #for" \
    '"$DT" tests/bad/lang-break.pov $S -o "$W/out.exr"'
run "#case outside #switch" doftrace 1 "^doftrace: tests/bad/lang-case\\.pov:2:1: #case outside a #switch" \
    '"$DT" tests/bad/lang-case.pov $S -o "$W/out.exr"'
run "#elseif after #else" doftrace 1 "^doftrace: tests/bad/lang-elseif\\.pov:3:3: #elseif after the #else of the #if at line 2, column 1" \
    '"$DT" tests/bad/lang-elseif.pov $S -o "$W/out.exr"'
run "array index out of range" doftrace 1 "^doftrace: tests/bad/lang-array-index\\.pov:5:17: array index 3 is out of range for 'Pos': dimension 1 has 3 elements \\(0 to 2\\)" \
    '"$DT" tests/bad/lang-array-index.pov $S -o "$W/out.exr"'
run "array element not initialised" doftrace 1 "^doftrace: tests/bad/lang-array-uninit\\.pov:4:11: this element of array 'Pos' is not initialised" \
    '"$DT" tests/bad/lang-array-uninit.pov $S -o "$W/out.exr"'
run "array initialiser too long" doftrace 1 "^doftrace: tests/bad/lang-array-init\\.pov:2:33: the array's initialiser has more than the 2 elements" \
    '"$DT" tests/bad/lang-array-init.pov $S -o "$W/out.exr"'
run "difference" doftrace 1 "^doftrace: tests/bad/lang-difference\\.pov:2:1: 'difference' is not supported .*supported objects: sphere, box, plane, union, merge, object, light_source" \
    '"$DT" tests/bad/lang-difference.pov $S -o "$W/out.exr"'
run "intersection in a #declare" doftrace 1 "^doftrace: tests/bad/lang-intersection\\.pov:2:17: 'intersection' is not supported" \
    '"$DT" tests/bad/lang-intersection.pov $S -o "$W/out.exr"'
run "cylinder in a union" doftrace 1 "^doftrace: tests/bad/lang-cylinder\\.pov:4:3: unsupported object 'cylinder'; supported objects: sphere, box, plane, union, merge, object" \
    '"$DT" tests/bad/lang-cylinder.pov $S -o "$W/out.exr"'
run "merge of transparent objects" doftrace 1 "^doftrace: tests/bad/lang-merge-glass\\.pov:2:1: merge of transparent objects is not supported" \
    '"$DT" tests/bad/lang-merge-glass.pov $S -o "$W/out.exr"'
run "undeclared texture { T }" doftrace 1 "^doftrace: tests/bad/lang-texture-ident\\.pov:3:13: undeclared identifier 'Chrome_Metal' in texture" \
    '"$DT" tests/bad/lang-texture-ident.pov $S -o "$W/out.exr"'
run "object { FLOAT }" doftrace 1 "^doftrace: tests/bad/lang-object-float\\.pov:3:10: 'R' is a float or vector, not an object" \
    '"$DT" tests/bad/lang-object-float.pov $S -o "$W/out.exr"'
run "sqrt of a negative number" doftrace 1 "^doftrace: tests/bad/lang-sqrt\\.pov:2:19: sqrt needs a value of at least 0, got -1" \
    '"$DT" tests/bad/lang-sqrt.pov $S -o "$W/out.exr"'
run "#error" doftrace 1 "^doftrace: tests/bad/lang-error\\.pov:4:3: #error: N must be at most 2$" \
    '"$DT" tests/bad/lang-error.pov $S -o "$W/out.exr"'
run "unknown colour name" doftrace 1 "^doftrace: tests/bad/lang-colour-name\\.pov:3:41: undeclared identifier 'Redd' in a colour" \
    '"$DT" tests/bad/lang-colour-name.pov $S -o "$W/out.exr"'
run "#ifdef without parentheses" doftrace 1 "^doftrace: tests/bad/lang-ifdef-parens\\.pov:2:8: expected '\\(' after #ifdef, found 'Red'" \
    '"$DT" tests/bad/lang-ifdef-parens.pov $S -o "$W/out.exr"'
run "a string for a number" doftrace 1 "^doftrace: tests/bad/lang-string-number\\.pov:3:21: expected an expression .*found the string \"R\"" \
    '"$DT" tests/bad/lang-string-number.pov $S -o "$W/out.exr"'
run "rgb with 4 components" doftrace 1 "^doftrace: tests/bad/lang-rgb-four\\.pov:2:18: rgb takes 3 components, found 4" \
    '"$DT" tests/bad/lang-rgb-four.pov $S -o "$W/out.exr"'
run "#version 3.5 in the scene file" doftrace 1 "^doftrace: tests/bad/lang-version\\.pov:1:10: #version 3.5 is not supported in the scene file" \
    '"$DT" tests/bad/lang-version.pov $S -o "$W/out.exr"'
run "#debug of a string expression" doftrace 1 "^doftrace: tests/bad/lang-debug-expr\\.pov:2:8: expected a string in double quotes after #debug, found 'concat'" \
    '"$DT" tests/bad/lang-debug-expr.pov $S -o "$W/out.exr"'
run "1025 lights" doftrace 1 '^doftrace: [^ ]*/lights\.pov:1025:1: more than 1024 lights \(DOF_MAX_LIGHTS\)' \
    '"$DT" "$G/lights.pov" $S -o "$W/out.exr"'
run "1000001 objects" doftrace 1 '^doftrace: [^ ]*/objects\.pov:1000001:1: more than 1000000 objects \(DOF_MAX_OBJECTS\)' \
    '"$DT" "$G/objects.pov" $S -o "$W/out.exr"'
run "missing scene file" doftrace 1 '^doftrace: tests/bad/no-such-scene\.pov: cannot open the scene file: No such file or directory' \
    '"$DT" tests/bad/no-such-scene.pov $S -o "$W/out.exr"'
run "directory given as scene" doftrace 1 '^doftrace: tests/bad: cannot read the scene file: Is a directory' \
    '"$DT" tests/bad $S -o "$W/out.exr"'
run "scene without a camera" doftrace 1 '^doftrace: tests/bad/no-camera\.pov: the scene has no camera' \
    '"$DT" tests/bad/no-camera.pov $S -o "$W/out.exr"'
run "invalid camera (focus inside f)" doftrace 1 '^doftrace: tests/bad/bad-camera\.pov:9:1: invalid libdof\.inc camera: the focus-breathing model' \
    '"$DT" tests/bad/bad-camera.pov $S -o "$W/out.exr"'

# ------------------------------------------------------------ doftrace: command line
C="tests/bad/card.pov -L scenes"
run "-W 0" doftrace 2 "^doftrace: -W expects a whole number from 1 to 65536, got '0'" \
    '"$DT" $C -W 0 -o "$W/out.exr"'
run "-W 70000" doftrace 2 "^doftrace: -W expects a whole number from 1 to 65536, got '70000'" \
    '"$DT" $C -W 70000 -o "$W/out.exr"'
run "-H -5" doftrace 2 "^doftrace: -H expects a whole number from 1 to 65536, got '-5'" \
    '"$DT" $C -H -5 -o "$W/out.exr"'
run "-W abc" doftrace 2 "^doftrace: -W expects a whole number from 1 to 65536, got 'abc'" \
    '"$DT" $C -W abc -o "$W/out.exr"'
run "-W 65536 -H 65536 (pixel cap)" doftrace 2 '^doftrace: an image of 65536 x 65536 pixels exceeds the limit of 268435456 pixels' \
    '"$DT" $C -W 65536 -H 65536 -o "$W/out.exr"'
run "-s 0" doftrace 2 "^doftrace: -s expects a whole number from 1 to 1048576, got '0'" \
    '"$DT" $C -W 32 -H 24 -s 0 -o "$W/out.exr"'
run "-s 2000000" doftrace 2 "^doftrace: -s expects a whole number from 1 to 1048576, got '2000000'" \
    '"$DT" $C -W 32 -H 24 -s 2000000 -o "$W/out.exr"'
run "-t 0" doftrace 2 "^doftrace: -t expects a whole number from 1 to 256, got '0'" \
    '"$DT" $C -W 32 -H 24 -t 0 -o "$W/out.exr"'
run "--sampler bogus" doftrace 2 "^doftrace: --sampler expects jittered or random, got 'bogus'" \
    '"$DT" $C -W 32 -H 24 --sampler bogus -o "$W/out.exr"'
run "--margin x" doftrace 2 "^doftrace: --margin expects auto or a whole number of pixels from 0 to 16384, got 'x'" \
    '"$DT" $C -W 32 -H 24 --reconstruct --margin x -o "$W/out.exr"'
run "--margin without a value" doftrace 2 "^doftrace: --margin expects auto or a whole number of pixels from 0 to 16384, got nothing" \
    '"$DT" $C -W 32 -H 24 --reconstruct -o "$W/out.exr" --margin'
run "--margin without --reconstruct" doftrace 2 "^doftrace: --views, --max-views, --margin, --fallback-below and --first-order are for --reconstruct" \
    '"$DT" $C -W 32 -H 24 --margin 4 -o "$W/out.exr"'
run "--first-order without --reconstruct" doftrace 2 "^doftrace: --views, --max-views, --margin, --fallback-below and --first-order are for --reconstruct" \
    '"$DT" $C -W 32 -H 24 --first-order -o "$W/out.exr"'
run "--margin past the side limit" doftrace 2 "^doftrace: --margin 300: the 65600 x 624 pixels traced exceed the limit of 65536 on a side" \
    '"$DT" $C -W 65000 -H 24 --reconstruct --margin 300 -o "$W/out.exr"'
run "--margin past the pixel cap" doftrace 2 "^doftrace: --margin 300: the 16600 x 16600 pixels traced exceed the limit of 268435456 pixels" \
    '"$DT" $C -W 16000 -H 16000 --reconstruct --margin 300 -o "$W/out.exr"'
run "unknown option" doftrace 2 "^doftrace: unknown option '--bogus'" \
    '"$DT" $C -W 32 -H 24 --bogus -o "$W/out.exr"'
run "missing -o" doftrace 2 '^doftrace: no output file given: use -o OUT\.exr' \
    '"$DT" $C -W 32 -H 24'
run "-o without a value" doftrace 2 '^doftrace: -o needs a file name' \
    '"$DT" $C -W 32 -H 24 -o'
run "no scene given" doftrace 2 '^doftrace: no scene file given' \
    '"$DT" -W 32 -H 24 -o "$W/out.exr"'
run "two scenes given" doftrace 2 "^doftrace: more than one scene given \\('tests/bad/card.pov' and 'tests/bad/no-card.pov'\\)" \
    '"$DT" $C tests/bad/no-card.pov -W 32 -H 24 -o "$W/out.exr"'
run "Declare= with a non-number" doftrace 2 "^doftrace: command line: declaration 'DOF_Focus=abc': the value must be a number" \
    '"$DT" $C -W 32 -H 24 Declare=DOF_Focus=abc -o "$W/out.exr"'

# ------------------------------------------------------------ doftrace: output and memory
run "unwritable output (/nonexistent-dir/out.exr)" doftrace 1 "^doftrace: /nonexistent-dir/out\\.exr: cannot write the output file: directory '/nonexistent-dir': No such file or directory" \
    '"$DT" $C -W 32 -H 24 -o /nonexistent-dir/out.exr'
SETUP='mkdir -p "$W/ro" && chmod 555 "$W/ro"'
run "output in a read-only directory" doftrace 1 "^doftrace: [^ ]*/ro/out\\.exr: cannot write the output file: directory '[^']*/ro': Permission denied" \
    'as_user "$DT" "$ROOT/tests/bad/card.pov" -L "$ROOT/scenes" -W 32 -H 24 -o "$W/ro/out.exr"'
SETUP='mkdir -p "$W/sub"'
run "output path is a directory" doftrace 1 '^doftrace: [^ ]*/sub: cannot write the output file: it is a directory' \
    '"$DT" $C -W 32 -H 24 -o "$W/sub"'
SETUP='mkfifo "$W/fifo"'
run "output path is a FIFO (not replaced)" doftrace 1 '^doftrace: [^ ]*/fifo: cannot write the output file: it is not a regular file' \
    '"$DT" $C -W 32 -H 24 -o "$W/fifo"; rc=$?; [ -p "$W/fifo" ] || echo "badinput.sh: the FIFO was replaced" >&2; exit $rc'
run "output under a regular file" doftrace 1 "^doftrace: tests/bad/card\\.pov/out\\.exr: cannot write the output file: 'tests/bad/card\\.pov' is not a directory" \
    '"$DT" $C -W 32 -H 24 -o tests/bad/card.pov/out.exr'
if is_asan "$REAL_DT"; then
    echo "badinput.sh: $REAL_DT is built with AddressSanitizer: skipping the two ulimit -v cases" >&2
else
    run "out of memory (ulimit -v 200000, 16384 x 16384)" doftrace 1 '^doftrace: out of memory: a 16384 x 16384 image needs 5\.00 GiB' \
        '(ulimit -v 200000 && exec "$DT" $C -W 16384 -H 16384 -o "$W/out.exr")'
    run "reader out of memory (ulimit -v 200000, 1000001 objects)" doftrace 1 '^doftrace: [^ ]*/objects\.pov: out of memory while reading the scene' \
        '(ulimit -v 200000 && exec "$DT" "$G/objects.pov" $S -o "$W/out.exr")'
fi

# ------------------------------------------------------------ povcompare measure
M="measure tests/bad/card.pov"
run "measure: truncated EXR" povcompare 2 '^povcompare: [^ ]*/truncated\.exr: cannot be decoded: it is truncated or corrupt' \
    '"$PC" $M "$G/truncated.exr" -L scenes'
run "measure: EXR cut in its header" povcompare 2 '^povcompare: [^ ]*/truncated-header\.exr: cannot be decoded: its OpenEXR header' \
    '"$PC" $M "$G/truncated-header.exr" -L scenes'
run "measure: not an EXR (a .pov)" povcompare 2 '^povcompare: tests/bad/card\.pov: is not an OpenEXR file' \
    '"$PC" $M tests/bad/card.pov -L scenes'
run "measure: binary junk as the image" povcompare 2 '^povcompare: [^ ]*/junk\.pov: is not an OpenEXR file' \
    '"$PC" $M "$G/junk.pov" -L scenes'
run "measure: a directory as the image" povcompare 2 '^povcompare: [^ ]*/dir\.exr: is a directory' \
    '"$PC" $M "$G/dir.exr" -L scenes'
run "measure: missing image" povcompare 2 '^povcompare: [^ ]*/no-such\.exr: cannot be opened: No such file or directory' \
    '"$PC" $M "$G/no-such.exr" -L scenes'
run "measure: EXR size differs from --size" povcompare 2 '^povcompare: [^ ]*/card\.exr is 160x120 but --size says 320x240' \
    '"$PC" $M "$G/card.exr" --size 320x240 -L scenes'
run "measure: --size 0x0" povcompare 2 "^povcompare: --size expects WxH with sides 1\\.\\.65536, got '0x0'" \
    '"$PC" $M "$G/card.exr" --size 0x0 -L scenes'
run "measure: scene with no card" povcompare 2 '^povcompare: tests/bad/no-card\.pov: no measurable card' \
    '"$PC" measure tests/bad/no-card.pov "$G/card.exr" -L scenes'
run "measure: card off-screen" povcompare 2 '^povcompare: tests/bad/card-offscreen\.pov:4: card01 \(its blur\) reaches past the image border' \
    '"$PC" measure tests/bad/card-offscreen.pov "$G/card.exr" -L scenes'
run "measure: cards overlap each other's blur" povcompare 2 '^povcompare: tests/bad/cards-overlap\.pov:4: card01 is too close to another card' \
    '"$PC" measure tests/bad/cards-overlap.pov "$G/card.exr" -L scenes'
run "measure: bad scene (truncated)" povcompare 2 '^povcompare: tests/bad/truncated\.pov:5:25: expected an expression' \
    '"$PC" measure tests/bad/truncated.pov "$G/card.exr" -L scenes'
run "measure: missing scene" povcompare 2 '^povcompare: tests/bad/no-such-scene\.pov: cannot open the scene file' \
    '"$PC" measure tests/bad/no-such-scene.pov "$G/card.exr" -L scenes'
run "measure: unwritable --out (under a file)" povcompare 2 '^povcompare: tests/bad/card\.pov/out: cannot create directory: Not a directory' \
    '"$PC" $M "$G/card.exr" -L scenes --out tests/bad/card.pov/out'
SETUP='mkdir -p "$W/ro" && chmod 555 "$W/ro"'
run "measure: --out in a read-only directory" povcompare 2 '^povcompare: [^ ]*/ro/out: cannot create directory: Permission denied' \
    'as_user "$PC" measure "$ROOT/tests/bad/card.pov" "$G/card.exr" -L "$ROOT/scenes" --out "$W/ro/out"'
SETUP=': > "$W/file"'
run "measure: --out is a file" povcompare 2 '^povcompare: [^ ]*/file: not a writable directory' \
    '"$PC" $M "$G/card.exr" -L scenes --out "$W/file"'
run "measure: one argument" povcompare 2 '^povcompare: measure needs SCENE\.pov and IMAGE\.exr' \
    '"$PC" measure tests/bad/card.pov'
run "measure: unknown option" povcompare 2 "^povcompare: unknown option '--bogus'" \
    '"$PC" $M "$G/card.exr" --bogus'
run "measure: --filter bogus" povcompare 2 '^povcompare: --filter: ' \
    '"$PC" $M "$G/card.exr" -L scenes --filter bogus'
run "measure: --declare with an expression" povcompare 2 "^povcompare: --declare expects Name=decimal-number" \
    '"$PC" $M "$G/card.exr" -L scenes --declare DOF_Focus=1/2'

# ------------------------------------------------------------ povcompare compare
run "compare: --povray /nonexistent" povcompare 2 "^povcompare: POV-Ray \\('/nonexistent'\\) was not found" \
    '"$PC" compare tests/bad/card.pov --out "$W/out" --size 160x120 --spp 4 -L scenes --povray /nonexistent'
LOG=1 KEEP='^\./out$|^\./out/images$|^\./out/images/card-libdof\.exr$'
run "compare: POV-Ray fails (fake, exit 1, partial image)" povcompare 2 '^povcompare: POV-Ray failed on card' \
    '"$PC" compare tests/bad/card.pov --out "$W/out" --size 160x120 --spp 4 -L scenes --quiet --povray "$G/povray-fails"'
LOG=1 KEEP='^\./out$|^\./out/images$|^\./out/images/card-libdof\.exr$'
run "compare: POV-Ray exits 0 without an image" povcompare 2 '^povcompare: POV-Ray failed on card' \
    '"$PC" compare tests/bad/card.pov --out "$W/out" --size 160x120 --spp 4 -L scenes --quiet --povray "$G/povray-silent"'
LOG=1 KEEP='^\./out$|^\./out/images$|^\./out/images/card-libdof\.exr$'
run "compare: POV-Ray cannot be executed (bad #! line)" povcompare 2 '^povcompare: POV-Ray failed on card' \
    '"$PC" compare tests/bad/card.pov --out "$W/out" --size 160x120 --spp 4 -L scenes --quiet --povray "$G/povray-broken"'
run "compare: unwritable --out" povcompare 2 '^povcompare: tests/bad/card\.pov/out/images: cannot create directory: Not a directory' \
    '"$PC" compare tests/bad/card.pov --out tests/bad/card.pov/out --size 160x120 -L scenes --povray "$G/povray-fails"'
run "compare: --doftrace /nonexistent" povcompare 2 "^povcompare: libdof's renderer '/nonexistent' was not found" \
    '"$PC" compare tests/bad/card.pov --out "$W/out" --only libdof --doftrace /nonexistent'
run "compare: no --out" povcompare 2 '^povcompare: compare needs --out DIR' \
    '"$PC" compare tests/bad/card.pov --only libdof'
KEEP='^\./out$|^\./out/images$'
run "compare: bad scene" povcompare 2 '^povcompare: tests/bad/degenerate-box\.pov:4:20: degenerate box' \
    '"$PC" compare tests/bad/degenerate-box.pov --out "$W/out" --size 160x120 -L scenes --only libdof'
run "sweep: --methods names no method" povcompare 2 "^povcompare: --methods: no method 'jitterd-disk'; this sweep has libdof-random-square " \
    '"$PC" sweep tests/bad/card.pov --out "$W/out" --methods libdof-disk-jittered,jitterd-disk'
# every command reads its numbers whole and in range
run "compare: --spp with trailing junk" povcompare 2 "^povcompare: --spp expects an integer 1\\.\\.1048576, got '4x'" \
    '"$PC" compare tests/bad/card.pov --out "$W/out" --spp 4x'
run "parity: --min-psnr with trailing junk" povcompare 2 "^povcompare: --min-psnr expects a number >= 0, got '65dB'" \
    '"$PC" parity tests/bad/card.pov --min-psnr 65dB'
run "parity: --blur-tolerance with trailing junk" povcompare 2 "^povcompare: --blur-tolerance expects A or A,B with A, B >= 0, got '4,0\\.01x'" \
    '"$PC" parity tests/bad/card.pov --blur --blur-tolerance 4,0.01x'
run "sweep: --repeat out of range" povcompare 2 "^povcompare: --repeat expects an integer 1\\.\\.15, got '0'" \
    '"$PC" sweep tests/bad/card.pov --out "$W/out" --repeat 0'
run "unknown command" povcompare 2 "^povcompare: unknown command 'frobnicate'" \
    '"$PC" frobnicate'

cat "$TABLE"
echo
echo "bad-input tests: $pass passed, $failed failed"
[ "$failed" -eq 0 ]
