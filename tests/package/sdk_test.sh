#!/usr/bin/env bash
# The SDK as a plugin's author meets it (docs/writing-a-stage.md): `cmake --install`
# into a temporary prefix; docs/examples/myplugin built outside the tree with
# find_package(alight) and CMAKE_PREFIX_PATH alone, its graph run by the installed
# alight (the stage's report checked); tests/package/consumer (the components,
# alight_add_idl, the version rule); a program built with pkg-config's flags alone.
# Usage: sdk_test.sh BUILD_DIR SOURCE_DIR LIBDIR VERSION
set -euo pipefail
# shellcheck source=tests/package/common.sh
source "$(dirname "$0")/common.sh"
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/alight bin/alight-ground "$libdir/libalight.so" "$libdir/alight/plugins/tutorial.so" \
         "$libdir/cmake/alight/alightConfig.cmake" "$libdir/cmake/alight/alightConfigVersion.cmake" \
         "$libdir/cmake/alight/AlightIdl.cmake" "$libdir/pkgconfig/alight.pc" include/alight/alight.hpp \
         include/alight/version.hpp include/landing/mode.hpp share/alight/idl/std_msgs/msg/Header.idl \
         share/alight/graphs/tutorial.xml; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done

# docs/examples/myplugin, as its README says, and its graph.
cp -r "$source/docs/examples/myplugin" "$work/myplugin"
rm -rf "$work/myplugin/build"
cmake -S "$work/myplugin" -B "$work/myplugin/build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
grep -qx "alight_DIR:PATH=$prefix/$libdir/cmake/alight" "$work/myplugin/build/CMakeCache.txt" \
  || fail "myplugin found an alight other than the one installed in $prefix"
cmake --build "$work/myplugin/build" -j 2 >/dev/null
out="$("$prefix/bin/alight" run "$work/myplugin/mine.xml" --report "$work/report.json")"
echo "$out"
grep -q "check: 500 samples, RMS error 0.0000 V (pass)" <<<"$out" || fail "mine.xml's checker did not pass"
check_report "$work/report.json" gain=myplugin.scale
listing="$("$prefix/bin/alight" plugins --plugin-dir "$work/myplugin/build" myplugin.scale)"
grep -q "param gain" <<<"$listing" || fail "alight plugins does not list myplugin.scale's parameter"
# The installed alight finds its own plugins, not the build tree's.
check_plugins "$prefix/bin/alight" "$prefix/$libdir/alight/plugins"

# Every component, alight_add_idl on IDL that includes the installed framework IDL.
cmake -S "$source/tests/package/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
      -DREQUEST_VERSION="${version%.*}" >/dev/null
cmake --build "$work/consumer" -j 2 >/dev/null
"$work/consumer/consumer" --value 2.5
if "$work/consumer/consumer" --value 11 2>/dev/null; then fail "consumer took --value 11, outside (0, 10]"; fi
# Before 1.0.0 the next minor version is another API (SameMinorVersion).
major="${version%%.*}" minor="$(cut -d. -f2 <<<"$version")"
if cmake -S "$source/tests/package/consumer" -B "$work/consumer_next" -DCMAKE_PREFIX_PATH="$prefix" \
         -DREQUEST_VERSION="$major.$((minor + 1))" >/dev/null 2>&1; then
  fail "find_package(alight $major.$((minor + 1))) accepted version $version"
fi

if err="$(cmake -S "$source/tests/package/consumer" -B "$work/consumer_bad" -DCMAKE_PREFIX_PATH="$prefix" \
               -DREQUEST_COMPONENTS=tap_cdr\;plot 2>&1 >/dev/null)"; then
  fail "find_package(alight COMPONENTS plot) succeeded"
fi
grep -q 'alight has no component "plot"' <<<"$err" || fail "an unknown component is not named: $err"

# pkg-config alone: a program that names the library's version.
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
flags="$(pkg-config --cflags --libs alight)"
[ "$(pkg-config --modversion alight)" = "$version" ] || fail "alight.pc's version is not $version"
grep -q -- "-I$prefix/include" <<<"$flags" || fail "pkg-config --cflags names no $prefix/include: $flags"
cat >"$work/pc.cpp" <<'CPP'
#include <alight/alight.hpp>
#include <alight/version.hpp>
#include <cstdio>
int main() {
  alight::Status s = alight::Status::ok();
  std::printf("%s %d\n", ALIGHT_VERSION, s.is_ok() ? 1 : 0);
}
CPP
# shellcheck disable=SC2086  # the flags are words
c++ -std=c++20 "$work/pc.cpp" -o "$work/pc" $flags -Wl,-rpath,"$prefix/$libdir"
[ "$("$work/pc")" = "$version 1" ] || fail "the pkg-config program printed $("$work/pc")"
echo "sdk_test: pass"
