# Simulator: kinematics, scenario, renderer and the `sim` robot backend.
vgrasp_add_test(sim_dh_chain SOURCES test_dh_chain.cpp)
vgrasp_add_test(sim_render SOURCES test_render.cpp LINK vgrasp_sim)
vgrasp_add_test(sim_backend SOURCES test_sim_backend.cpp LINK vgrasp_sim)
add_dependencies(sim_backend sim)
vgrasp_add_test(sim_cli_simulate SOURCES test_cli_simulate.cpp LINK ${OpenCV_LIBS})
add_dependencies(sim_cli_simulate sim)
if(TARGET camera_models)
  add_dependencies(sim_render camera_models)
  add_dependencies(sim_backend camera_models)
  add_dependencies(sim_cli_simulate camera_models)
endif()

# The render benchmark (tests/benchmarks/bench_render.cpp) drives the simulator
# library directly; the benchmark folder is configured before this one.
if(TARGET bench_render)
  target_link_libraries(bench_render PRIVATE vgrasp_sim)
  add_dependencies(bench_render sim)
  if(TARGET camera_models)
    add_dependencies(bench_render camera_models)
  endif()
endif()

# Byte-identity of the default scenario's renders (hashes in data/render_golden.txt).
vgrasp_add_test(sim_render_golden SOURCES test_render_golden.cpp LINK vgrasp_sim)
if(TARGET camera_models)
  add_dependencies(sim_render_golden camera_models)
endif()
