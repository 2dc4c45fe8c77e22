# lib.sh: what the CLI output tests share (sourced, not run). Each check prints what was
# wrong and exits 1; nothing here trusts zrak's own code to read zrak's files back.

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# is_positive X: X is a plain decimal number (no nan, inf or junk) greater than 0.
is_positive() {
  awk -v x="$1" 'BEGIN { exit !(x ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ && x + 0 > 0) }'
}

# is_nonnegative X: as is_positive, 0 allowed.
is_nonnegative() {
  awk -v x="$1" 'BEGIN { exit !(x ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ && x + 0 >= 0) }'
}

# png_size FILE: prints "W H" from the file's own bytes (the PNG signature, then the IHDR
# chunk: big-endian width and height at bytes 16 and 20); fails on anything else.
png_size() {
  local f=$1 sig ihdr
  [ -s "$f" ] || fail "$f: missing or empty"
  sig=$(od -A n -t x1 -N 8 "$f" | tr -d ' \n')
  [ "$sig" = 89504e470d0a1a0a ] || fail "$f: not a PNG (its first bytes are $sig)"
  ihdr=$(od -A n -t x1 -j 12 -N 4 "$f" | tr -d ' \n')
  [ "$ihdr" = 49484452 ] || fail "$f: no IHDR chunk where a PNG has it"
  od -A n -t u1 -j 16 -N 8 "$f" | awk '{ printf "%d %d\n", (($1*256+$2)*256+$3)*256+$4, (($5*256+$6)*256+$7)*256+$8 }'
}

# expect_png FILE W H: FILE is a PNG of W × H pixels.
expect_png() {
  local size
  size=$(png_size "$1") || exit 1
  [ "$size" = "$2 $3" ] || fail "$1: $size pixels, expected $2 $3"
}

# expect_picture FILE: decoded by OpenImageIO's oiiotool: not one constant colour, nothing
# NaN or infinite, not black (its brightest channel above 8 of 255).
expect_picture() {
  local stats
  stats=$(oiiotool "$1" --printstats 2>&1) || fail "$1: oiiotool cannot read it: $stats"
  grep -q "Constant: No" <<<"$stats" || fail "$1: one constant colour: $stats"
  grep -Eq "NanCount: 0 0 0" <<<"$stats" || fail "$1: NaN pixels: $stats"
  grep -Eq "InfCount: 0 0 0" <<<"$stats" || fail "$1: infinite pixels: $stats"
  awk '/Stats Max:/ { m = $3; if ($4 > m) m = $4; if ($5 > m) m = $5; found = 1; exit !(m > 8) }
       END { if (!found) exit 1 }' <<<"$stats" || fail "$1: black (or no maximum in): $stats"
}

# expect_csv_header FILE "a,b,c": the first line is exactly that.
expect_csv_header() {
  local head
  [ -s "$1" ] || fail "$1: missing or empty"
  head=$(head -n 1 "$1")
  [ "$head" = "$2" ] || fail "$1: header '$head', expected '$2'"
}
