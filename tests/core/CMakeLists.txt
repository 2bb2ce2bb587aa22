# Core unit tests and the plugin-loader fixtures. Each fixture plugin goes into
# its own folder under tests/fixtures/<case>/ so a test can point --plugin-path
# at exactly one situation.
set(VGRASP_FIXTURE_DIR "${PROJECT_BINARY_DIR}/tests/fixtures")
function(vgrasp_fixture_plugin target case)
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE vgrasp_core)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY "${VGRASP_FIXTURE_DIR}/${case}")
endfunction()
vgrasp_fixture_plugin(fixture_good good fixtures/good_plugin.cpp)
vgrasp_fixture_plugin(fixture_duplicate duplicate fixtures/duplicate_plugin.cpp)
vgrasp_fixture_plugin(fixture_abi abi fixtures/abi_mismatch_plugin.cpp)
vgrasp_fixture_plugin(fixture_no_entry no_entry fixtures/no_entry_plugin.cpp)
add_library(fixture_missing_symbol MODULE fixtures/missing_symbol_plugin.cpp)
set_target_properties(fixture_missing_symbol PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY "${VGRASP_FIXTURE_DIR}/missing_symbol")
target_link_options(fixture_missing_symbol PRIVATE "LINKER:--unresolved-symbols=ignore-all")

vgrasp_add_test(core_math_tests SOURCES test_rotation.cpp test_rigid_transform.cpp test_statistics.cpp test_valve_frame.cpp)
vgrasp_add_test(core_io_tests SOURCES test_value_yaml.cpp test_param_schema.cpp test_options.cpp test_input_limits.cpp test_resources.cpp test_clock.cpp)
vgrasp_add_test(core_registry_tests SOURCES test_registry.cpp test_cli_plugins.cpp)
target_compile_definitions(core_registry_tests PRIVATE VGRASP_FIXTURE_DIR="${VGRASP_FIXTURE_DIR}")
add_dependencies(core_registry_tests fixture_good fixture_duplicate fixture_abi fixture_no_entry
                 fixture_missing_symbol)

# The SDK test installs vgrasp into a temporary prefix and builds the
# out-of-tree example plugin from docs/examples/ against it.
add_test(NAME core_sdk_out_of_tree_plugin
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/tests/sdk -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_test.cmake)
set_tests_properties(core_sdk_out_of_tree_plugin PROPERTIES TIMEOUT 600 LABELS sdk)
