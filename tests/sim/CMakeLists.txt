# Simulator: kinematics, scenario, renderer and the `sim` robot backend.
vgrasp_add_test(sim_dh_chain SOURCES test_dh_chain.cpp)
vgrasp_add_test(sim_render SOURCES test_render.cpp LINK vgrasp_sim_render)
if(TARGET camera_models)
  add_dependencies(sim_render camera_models)
endif()
