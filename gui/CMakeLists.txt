# The interaction layer (input events -> session commands): no ImGui, no GLFW, so that headless
# runs and tests use the same path as the window.
add_library(dronesim_interaction interaction.cpp)
target_link_libraries(dronesim_interaction PUBLIC dronesim_render)
