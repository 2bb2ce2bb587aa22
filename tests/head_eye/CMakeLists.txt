# Head-eye calibration tests (issue 4).
vgrasp_add_test(head_eye_methods_test SOURCES test_head_eye_methods.cpp)
add_dependencies(head_eye_methods_test head_eye)
vgrasp_add_test(head_eye_cli_test SOURCES test_head_eye_cli.cpp)
add_dependencies(head_eye_cli_test head_eye)
# The plugin's Eigen-only variance components, compiled into the test directly.
vgrasp_add_test(head_eye_variance_components_test
  SOURCES test_variance_components.cpp ${PROJECT_SOURCE_DIR}/plugins/head_eye/variance_components.cpp)
target_include_directories(head_eye_variance_components_test PRIVATE "${PROJECT_SOURCE_DIR}/plugins/head_eye")
vgrasp_add_test(head_eye_dataset_limits_test SOURCES test_dataset_limits.cpp)
