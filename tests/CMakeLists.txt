# Tests. vgrasp_add_test(<name> SOURCES ... [LINK ...] [LABELS ...]) builds one
# GoogleTest executable and registers its tests with ctest. Every folder under
# tests/ with a CMakeLists.txt is added. Test data live in tests/data/;
# ../shared/data (outside the repo) is passed as VGRASP_SHARED_DATA when present.
find_package(GTest REQUIRED)
include(GoogleTest)

get_filename_component(VGRASP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(VGRASP_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

function(vgrasp_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LINK;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vgrasp_core GTest::gtest GTest::gtest_main GTest::gmock ${ARG_LINK})
  target_compile_definitions(${name} PRIVATE
    VGRASP_TEST_DATA_DIR="${VGRASP_TEST_DATA_DIR}"
    VGRASP_SHARED_DATA_DIR="${VGRASP_SHARED_DATA_DIR}"
    VGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VGRASP_BINARY_DIR="${PROJECT_BINARY_DIR}"
    VGRASP_CLI="$<TARGET_FILE:vgrasp>"
    VGRASP_PLUGIN_DIR="${VGRASP_PLUGIN_OUTPUT_DIR}")
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/tests")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
  # Tests that run the CLI or load plugins need them built first.
  add_dependencies(${name} vgrasp)
endfunction()

file(GLOB VGRASP_TEST_DIRS LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "*")
list(SORT VGRASP_TEST_DIRS)
foreach(dir ${VGRASP_TEST_DIRS})
  if(IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${dir}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
