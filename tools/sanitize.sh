#!/usr/bin/env bash
# The sanitizer suite: installs clang and its runtimes if missing (Debian packages), builds the
# "asan" preset into build-asan/ (ASan + UBSan, and the libFuzzer targets), then runs every
# test under it with leak detection on, and each fuzz target for DRONESIM_FUZZ_SECONDS (30).
# Usage: tools/sanitize.sh   (as root on Debian 12; after tools/setup.sh)
#
# The asan test preset sets intercept_tls_get_addr=0. Up to LLVM 16 the runtime's __tls_get_addr
# interceptor takes a dynamic TLS block that happens to start 16 bytes into a page for glibc
# 2.19's header and reads a bogus range from the two words before it; at exit LeakSanitizer's
# tracer then scans that range and dies ("Tracer caught signal 11"), after the test has passed.
# Mesa's llvmpipe (the render tests) has dynamic TLS; a CI run lost two render tests that way.
set -euo pipefail
cd "$(dirname "$0")/.."

tools/install_packages.sh clang libclang-rt-14-dev python3-pytest parallel gnuplot-nox

# Debian's interpreter for the pytest-driven tests (the sweep), as tools/setup.sh does.
cmake --preset asan -DPython3_EXECUTABLE=/usr/bin/python3 -DDRONESIM_REQUIRE_PYTEST=ON >/dev/null
cmake --build --preset asan -j "$(nproc)"
ctest --preset asan
