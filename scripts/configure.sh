#!/usr/bin/env bash
# Configures one configure preset of CMakePresets.json: bash scripts/configure.sh PRESET [CMAKE ARGS].
# The presets build with Ninja since 2026-12-18 (ninja-build): it starts a target's objects
# before the libraries they link against are built, where CMake's Makefiles wait for them; the
# release build took 8.0 min with Ninja and 10.1 with Makefiles on this 2-core VM (2026-12-18). cmake refuses to
# change the generator of a folder configured before, so such a folder's cache is dropped and the
# folder configured again (its objects are rebuilt once).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=$1
shift
dir=$(jq -r --arg preset "$preset" '.configurePresets[] | select(.name == $preset) | .binaryDir' CMakePresets.json)
dir=${dir//\$\{sourceDir\}/$PWD}
if [ -f "$dir/CMakeCache.txt" ] && ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$dir/CMakeCache.txt"; then
  echo "$dir was configured with another generator: configuring it again with Ninja"
  rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
fi
cmake --preset "$preset" "$@" > /dev/null
