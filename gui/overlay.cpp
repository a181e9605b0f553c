#include "gui/overlay.hpp"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <stdexcept>

namespace dronesim {

PanelOverlay::PanelOverlay(Interaction& input) : panel_(input) {
  input.session().add_listener(&panel_);
  IMGUI_CHECKVERSION();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // nothing written beside the run
  io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
  ImGui::StyleColorsDark();
  if (!ImGui_ImplOpenGL3_Init("#version 330")) throw std::runtime_error("ImGui OpenGL3 backend failed to start");
}

PanelOverlay::~PanelOverlay() {
  ImGui::SetCurrentContext(context_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(context_);
}

void PanelOverlay::draw(int width, int height, double dt) {
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = static_cast<float>(dt > 0.0 ? dt : 1.0 / 30.0);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  panel_.draw(width, height, loop_);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void mark_selection(Snapshot& snapshot, const Interaction& input) {
  const std::vector<char>& sel = input.selected();
  for (std::size_t i = 0; i < snapshot.drones.size() && i < sel.size(); ++i) snapshot.drones[i].selected = sel[i] != 0;
}

}  // namespace dronesim
