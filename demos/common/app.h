// The demos' program: a window (GLFW + OpenGL + a Dear ImGui panel) or a headless run, one
// frame at a time:  input → demo->update(t, input, scene) → renderer.set_instances /
// set_camera / set_lights → renderer.render(settings).
//
//   zrak-terrain [--device N|name] [--size WxH] [--frames N] [--out DIR] [--script FILE]
//                [--fps-log] [--dt S] [--gl auto|3.3|2.1] [--progressive N]
//   zrak-terrain --headless --frames 30 --out out/terrain      # no display needed
//   zrak-robot --model scenes/characters/dwarf/dwarf1.ms3d
//
// Window: OpenGL 3.3 core when the driver gives it, else a 2.1 (compatibility) context
// (--gl forces either); vsync off. The frame is rendered at --size (default: the demo's
// settings) and shown letterboxed in the window as a texture; the panel's "follow window"
// renders at the window's size × a scale instead. Keys: demos/common/input.h (H shows them).
// A frame that throws is reported in the panel and the last good frame stays. --frames N
// quits after N frames. Screenshots (P / F12 / the script's `screenshot`) go to
// OUT/screenshot_NNNN.png (the rendered image) and OUT/window_NNNN.png (the window's pixels).
// Without a display the window mode fails with one message suggesting --headless.
//
// Progressive refinement (on in the window, --progressive 0 turns it off; the panel's
// "progressive" too): while the camera, the animation (Space pauses it), the lights and the
// settings stay still, each frame adds its samples to the image so far and the panel shows
// the count; any change starts again from one frame's samples (Renderer::accumulate).
//
// Headless: renders --frames N (default 30) with time advancing --dt S per frame (default
// 1/30 s), applying --script events (demos/common/script.h), writes OUT/frame_NNNN.png and
// OUT/frames.csv (frame, time, update ms, render ms, ms per stage, rays, Mrays/s, samples) and
// prints the frame rate. Headless frames are rendered from scratch unless --progressive N: then
// each frame is N accumulated passes, and frames accumulate on while nothing changes. --fps-log prints a line per frame (headless) or per second (window, which
// then also writes OUT/frames.csv). OUT defaults to out/<demo>.
//
// The pieces: options.h (the command line), session.h (the demo, the renderer and one frame),
// headless.h, window.h (the window's loop), gl_window.h (GLFW, the frame's texture) and
// panel.h (the ImGui panel).
#pragma once

#include <string>

namespace zrak::demo {

int run_demo_app(int argc, char** argv, const std::string& demo_name);

}  // namespace zrak::demo
