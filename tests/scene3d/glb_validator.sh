#!/usr/bin/env bash
# Exports a GLB of every example network (and of a PCF line) and validates each with the Khronos
# glTF validator. Usage: glb_validator.sh PIPECLIMB SOURCE_DIR
set -euo pipefail
bin=$1; src=$2
d=$(mktemp -d "${TMPDIR:-/tmp}/pipeclimb-glb.XXXXXX")
trap 'rm -rf "$d"' EXIT
files=()
for n in "$src"/networks/*.json "$src"/tests/pcf/tee-reducer.pcf; do
  out="$d/$(basename "${n%.*}").glb"
  "$bin" export "$n" --mesh "$out" 2>/dev/null
  files+=("$out")
done
node "$src/tests/scene3d/validate_glb.mjs" "${files[@]}"
# The validator can fail: a GLB cut short is refused.
head -c 5000 "${files[0]}" >"$d/cut.glb"
if node "$src/tests/scene3d/validate_glb.mjs" "$d/cut.glb" >/dev/null; then
  echo "FAIL the validator accepted a GLB cut to 5000 bytes"; exit 1
fi
echo "ok a GLB cut short is refused by the validator"
