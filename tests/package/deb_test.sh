#!/usr/bin/env bash
# The Debian packages (README.md, "Install"): cpack makes alight and alight-dev
# with dpkg-shlibdeps' dependencies; their control fields and contents checked
# with dpkg-deb -I/-c against the build and source trees; then both extracted
# with dpkg -x into a scratch folder (dpkg's database and /usr untouched), where
# the extracted usr/bin/alight finds its own plugins and data, validates every
# graph of the extracted usr/share/alight/graphs and runs two.
# Usage: deb_test.sh BUILD_DIR SOURCE_DIR LIBDIR VERSION
set -euo pipefail
# shellcheck source=tests/package/common.sh
source "$(dirname "$0")/common.sh"
# has LISTING PATH PACKAGE: PACKAGE's listing (dpkg-deb -c) names PATH, as a file, link or folder.
has() { grep -qE "^\S+ \S+ +[0-9]+ \S+ \S+ \.$2(/| ->|$)" <<<"$1" || fail "$3 has no $2"; }

cpack --config "$build/CPackConfig.cmake" -B "$work/cpack" >"$work/cpack.log" 2>&1 \
  || { cat "$work/cpack.log" >&2; fail "cpack failed"; }
arch="$(dpkg --print-architecture)"
runtime="$work/cpack/alight_${version}_$arch.deb"
dev="$work/cpack/alight-dev_${version}_$arch.deb"
[ -f "$runtime" ] || fail "cpack made no $runtime"
[ -f "$dev" ] || fail "cpack made no $dev"

# Control fields: the runtime's dependencies are dpkg-shlibdeps' (libc6, Fast DDS, OpenCV, ...).
info="$(dpkg-deb -I "$runtime")"
echo "$info"
grep -qx " Package: alight" <<<"$info" || fail "the runtime package is not named alight"
grep -qx " Version: $version" <<<"$info" || fail "alight's version is not $version"
depends="$(sed -n 's/^ Depends: //p' <<<"$info")"
for lib in libc6 libstdc++6 libfastrtps libopencv-core libtinyxml2; do
  grep -q "$lib" <<<"$depends" || fail "alight does not depend on $lib (shlibdeps): $depends"
done
[ "$(dpkg-deb -I "$runtime" shlibs)" = "libalight 0 alight (>= $version)" ] || fail "alight's shlibs for libalight.so.0"
grep -qx " Depends: alight (= $version), .*" <<<"$(dpkg-deb -I "$dev")" || fail "alight-dev does not depend on alight (= $version)"

# Contents: every program, plugin and data file of the build, in the runtime; the SDK in -dev.
list_runtime="$(dpkg-deb -c "$runtime")" list_dev="$(dpkg-deb -c "$dev")"
for f in /usr/bin/alight /usr/bin/alight-ground /usr/$libdir/libalight.so.$version /usr/$libdir/libalight.so.0 \
         /usr/share/doc/alight/copyright; do
  has "$list_runtime" "$f" alight
done
for so in "$build/$libdir/alight/plugins"/*.so; do has "$list_runtime" "/usr/$libdir/alight/plugins/${so##*/}" alight; done
for f in "$source"/graphs/*.xml "$source"/pads/* "$source"/cameras/*; do
  rel="${f#"$source"/}"
  has "$list_runtime" "/usr/share/alight/$rel" alight
done
for f in "$source"/framework/dds/profiles/*.xml; do has "$list_runtime" "/usr/share/alight/dds/${f##*/}" alight; done
for f in /usr/include/alight/alight.hpp /usr/include/alight/version.hpp /usr/include/landing/messages.hpp \
         /usr/$libdir/libalight.so /usr/$libdir/liblanding_core.a /usr/$libdir/cmake/alight/alightConfig.cmake \
         /usr/$libdir/cmake/alight/alightConfigVersion.cmake /usr/$libdir/cmake/alight/AlightIdl.cmake \
         /usr/$libdir/pkgconfig/alight.pc /usr/share/alight/idl/std_msgs/msg/Header.idl /usr/share/doc/alight-dev/copyright; do
  has "$list_dev" "$f" alight-dev
done
! grep -q "\./usr/include/" <<<"$list_runtime" || fail "alight has headers (they are alight-dev's)"
! grep -q "\./usr/local\|/_CPack_Packages/" <<<"$list_runtime$list_dev" || fail "a package has a path outside /usr"

# Extracted, not installed: the programs run from the scratch root.
root="$work/root"
dpkg -x "$runtime" "$root"
dpkg -x "$dev" "$root"
grep -qx "prefix=/usr" "$root/usr/$libdir/pkgconfig/alight.pc" || fail "alight.pc's prefix is not /usr"
alight="$root/usr/bin/alight"
grep -q "^alight $version " <<<"$("$alight" --version)" || fail "the extracted alight says $("$alight" --version)"
check_plugins "$alight" "$root/usr/$libdir/alight/plugins"
"$alight" validate "$root"/usr/share/alight/graphs/*.xml
out="$("$alight" run "$root/usr/share/alight/graphs/tutorial.xml" --duration 2 --report "$work/report.json")"
echo "$out"
check_report "$work/report.json"
# The landing graph: its camera renders the pad and camera files of the extracted share folder.
(cd "$work" && "$alight" run "$root/usr/share/alight/graphs/sim_landing.xml" --duration 3 --report "$work/landing.json" \
   >/dev/null)
check_report "$work/landing.json" camera=sim.camera detector=vision.detector nav=nav.filter
echo "deb_test: pass ($(du -k "$runtime" | cut -f1) KiB + $(du -k "$dev" | cut -f1) KiB)"
