# Subcommand behaviour shared by several commands (the scenario's backend).
vgrasp_add_test(cli_scenario_backend SOURCES test_scenario_backend.cpp)
foreach(plugin sim camera_models calib_targets)
  if(TARGET ${plugin})
    add_dependencies(cli_scenario_backend ${plugin})
  endif()
endforeach()
