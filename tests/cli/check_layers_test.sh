#!/usr/bin/env bash
# tools/check_layers.cmake passes on the repository's host/, and fails, naming the file and
# line, on a copy with an include of a layer above planted, and on one with an include cycle.
set -euo pipefail
root=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check() { cmake -D ZRAK_ROOT="$1" -P "$root/tools/check_layers.cmake" 2>&1; }

check "$root" | grep -q "layers in order, no cycle" || { echo "FAIL: the repository's own host/ does not pass"; check "$root"; exit 1; }

mkdir -p "$work/upward" && cp -r "$root/host" "$work/upward/host"
echo '#include "host/render/renderer.h"' >> "$work/upward/host/scene/mesh.cpp"
if out=$(check "$work/upward"); then echo "FAIL: an upward include passed"; exit 1; fi
echo "$out" | grep -q "host/scene/mesh.cpp:[0-9]*: includes host/render/renderer.h: layer 'scene' may use only the layers below it" ||
  { echo "FAIL: the upward include was not named:"; echo "$out"; exit 1; }

mkdir -p "$work/cycle/host/core"
printf '#pragma once\n#include "host/core/b.h"\n' > "$work/cycle/host/core/a.h"
printf '#pragma once\n#include "host/core/a.h"\n' > "$work/cycle/host/core/b.h"
printf '#include "host/core/a.h"\n' > "$work/cycle/host/core/c.cpp"
if out=$(check "$work/cycle"); then echo "FAIL: an include cycle passed"; exit 1; fi
echo "$out" | grep -q "include cycle among: host/core/a.h, host/core/b.h" ||
  { echo "FAIL: the cycle was not named:"; echo "$out"; exit 1; }
echo "ok: the layers hold; an upward include and a cycle are each refused"
