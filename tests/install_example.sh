#!/usr/bin/env bash
# dronesim as a C++ library: install the build into a staging tree (DESTDIR), configure and
# build examples/cpp against it with find_package(dronesim), run it, and check that what it
# reads is what `dronesim run` logs for the same scene and time.
# Usage: install_example.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
DESTDIR=$stage cmake --install "$build" --prefix /opt/dronesim >/dev/null
prefix=$stage/opt/dronesim
test -f "$prefix/lib/cmake/dronesim/dronesimConfig.cmake"
test -f "$prefix/include/dronesim/engine/session.hpp"
cmake -S "$src/examples/cpp" -B "$stage/example" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$stage/example" >/dev/null
scene=$prefix/share/dronesim/scenes/default.yaml
"$stage/example/hover_bench" "$scene" 3 >"$stage/example.txt"
cat "$stage/example.txt"
"$prefix/bin/dronesim" run "$scene" --duration 3 --no-plots --out "$stage/run" >/dev/null
# The example's positions, rounded as it prints them, against telemetry.csv's rows at t = 3.
python3 - "$stage/example.txt" "$stage/run/telemetry.csv" <<'PY'
import csv, re, sys
lines = open(sys.argv[1]).read().splitlines()
assert lines[0].startswith("default: t = 3.000 s, 2 drones"), lines[0]
rows = {r["drone"]: r for r in csv.DictReader(open(sys.argv[2])) if abs(float(r["t"]) - 3.0) < 1e-9}
assert len(rows) == 2, rows.keys()
for line in lines[1:]:
    name, p = re.match(r"(\S+) p = \[([^\]]+)\]", line).groups()
    want = ", ".join(f"{float(rows[name][k]):.4f}" for k in ("x", "y", "z"))
    assert p == want, (name, p, want)
print("the example's state matches dronesim run's telemetry")
PY
