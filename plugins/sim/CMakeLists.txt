# The simulator: robot_backend `sim` and its software renderer.
# The renderer is a static library so tests and benchmarks can drive it directly.
add_library(vgrasp_sim_render STATIC renderer.cpp)
target_link_libraries(vgrasp_sim_render PUBLIC vgrasp_core)
target_include_directories(vgrasp_sim_render PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(vgrasp_sim_render PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
set_target_properties(vgrasp_sim_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

vgrasp_add_plugin(sim SOURCES sim_plugin.cpp sim_backend.cpp sim_scenario.cpp LINK vgrasp_sim_render)
target_compile_options(sim PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
