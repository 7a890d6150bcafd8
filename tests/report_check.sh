#!/bin/sh
# Checks a report page (povcompare report DIR) as a reader sees it: Debian's
# headless Chromium loads DIR/index.html from disk, its on-load self-check
# (every <img> loaded with a non-zero natural width, every data table with a
# body row) must leave data-selfcheck="ok" on <body>, a screenshot must come
# out non-empty, and the page must name no http:// or https:// URL (it is
# self-contained).  Then a negative control: a copy of the report with one PNG
# deleted must fail the same check, so this test is known to be able to fail.
#
#   tests/report_check.sh DIR         (DIR holds index.html; writes DIR/screenshot.png)
#
# Needs chromium (Debian 12: apt-get install -y chromium).
set -eu

dir=${1:?usage: tests/report_check.sh DIR}
dir=$(cd "$dir" && pwd)

CHROMIUM=${CHROMIUM:-}
if [ -z "$CHROMIUM" ]; then
    for c in chromium /usr/bin/chromium chromium-browser; do
        if command -v "$c" >/dev/null 2>&1; then CHROMIUM=$(command -v "$c"); break; fi
    done
fi
if [ -z "$CHROMIUM" ]; then
    echo "report_check: chromium not found; install Debian's chromium (apt-get install -y chromium, or scripts/deps.sh browser)" >&2
    exit 2
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/report_check.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

# chrome D SCREENSHOT DOM: loads D/index.html, writes the screenshot and the DOM.
chrome() {
    c_dir=$1 c_shot=$2 c_dom=$3
    set -- --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --disable-dev-shm-usage --hide-scrollbars
    rm -f "$c_shot" "$c_dom"
    timeout 120 "$CHROMIUM" "$@" --user-data-dir="$(mktemp -d "$tmp/profile.XXXXXX")" \
        --screenshot="$c_shot" --window-size=1280,4000 \
        "file://$c_dir/index.html" >"$tmp/shot.log" 2>&1 || true
    timeout 120 "$CHROMIUM" "$@" --user-data-dir="$(mktemp -d "$tmp/profile.XXXXXX")" \
        --virtual-time-budget=5000 --dump-dom \
        "file://$c_dir/index.html" >"$c_dom" 2>"$tmp/dom.log" || true
}

# check D SCREENSHOT: 0 when the page in D passes, 1 (and the reasons) when not.
check() {
    d=$1 shot=$2 dom=$tmp/dom.html why=""
    if [ ! -s "$d/index.html" ]; then
        echo "  $d/index.html is missing or empty"
        return 1
    fi
    if urls=$(grep -Eo 'https?://[^"'"'"' <>)]*' "$d/index.html"); then
        why="$why
  index.html references network URLs: $(echo "$urls" | sort -u | tr '\n' ' ')"
    fi
    chrome "$d" "$shot" "$dom"
    if [ ! -s "$shot" ]; then
        why="$why
  no screenshot (or an empty one) at $shot; chromium said: $(tail -3 "$tmp/shot.log")"
    fi
    state=$(sed -n 's/.*<body[^>]* data-selfcheck="\([^"]*\)".*/\1/p' "$dom" | head -1)
    if [ -z "$state" ]; then
        why="$why
  the dumped DOM has no <body data-selfcheck=...>; chromium said: $(tail -3 "$tmp/dom.log")"
    elif [ "$state" != ok ]; then
        why="$why
  body data-selfcheck=\"$state\""
    fi
    if [ -n "$why" ]; then
        echo "$why" | sed '/^$/d'
        return 1
    fi
    line=$(sed -n 's/.*<span id="selfcheck"[^>]*>\([^<]*\)<.*/\1/p' "$dom" | head -1)
    echo "  $line; screenshot $(wc -c <"$shot") bytes"
    return 0
}

echo "report_check: $dir/index.html in $("$CHROMIUM" --version 2>/dev/null | head -1)"
if ! check "$dir" "$dir/screenshot.png"; then
    echo "report_check: FAILED"
    exit 1
fi

# Negative control: the same report with one preview deleted must fail.
neg=$tmp/negative
mkdir "$neg"
cp -R "$dir/." "$neg/"
rm -f "$neg/screenshot.png"
victim=$(ls "$neg"/images/*.png 2>/dev/null | head -1)
if [ -z "$victim" ]; then
    echo "report_check: FAILED (no PNG in $dir/images to delete for the negative control)"
    exit 1
fi
rm -f "$victim"
echo "report_check: negative control, images/$(basename "$victim") deleted:"
if check "$neg" "$neg/screenshot.png"; then
    echo "report_check: FAILED (the check passed a page with a missing image)"
    exit 1
fi
echo "report_check: passed (the page passes; the page with a missing image fails, as it must)"
