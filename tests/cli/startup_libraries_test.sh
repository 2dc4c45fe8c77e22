#!/usr/bin/env bash
# startup_libraries_test.sh ZRAK DIR: zrak starts without OpenImageIO's 260 libraries (they
# cost every process 0.4 s in the dynamic loader, host/core/oiio_module.cpp): the binary
# does not link it, a render written as PNG never loads it, and one written as EXR loads
# it on demand (libzrak_oiio.so) and still writes a good image.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1
dir=$2
mkdir -p "$dir"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$dir/triangle.obj"

if ldd "$zrak" | grep -q libOpenImageIO; then fail "zrak links OpenImageIO: $(ldd "$zrak" | grep OpenImageIO)"; fi

LD_DEBUG=files "$zrak" render "$dir/triangle.obj" -o "$dir/t.png" --size 16 >"$dir/png.log" 2>&1 ||
  fail "render to PNG exited $?: $(tail -5 "$dir/png.log")"
[ -s "$dir/t.png" ] || fail "no PNG written"
if grep -q 'file=libOpenImageIO' "$dir/png.log"; then fail "a PNG render loaded OpenImageIO"; fi

LD_DEBUG=files "$zrak" render "$dir/triangle.obj" -o "$dir/t.exr" --size 16 >"$dir/exr.log" 2>&1 ||
  fail "render to EXR exited $?: $(tail -5 "$dir/exr.log")"
grep -q 'file=libOpenImageIO' "$dir/exr.log" || fail "an EXR render did not load OpenImageIO (how did it write?)"
[ "$(head -c 4 "$dir/t.exr" | od -An -tx1 | tr -d ' ')" = "762f3101" ] || fail "t.exr is not an OpenEXR file"
echo "PASS: zrak does not link OpenImageIO; PNG without it, EXR through the module"
