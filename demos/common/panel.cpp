#include "demos/common/panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdint>

#include "host/core/image_size.h"

namespace zrak::demo {

namespace {

// The demo, the device, the frame rate, the rays, ms per stage and the last frame's error.
void draw_status(Session& s, const std::string& demo_name, const std::string& gl_version, const std::string& error,
                 double fps) {
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
  ImGui::TextWrapped("%s: %s", demo_name.c_str(), s.demo().description().c_str());
  ImGui::PopTextWrapPos();
  ImGui::Text("device: %s", s.devices().names().c_str());
  ImGui::Text("GL %s", gl_version.substr(0, gl_version.find(',')).c_str());
  ImGui::Separator();
  ImGui::Text("%.2f FPS   update %.2f ms   render %.2f ms", fps, s.update_ms(), s.render_ms());
  ImGui::Text("%.2f Mrays/s   %dx%d", s.mrays_per_s(), s.image_width(), s.image_height());
  const RenderStats& st = s.stats();
  ImGui::Text("rays: %zu camera, %zu secondary, %zu shadow", st.camera_rays, st.secondary_rays, st.shadow_rays);
  // Progressive refinement restarts on any change: pause the animation (Space) and hold
  // still to let it converge.
  ImGui::Checkbox("progressive refinement", &s.controls().progressive);
  ImGui::SameLine(0.0f, ImGui::GetFontSize() * 1.5f);
  ImGui::Text("samples: %d", s.samples());
  if (ImGui::CollapsingHeader("ms per stage", ImGuiTreeNodeFlags_DefaultOpen) && ImGui::BeginTable("stages", 2)) {
    for (int i = 0; i < kStageCount; ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(stage_name(static_cast<Stage>(i)));
      ImGui::TableNextColumn();
      ImGui::Text("%8.2f ms", st.stage_ms[i]);
    }
    ImGui::EndTable();
  }
  if (!error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::Text("frame failed: %s", error.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopStyleColor();
  }
}

// Light type, depth, samples, AA, tiles, seed and colours: what the keys also change.
void draw_render_settings(Controls& c) {
  RenderSettings& rs = c.settings;
  int mode = c.light_mode == LightMode::kPoint ? 0 : 1;
  ImGui::Text("light (T):");
  ImGui::SameLine();
  ImGui::RadioButton("point", &mode, 0);
  ImGui::SameLine();
  ImGui::RadioButton("area", &mode, 1);
  c.light_mode = mode == 0 ? LightMode::kPoint : LightMode::kArea;
  ImGui::SliderInt("depth ([ ])", &rs.max_depth, 0, kMaxDepth);
  ImGui::SliderInt("area samples (- =)", &rs.area_light_samples, 1, kMaxAreaSamples, "%d", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("lights keep their own sample counts", &c.lights_keep_samples);
  ImGui::SliderInt("glossy samples (, .)", &rs.glossy_samples, 1, kMaxGlossySamples, "%d", ImGuiSliderFlags_Logarithmic);
  bool aa = rs.samples_per_pixel > 1;
  if (ImGui::Checkbox("anti-aliasing (X)", &aa)) rs.samples_per_pixel = aa ? kAntiAliasSpp : 1;
  ImGui::SliderInt("samples per pixel", &rs.samples_per_pixel, 1, 64, "%d", ImGuiSliderFlags_Logarithmic);
  int tile = 0;
  for (size_t i = 0; i < kTileSizes.size(); ++i)
    if (kTileSizes[i] <= rs.tile_size) tile = static_cast<int>(i);
  const char* tiles[] = {"8", "16", "32", "64", "128", "256", "512", "1024"};
  if (ImGui::Combo("tile size (Tab)", &tile, tiles, IM_ARRAYSIZE(tiles))) rs.tile_size = kTileSizes[tile];
  ImGui::Checkbox("jitter 1 spp", &rs.jitter);  // progressive refinement jitters every sample anyway
  int seed = static_cast<int>(rs.seed);
  if (ImGui::InputInt("seed", &seed)) rs.seed = static_cast<uint32_t>(std::max(0, seed));
  ImGui::SliderFloat("min weight", &rs.min_weight, 0.0f, 0.1f, "%.4f", ImGuiSliderFlags_Logarithmic);
  ImGui::ColorEdit3("ambient", &rs.ambient.x, ImGuiColorEditFlags_Float);
  ImGui::ColorEdit3("background", &rs.background.x, ImGuiColorEditFlags_Float);
}

// The render size, the speeds, the animation's clock, the camera and the buttons.
void draw_view_settings(Session& s, PanelState& p) {
  Controls& c = s.controls();
  RenderSettings& rs = c.settings;
  ImGui::Checkbox("follow window", &p.follow_window);
  if (p.follow_window) {
    ImGui::SliderFloat("render scale", &p.render_scale, 0.1f, 1.0f);
  } else {
    int size[2] = {rs.width, rs.height};
    if (ImGui::InputInt2("render size", size)) {
      rs.width = std::clamp(size[0], 8, kMaxImageSide);
      rs.height = std::clamp(size[1], 8, kMaxImageSide);
    }
  }
  ImGui::SliderFloat("camera speed (wheel)", &c.speed, 1e-3f, 1e4f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::SliderFloat("light speed", &c.light_speed, 1e-3f, 1e4f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::SliderFloat("area light size", &c.area_light_size, 1e-3f, 1e3f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("pause the animation (Space)", &c.paused);
  ImGui::SameLine();
  ImGui::Text("t = %.2f s", s.time());
  if (s.demo().camera_follows()) ImGui::TextUnformatted("camera: follows the demo");
  ImGui::Text("camera: %.2f %.2f %.2f", c.camera.position.x, c.camera.position.y, c.camera.position.z);
  if (ImGui::Button("screenshot (P)")) p.screenshot = true;
  ImGui::SameLine();
  if (ImGui::Button("help (H)")) c.help = !c.help;
  ImGui::SameLine();
  if (ImGui::Button("quit (Esc)")) p.quit = true;
}

}  // namespace

void draw_letterboxed(unsigned int texture, int width, int height) {
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  const float scale = std::min(ds.x / width, ds.y / height);
  const ImVec2 size(width * scale, height * scale);
  const ImVec2 p0((ds.x - size.x) * 0.5f, (ds.y - size.y) * 0.5f);
  ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)), p0,
                                           ImVec2(p0.x + size.x, p0.y + size.y));
}

void draw_panel(Session& s, const std::string& demo_name, const std::string& gl_version, PanelState& p,
                const std::string& error, double fps) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("zrak", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  draw_status(s, demo_name, gl_version, error, fps);
  if (ImGui::CollapsingHeader("settings (keys: H)")) {
    draw_render_settings(s.controls());
    ImGui::Separator();
    draw_view_settings(s, p);
  }
  ImGui::End();
}

void draw_help() {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Help (H)", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
    for (const ControlHelp& row : control_help()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.keys);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.action);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace zrak::demo
