#!/usr/bin/env bash
# Configures a build folder for Ninja: `cmake -S . -B BUILD -G Ninja ARGS...`.
#   bash scripts/configure.sh BUILD [CMAKE_ARGS...]
# Ninja starts a target's compiles as soon as its headers exist, where the Makefile generator
# waited for every library it links to be built first; that kept the second core idle for a
# third of a clean build (docs/build.md, "Ninja"). cmake refuses to change the generator of a
# folder configured earlier (with Makefiles, before), so such a folder's cache is removed first;
# its objects are rebuilt once.
set -euo pipefail
build=$1
shift
cache="$build/CMakeCache.txt"
if [ -f "$cache" ] && ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$cache"; then
  echo "configure: $build was configured with another generator; configuring it again for Ninja"
  rm -rf "$cache" "$build/CMakeFiles"
fi
cmake -S "$(dirname "$0")/.." -B "$build" -G Ninja "$@"
