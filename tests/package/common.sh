# shellcheck shell=bash
# Sourced by the package tests (sdk_test.sh, deb_test.sh): their arguments, a
# scratch folder removed at exit, and the checks they share.
# Usage of a test: TEST BUILD_DIR SOURCE_DIR LIBDIR VERSION
# shellcheck disable=SC2034  # the tests read them
build="$1" source="$2" libdir="$3" version="$4"
test_name="$(basename "$0" .sh)"
work="$(mktemp -d "${TMPDIR:-/tmp}/alight-$test_name.XXXXXX")"
trap 'rm -rf "$work"' EXIT
# Only what an install says: no plugin folder or prefix from the environment.
unset ALIGHT_PLUGIN_PATH CMAKE_PREFIX_PATH PKG_CONFIG_PATH

fail() {
  echo "$test_name: $*" >&2
  exit 1
}

# check_report REPORT [STAGE=TYPE...]: the run ended with exit code 0, every stage
# ran and none faulted, and each STAGE named is of type TYPE.
check_report() {
  python3 - "$@" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
stages = {s["name"]: s for s in report["stages"]}
assert report["exit_code"] == 0, f"exit code {report['exit_code']}"
for s in stages.values():
    assert s["runs"] > 0 and s["faults"] == 0, f"stage {s['name']}: {s}"
for want in sys.argv[2:]:
    name, kind = want.split("=")
    assert name in stages and stages[name]["type"] == kind, f"no stage {name} of type {kind}"
print("report:", ", ".join(f"{n} ran {s['runs']} times" for n, s in stages.items()))
PY
}

# check_plugins ALIGHT DIR: `ALIGHT plugins` lists plugins from DIR (its own folder).
check_plugins() {
  local listing
  listing="$("$1" plugins)"
  grep -q "($2/" <<<"$listing" || fail "$1 plugins names no plugin of $2"
}
