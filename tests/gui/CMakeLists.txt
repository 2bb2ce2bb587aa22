# GUI tests (QTest), run under Xvfb by `make test`.
if(NOT VGRASP_BUILD_CONSOLE)
  return()
endif()
set(CMAKE_AUTOMOC ON)
add_executable(gui_console_tests test_console.cpp)
target_link_libraries(gui_console_tests PRIVATE vgrasp_ui Qt5::Test)
target_compile_definitions(gui_console_tests PRIVATE VGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gui_console_tests vgrasp)
set_target_properties(gui_console_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
add_test(NAME gui_console_tests COMMAND gui_console_tests -platform xcb)
set_tests_properties(gui_console_tests PROPERTIES TIMEOUT 900 LABELS gui
  ENVIRONMENT "VGRASP_SCREENSHOT_DIR=${PROJECT_BINARY_DIR}/tests")
