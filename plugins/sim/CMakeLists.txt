# The simulator: robot_backend `sim`, its scenario model and software renderer.
# Everything but the registration is a static library, so tests, benchmarks and
# the CLI-independent tools can drive the renderer and the backend directly.
add_library(vgrasp_sim STATIC renderer.cpp sim_scenario.cpp sim_backend.cpp)
target_link_libraries(vgrasp_sim PUBLIC vgrasp_core)
target_include_directories(vgrasp_sim PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(vgrasp_sim PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
set_target_properties(vgrasp_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

vgrasp_add_plugin(sim SOURCES sim_plugin.cpp LINK vgrasp_sim)
target_compile_options(sim PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
