# The simulator: robot_backend `sim`, its scenario model and software renderer
# (the renderer's parts in render/, see renderer.h). Everything but the
# registration is a static library, so tests, benchmarks and the
# CLI-independent tools can drive the renderer and the backend directly.
add_library(vgrasp_sim STATIC
  scene.cpp
  renderer.cpp
  render/ray_table.cpp
  render/camera_scene.cpp
  render/tile_culling.cpp
  render/shading.cpp
  render/value_noise.cpp
  render/anti_aliasing.cpp
  render/sensor_noise.cpp
  render/frame_output.cpp
  sim_scenario.cpp
  sim_backend.cpp)
target_link_libraries(vgrasp_sim PUBLIC vgrasp_core)
target_include_directories(vgrasp_sim PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(vgrasp_sim PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
set_target_properties(vgrasp_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

vgrasp_add_plugin(sim SOURCES sim_plugin.cpp LINK vgrasp_sim)
target_compile_options(sim PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
