#!/usr/bin/env bash
# Builds pipeclimb with AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/ and runs the
# test suite there (all but the tests labelled heavy). Leak reports from the system's
# OpenGL/LLVM/fontconfig libraries are suppressed (tests/sanitizer/lsan.supp); our own code's are
# not.
# Usage: scripts/sanitize.sh [BUILD_DIR]   (after scripts/setup.sh has installed the packages)
set -euo pipefail
here=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$here/build-asan"}
# Line tables only (-g1): the reports keep file:line, and the build takes about half as long as
# with full debug information (measured: cli/check.cpp 64 s -> 37 s under ASan). -O1, as the
# AddressSanitizer documentation recommends: against -O2 it compiles in 60-80 % of the time
# (measured: mechanics/suspension.cpp 52 -> 41 s, cli/check.cpp 26 -> 16 s).
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIPECLIMB_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DPIPECLIMB_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export LSAN_OPTIONS=suppressions=$here/tests/sanitizer/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The two report tests (label "heavy") run a dozen full reports each: under ASan that is ten
# minutes of rendering the unit and hardening tests already cover; the plain build runs them.
# The CLI tests' per-invocation hang guard (120 s) is for the plain build; the instrumented one
# runs several times slower (a paper-network report with its multibody runs takes over 120 s).
export PIPECLIMB_TEST_TIMEOUT=${PIPECLIMB_TEST_TIMEOUT:-600}
ctest --test-dir "$build" --output-on-failure -j2 -LE heavy
