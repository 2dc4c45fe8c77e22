#!/usr/bin/env bash
# demo_window_test.sh MODE BIN OUT [EXTRA ARGS...]: runs a demo program as a user does.
#   window:   in a real window under Xvfb with Mesa's software OpenGL, 60 frames, a script that
#             pauses the animation at frame 20 (Space), takes screenshots at frames 29 and 59
#             and presses T (light type) at frame 30; passes when both screenshots (and the
#             window's pixels) exist, are not black, and differ.
#   headless: 30 frames with --headless; passes when OUT/frames.csv has a header and 30 rows
#             and OUT/frame_0000.png … frame_0029.png exist.
#   progressive: headless progressive refinement. With the animation paused at frame 0,
#             8 frames of --progressive 1 print 8 samples and the CSV's samples column counts
#             1 … 8; their last frame is, pixel for pixel, the one frame of --progressive 8 and
#             not their first (1 sample); with the animation running every frame restarts (1
#             sample each); without the flag headless frames do not accumulate.
#   nodisplay: the window mode without DISPLAY: one message suggesting --headless, exit 1.
# EXTRA ARGS go to the demo (e.g. --gl 2.1).
set -uo pipefail
mode=$1 bin=$2 out=$3
shift 3
rm -rf "$out"
mkdir -p "$out"

fail() { echo "FAIL: $*"; exit 1; }

# Not black: the brightest channel's average, of 255, above 2.
not_black() {
  local avg
  avg=$(oiiotool "$1" --printstats 2>&1 | awk '/Stats Avg:/ { m = 0; for (i = 3; i <= 5; ++i) if ($i + 0 > m) m = $i + 0; print m }')
  [ -n "$avg" ] || fail "$1: oiiotool printed no stats"
  awk -v a="$avg" 'BEGIN { exit !(a > 2) }' || fail "$1 is black (average $avg of 255)"
  echo "  $1: not black (brightest channel average $avg of 255)"
}

