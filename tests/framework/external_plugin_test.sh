#!/usr/bin/env bash
# A newcomer's path: install alight, build docs/examples/myplugin against the
# install, run its graph with the installed alight, and see the stage's timing.
set -euo pipefail
build="$1" source="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cp -r "$source/docs/examples/myplugin" "$work/myplugin"
cmake -S "$work/myplugin" -B "$work/myplugin/build" -DALIGHT_PREFIX="$work/prefix" >/dev/null
cmake --build "$work/myplugin/build" >/dev/null
out="$("$work/prefix/bin/alight" run "$work/myplugin/mine.xml")"
echo "$out"
grep -q "^gain " <<<"$out"                                # the stage's timing row
grep -q "check: 500 samples, RMS error 0.0000 V (pass)" <<<"$out"
listing="$("$work/prefix/bin/alight" plugins --plugin-dir "$work/myplugin/build" myplugin.scale)"
grep -q "param gain" <<<"$listing"
