#!/usr/bin/env bash
# importer_faults_test.sh ZRAK DIR: when the model importer process (host/scene/import_process.h)
# crashes, aborts, hangs past ZRAK_IMPORT_TIMEOUT_S or runs past ZRAK_IMPORT_MEMORY_MB
# (ZRAK_IMPORTER_TEST_FAULT makes it, on purpose), `zrak render` of a model and of a JSON
# scene naming it exits 1 — not by a signal — and prints exactly one error line, the one that
# names the file and what happened; without the fault the same commands render.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1
dir=$2
mkdir -p "$dir"
unset ZRAK_IMPORT_IN_PROCESS ZRAK_IMPORTER_TEST_FAULT ZRAK_IMPORT_TIMEOUT_S ZRAK_IMPORT_MEMORY_MB
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$dir/triangle.obj"
cat >"$dir/scene.json" <<EOF
{"camera": {"position": [0.3, 0.3, 2], "look_at": [0.3, 0.3, 0], "fov": 45},
 "lights": [{"type": "point", "position": [0, 0, 3], "color": [1, 1, 1]}],
 "objects": [{"mesh": "triangle.obj"}]}
EOF

# expect_one_error WHAT EXPECTED ENV...: zrak render of the model and of the scene, with ENV.
expect_one_error() {
  local what=$1 expected=$2
  shift 2
  local input out rc errors
  for input in "$dir/triangle.obj" "$dir/scene.json"; do
    out=$(env "$@" "$zrak" render "$input" --size 8 -o "$dir/x.png" 2>&1 >/dev/null)
    rc=$?
    [ "$rc" -eq 1 ] || fail "$what, $input: exit $rc, expected 1 (>= 128 is a crash of zrak itself): $out"
    errors=$(grep -c 'error' <<<"$out")
    [ "$errors" -eq 1 ] || fail "$what, $input: $errors error lines, expected one: $out"
    # The scene's error says where the scene names the model, then the model's.
    local line="zrak: error: $dir/triangle.obj: $expected"
    [ "$input" = "$dir/scene.json" ] && line="zrak: error: $dir/scene.json:3: objects[0].mesh: $dir/triangle.obj: $expected"
    grep -qxF "$line" <<<"$out" || fail "$what, $input: expected '$line', got: $out"
  done
}

expect_one_error "a segfault" "the model importer crashed (SIGSEGV): the file is malformed or not supported" \
  ZRAK_IMPORTER_TEST_FAULT=segv
expect_one_error "an abort" "the model importer crashed (SIGABRT): the file is malformed or not supported" \
  ZRAK_IMPORTER_TEST_FAULT=abort
expect_one_error "a hang" \
  "the model importer took longer than 1 s: the file is malformed or too large (ZRAK_IMPORT_TIMEOUT_S raises the limit)" \
  ZRAK_IMPORTER_TEST_FAULT=hang ZRAK_IMPORT_TIMEOUT_S=1
expect_one_error "running out of memory" \
  "the model importer needed more than 1024 MiB: the file is malformed or too large (ZRAK_IMPORT_MEMORY_MB raises the limit)" \
  ZRAK_IMPORTER_TEST_FAULT=oom ZRAK_IMPORT_MEMORY_MB=1024

for input in "$dir/triangle.obj" "$dir/scene.json"; do
  rm -f "$dir/good.png"
  out=$("$zrak" render "$input" --size 8 -o "$dir/good.png" 2>&1) || fail "$input without a fault: $out"
  expect_png "$dir/good.png" 8 8
done
echo "PASS: each importer fault is one error naming the file and exit 1; without one, the same inputs render"
