#!/usr/bin/env bash
# output_files_test.sh ZRAK SCENE DIR: what -o does with links and devices (issue 11).
# A symbolic link is written through (the link stays, its target gets the image, a dangling
# link's target is created); a device is written in place and its errors reported, never
# replaced by a regular file (as root, -o /dev/full once did exactly that and exited 0).
set -u
zrak=$1 scene=$2 dir=$3
source "$(dirname "$0")/lib.sh"
rm -rf "$dir" && mkdir -p "$dir/real" || fail "cannot make $dir"
render() { "$zrak" render "$scene" --size 8 "$@"; }

# Through a link to an existing image, in another directory.
printf 'old' >"$dir/real/target.png"
ln -s real/target.png "$dir/link.png"
render -o "$dir/link.png" >/dev/null || fail "render -o link.png failed"
[ -L "$dir/link.png" ] || fail "link.png is no longer a symbolic link"
[ "$(readlink "$dir/link.png")" = real/target.png ] || fail "link.png points elsewhere now"
[ "$(png_size "$dir/real/target.png")" = "8 8" ] || fail "the link's target is not the 8x8 render"
ls -A "$dir/real" | grep -q '^\.' && fail "a temporary file was left in $dir/real: $(ls -A "$dir/real")"

# A dangling link: its target is created; a chain of two links is followed to the end.
ln -s real/new.png "$dir/dangling.png"
ln -s dangling.png "$dir/chain.png"
render -o "$dir/chain.png" >/dev/null || fail "render -o chain.png (a link to a dangling link) failed"
[ -L "$dir/chain.png" ] && [ -L "$dir/dangling.png" ] || fail "the links were replaced"
[ "$(png_size "$dir/real/new.png")" = "8 8" ] || fail "the dangling link's target was not created"

# A loop of links: one message, exit 1.
ln -s loop_b.png "$dir/loop_a.png" && ln -s loop_a.png "$dir/loop_b.png"
err=$(render -o "$dir/loop_a.png" 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 1 ] || fail "a loop of links: exit $rc (expected 1): $err"
grep -q "symbolic links" <<<"$err" || fail "a loop of links: the message does not say so: $err"

# A full device: an error naming it, and the device is still a device.
if [ -c /dev/full ]; then
  err=$(render -o /dev/full 2>&1 >/dev/null); rc=$?
  [ -c /dev/full ] || fail "/dev/full is no longer a character device"
  [ "$rc" -eq 1 ] || fail "-o /dev/full: exit $rc (expected 1): $err"
  grep -q "/dev/full: cannot write (No space left on device)" <<<"$err" || fail "-o /dev/full: $err"
fi
# A FIFO: the image goes through it whole.
mkfifo "$dir/pipe.png" || fail "mkfifo"
cat "$dir/pipe.png" >"$dir/from_pipe.png" &
render -o "$dir/pipe.png" >/dev/null || fail "render -o FIFO failed"
wait
[ -p "$dir/pipe.png" ] || fail "the FIFO was replaced"
[ "$(png_size "$dir/from_pipe.png")" = "8 8" ] || fail "what came through the FIFO is not the 8x8 render"
echo "ok: links written through, /dev/full reported, a FIFO written in place"