case "$mode" in
  window)
    command -v xvfb-run >/dev/null || fail "xvfb-run not found (apt-get install xvfb xauth, or tools/install-deps.sh)"
    command -v oiiotool >/dev/null || fail "oiiotool not found (apt-get install openimageio-tools)"
    # The animation runs to frame 20, then stands still: the two screenshots differ by the light type only.
    printf 'frame 20 key Space\nframe 29 screenshot\nframe 30 key T   # light type: point <-> area\nframe 59 screenshot\n' \
      > "$out/script.txt"
    log=$(xvfb-run -a -s "-screen 0 800x600x24" "$bin" --frames 60 --script "$out/script.txt" --out "$out" \
          --size 96x72 "$@" 2>&1)
    rc=$?
    echo "$log"
    [ "$rc" -eq 0 ] || fail "exit $rc"
    grep -Eq "OpenGL .*(3\.3 core|2\.1) path" <<<"$log" || fail "no OpenGL path reported"
    grep -q "60 frames" <<<"$log" || fail "did not run 60 frames"
    for f in 0029 0059; do
      [ -s "$out/screenshot_$f.png" ] || fail "no $out/screenshot_$f.png"
      [ -s "$out/window_$f.png" ] || fail "no $out/window_$f.png"
      not_black "$out/screenshot_$f.png"
      not_black "$out/window_$f.png"
    done
    if oiiotool "$out/screenshot_0029.png" "$out/screenshot_0059.png" --diff >/dev/null 2>&1; then
      fail "the screenshots at frames 29 and 59 are the same: the light type did not change the frame"
    fi
    echo "  screenshots at frames 29 and 59 differ"
    ;;
  headless)
    log=$("$bin" --headless --frames 30 --out "$out" --size 64x48 "$@" 2>&1)
    rc=$?
    echo "$log"
    [ "$rc" -eq 0 ] || fail "exit $rc"
    grep -Eq "30 frames in .* FPS" <<<"$log" || fail "no frame rate printed"
    csv="$out/frames.csv"
    [ -s "$csv" ] || fail "no $csv"
    head -n 1 "$csv" | grep -q "^frame,time_s,update_ms,render_ms,generate_camera_rays_ms," || fail "$csv: bad header"
    rows=$(($(wc -l < "$csv") - 1))
    [ "$rows" -eq 30 ] || fail "$csv: $rows rows, expected 30"
    for i in $(seq 0 29); do
      f=$(printf '%s/frame_%04d.png' "$out" "$i")
      [ -s "$f" ] || fail "no $f"
    done
    echo "  $csv: 30 rows; 30 PNGs"
    ;;
  progressive)
    command -v oiiotool >/dev/null || fail "oiiotool not found (apt-get install openimageio-tools)"
    printf 'frame 0 key Space   # pause the animation: nothing moves from frame 0 on\n' > "$out/still.txt"
    # samples_column CSV: the last column of every row, space-separated.
    samples_column() { awk -F, 'NR > 1 { printf "%s%s", sep, $NF; sep = " " } END { print "" }' "$1"; }
    run() {  # run DIR ARGS...: the demo headless into OUT/DIR; its output in $log
      local dir=$1
      shift
      log=$("$bin" --headless --out "$out/$dir" --size 64x48 "$@" 2>&1)
      rc=$?
      echo "$log"
      [ "$rc" -eq 0 ] || fail "$dir: exit $rc"
    }
    run still --frames 8 --progressive 1 --script "$out/still.txt" "$@"
    grep -q "progressive refinement: 8 samples per pixel in the last frame" <<<"$log" || fail "still: 8 samples not printed"
    [ "$(samples_column "$out/still/frames.csv")" = "1 2 3 4 5 6 7 8" ] ||
      fail "still: samples column '$(samples_column "$out/still/frames.csv")', expected 1 … 8"
    run passes --frames 1 --progressive 8 --script "$out/still.txt" "$@"
    grep -q "progressive refinement: 8 samples per pixel in the last frame" <<<"$log" || fail "passes: 8 samples not printed"
    oiiotool "$out/still/frame_0007.png" "$out/passes/frame_0000.png" --diff >/dev/null 2>&1 ||
      fail "8 still frames of one pass differ from one frame of 8 passes"
    if oiiotool "$out/still/frame_0000.png" "$out/still/frame_0007.png" --diff >/dev/null 2>&1; then
      fail "8 accumulated samples look like 1: frame_0007.png is frame_0000.png"
    fi
    echo "  8 still frames = 1 frame of 8 passes, and not 1 sample"
    run moving --frames 4 --progressive 1 "$@"
    grep -q "progressive refinement: 1 sample per pixel in the last frame" <<<"$log" || fail "moving: accumulated"
    [ "$(samples_column "$out/moving/frames.csv")" = "1 1 1 1" ] ||
      fail "moving: samples column '$(samples_column "$out/moving/frames.csv")': the animation did not restart it"
    run off --frames 3 --script "$out/still.txt" "$@"
    ! grep -q "progressive refinement" <<<"$log" || fail "off: progressive refinement without --progressive"
    [ "$(samples_column "$out/off/frames.csv")" = "1 1 1" ] || fail "off: headless frames accumulated by default"
    echo "  the animation restarts it; headless is off by default"
    ;;
  nodisplay)
    err=$(env -u DISPLAY -u WAYLAND_DISPLAY "$bin" --frames 1 --out "$out" "$@" 2>&1 >/dev/null)
    rc=$?
    [ "$rc" -ne 0 ] || fail "expected a non-zero exit without a display"
    [ "$rc" -lt 128 ] || fail "crashed (exit $rc): $err"
    grep -q "cannot open a window.*--headless" <<<"$err" || fail "no clear message: $err"
    echo "ok (exit $rc): $err"
    ;;
  *) fail "unknown mode '$mode' (window, headless, progressive, nodisplay)" ;;
esac
echo PASS
