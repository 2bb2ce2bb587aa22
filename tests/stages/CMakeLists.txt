# The stage laws are also compiled into the test (not only loaded from the
# plugin) so their static pieces (TiltRate, TurnTwist, …) can be tested directly.
set(_stages_dir "${PROJECT_SOURCE_DIR}/plugins/stages")
vgrasp_add_test(stages_controllers_test SOURCES test_stage_controllers.cpp
  ${_stages_dir}/stage_common.cpp ${_stages_dir}/precise_align.cpp ${_stages_dir}/grasp.cpp)
target_include_directories(stages_controllers_test PRIVATE "${_stages_dir}")
add_dependencies(stages_controllers_test stages)
vgrasp_add_test(stages_setup_test SOURCES test_stage_setup.cpp)
target_include_directories(stages_setup_test PRIVATE "${_stages_dir}")
add_dependencies(stages_setup_test vgrasp stages sim perception camera_models)
