# Simulator: kinematics, scenario, renderer and the `sim` robot backend.
vgrasp_add_test(sim_dh_chain SOURCES test_dh_chain.cpp)
