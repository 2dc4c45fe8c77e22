#!/usr/bin/env bash
# model_textures_test.sh ZRAK HOSTILE_DIR WORK: a model whose textures are missing or unreadable
# renders with a warning per texture (naming model, material and file) and the materials'
# constant values; --strict, or "strict": true in a scene, makes the first one an error of one
# line. A bare model prints its camera as scene-file JSON, and that JSON renders the same image.
set -u
source "$(dirname "$0")/lib.sh"
zrak=$1 hostile=$2 work=$3
rm -rf "$work" && mkdir -p "$work/sub"
cp "$hostile/truncated_pixels.png" "$work/sub/Broken.png"
cat >"$work/sub/m.mtl" <<'MTL'
newmtl wood
Kd 0.7 0.5 0.3
map_Kd data/nothing.png
newmtl stone
Kd 0.5 0.5 0.5
map_Kd C:\art\broken.PNG
MTL
cat >"$work/sub/m.obj" <<'OBJ'
mtllib m.mtl
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
usemtl wood
f 1/1 2/2 3/3
usemtl stone
f 1/1 3/3 4/4
OBJ

# 1. Warnings, and the image.
err=$("$zrak" render "$work/sub/m.obj" -o "$work/m.png" --size 16 2>&1 >"$work/out.txt") || fail "render failed: $err"
grep -q "m\.obj: material 'wood': .*texture 'data/nothing\.png' not found (looked for .*sub/data/nothing\.png, then .*sub/nothing\.png); using the material's constant value" <<<"$err" ||
  fail "no warning for the missing texture: $err"
grep -q "m\.obj: material 'stone': .*texture 'C:\\\\art\\\\broken\.PNG' cannot be used: .*Broken\.png" <<<"$err" ||
  fail "no warning for the unreadable texture (found by its bare name, any case): $err"
[ "$(png_size "$work/m.png")" = "16 16" ] || fail "no 16x16 image"

# 2. --strict: one line of error, no image.
rm -f "$work/m.png"
err=$("$zrak" render "$work/sub/m.obj" -o "$work/m.png" --size 16 --strict 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 1 ] || fail "--strict: exit $rc, expected 1 ($err)"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "--strict: more than one line: $err"
grep -q "material 'wood'.*not found" <<<"$err" || fail "--strict: wrong message: $err"
[ ! -e "$work/m.png" ] || fail "--strict wrote an image"

# 3. "strict": true in a scene file.
printf '{ "strict": true, "objects": [ { "mesh": "sub/m.obj" } ] }\n' >"$work/strict.json"
err=$("$zrak" render "$work/strict.json" -o "$work/s.png" --size 8 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 1 ] || fail "\"strict\": true: exit $rc, expected 1 ($err)"
grep -q "material 'wood'.*not found" <<<"$err" || fail "\"strict\": true: wrong message: $err"
printf '{ "strict": 1 }\n' >"$work/bad_strict.json"
err=$("$zrak" render "$work/bad_strict.json" -o "$work/s.png" --size 8 2>&1 >/dev/null) && fail "\"strict\": 1 accepted"
grep -q "bad_strict\.json:1: strict: expected true or false" <<<"$err" || fail "\"strict\": 1: wrong message: $err"

# 4. The printed camera is scene-file JSON: pasted into a scene, it loads and renders (that it
#    is the same camera: tests/host/scene/default_view_test.cpp).
line=$(grep "the model's camera, for a scene file:" "$work/out.txt") || fail "no camera printed: $(cat "$work/out.txt")"
camera=${line#*\"camera\": }
printf '{ "camera": %s, "objects": [ { "mesh": "sub/m.obj" } ] }\n' "$camera" >"$work/pasted.json"
"$zrak" render "$work/pasted.json" -o "$work/pasted.png" --size 8 >/dev/null 2>&1 ||
  fail "the printed camera does not load as a scene's: $camera"
echo ok
