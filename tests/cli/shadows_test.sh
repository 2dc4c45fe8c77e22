#!/usr/bin/env bash
# shadows_test.sh ZRAK SCENE DIR: `zrak render --shadows`. SCENE has glass (kt > 0): filtered
# shadows (the default) are the same image as --shadows filtered, and everywhere at least as
# bright as --shadows opaque (light that gets through glass is only ever added), brighter
# somewhere; a bad value is one error naming the option. PFM renders: float, read here by
# the format's definition (header "PF\nW H\n-1.0\n", then little-endian float RGB rows).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1
scene=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"

render() {  # render OUT ARGS…
  local out=$1
  shift
  "$zrak" render "$scene" -o "$dir/$out" --size 32x24 --spp 1 "$@" >"$dir/$out.log" 2>&1 ||
    fail "render to $out exited $?: $(tail -5 "$dir/$out.log")"
}
render default.pfm
render filtered.pfm --shadows filtered
render opaque.pfm --shadows opaque
cmp -s "$dir/default.pfm" "$dir/filtered.pfm" || fail "the default is not --shadows filtered"

python3 - "$dir/filtered.pfm" "$dir/opaque.pfm" <<'PY' || fail "filtered against opaque shadows (above)"
import struct, sys
def read(path):
    data = open(path, "rb").read()
    lines = data.split(b"\n", 3)
    assert lines[0] == b"PF" and lines[2] == b"-1.0", path
    w, h = map(int, lines[1].split())
    return struct.unpack("<%df" % (3 * w * h), lines[3][: 12 * w * h])
f, o = read(sys.argv[1]), read(sys.argv[2])
darker = sum(1 for a, b in zip(f, o) if a < b)
brighter = sum(1 for a, b in zip(f, o) if a > b + 1e-3)
print("filtered brighter than opaque in %d of %d values, darker in %d" % (brighter, len(f), darker))
sys.exit(0 if darker == 0 and brighter > 0 else 1)
PY

out=$("$zrak" render "$scene" -o "$dir/bad.pfm" --shadows soft 2>&1)
rc=$?
[ $rc -ne 0 ] || fail "--shadows soft exited 0"
grep -q -- "--shadows" <<<"$out" || fail "--shadows soft: the message does not name the option: $out"
echo "ok"
