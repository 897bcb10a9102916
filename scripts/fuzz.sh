#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) in build-fuzz/ and runs each for SECONDS
# (default 60) from the committed seed corpus in fuzz/corpus/ (plus ../shared/data/pcf when it is
# there). New inputs go to a scratch corpus; a crash leaves its input in build-fuzz/crashes/ and
# fails the run: add it to tests/ as a regression test.
# Usage: scripts/fuzz.sh [SECONDS] [BUILD_DIR]
set -euo pipefail
here=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd)
secs=${1:-60}
build=${2:-"$here/build-fuzz"}
for p in clang libclang-rt-14-dev; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
    break
  fi
done
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DPIPECLIMB_FUZZ=ON >/dev/null
cmake --build "$build" -j2
mkdir -p "$build/crashes"
status=0
for name in network_json robot_json pcf; do
  seeds="$here/fuzz/corpus/${name%_json}"
  scratch="$build/corpus-$name"
  mkdir -p "$scratch"
  extra=()
  [ "$name" = pcf ] && [ -d "$here/../shared/data/pcf" ] && extra+=("$here/../shared/data/pcf")
  echo "fuzz: $name for ${secs}s" >&2
  if ! "$build/fuzz/fuzz_$name" -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
      -artifact_prefix="$build/crashes/$name-" -print_final_stats=1 "$scratch" "$seeds" "${extra[@]}" \
      >"$build/fuzz-$name.log" 2>&1; then
    echo "fuzz: $name FAILED; see $build/fuzz-$name.log and $build/crashes/" >&2
    tail -40 "$build/fuzz-$name.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$build/fuzz-$name.log" | tr '\n' ' ' >&2
    echo >&2
  fi
done
exit $status
