# Benchmarks (Google Benchmark): speed and accuracy tables recorded in
# docs/benchmarks.md. Not run by ctest; build target `benchmarks` builds all.
# vgrasp_add_benchmark(<name> SOURCES ... [LINK ...])
if(NOT VGRASP_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
add_custom_target(benchmarks)
function(vgrasp_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vgrasp_core benchmark::benchmark ${ARG_LINK})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${name} PRIVATE
    VGRASP_SHARED_DATA_DIR="${VGRASP_SHARED_DATA_DIR}"
    VGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VGRASP_PLUGIN_DIR="${VGRASP_PLUGIN_OUTPUT_DIR}"
    VGRASP_CLI="$<TARGET_FILE:vgrasp>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
  add_dependencies(benchmarks ${name})
  add_dependencies(${name} vgrasp)  # bench_head_eye_sim runs the CLI
endfunction()
file(GLOB VGRASP_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${VGRASP_BENCH_SOURCES})
  get_filename_component(stem "${src}" NAME_WE)
  vgrasp_add_benchmark(${stem} SOURCES "${src}" LINK ${OpenCV_LIBS} Ceres::ceres)
endforeach()

# Optional peer for bench_head_eye: ViSP's vpHandEyeCalibration (Debian
# `libvisp-dev`). Used when found; nothing else needs or looks for it. Found
# inside a function: VISPConfig.cmake appends to CMAKE_CXX_FLAGS (-fopenmp,
# -fPIC), which must not leak into the other benchmarks.
function(vgrasp_bench_head_eye_visp)
  find_package(VISP QUIET COMPONENTS visp_vision)
  if(VISP_FOUND)
    target_compile_definitions(bench_head_eye PRIVATE VGRASP_HAVE_VISP=1)
    target_include_directories(bench_head_eye SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
    target_link_libraries(bench_head_eye PRIVATE ${VISP_LIBRARIES})
    message(STATUS "bench_head_eye: ViSP ${VISP_VERSION} found, vpHandEyeCalibration is compared")
  endif()
endfunction()
if(TARGET bench_head_eye)
  vgrasp_bench_head_eye_visp()
endif()
