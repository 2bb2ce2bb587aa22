# Head-eye calibration tests (issue 4).
vgrasp_add_test(head_eye_methods_test SOURCES test_head_eye_methods.cpp)
add_dependencies(head_eye_methods_test head_eye)
vgrasp_add_test(head_eye_cli_test SOURCES test_head_eye_cli.cpp)
add_dependencies(head_eye_cli_test head_eye)
