# vgrasp — vision-guided approach-to-grasp for humanoid robots.
# C is enabled because VTK 9.1's CMake config (via MPI) needs it.
cmake_minimum_required(VERSION 3.25)
project(vgrasp VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Vision-guided approach-to-grasp framework")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(VGRASP_BUILD_CONSOLE "Build the Qt5/VTK operator console" ON)
option(VGRASP_BUILD_TESTS "Build the tests" ON)
option(VGRASP_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(GNUInstallDirs)
# Build tree mirrors the install tree so binaries find plugins the same way in both:
#   bin/vgrasp, lib/libvgrasp_core.so, lib/vgrasp/plugins/*.so
set(VGRASP_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/vgrasp/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(VGRASP_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${VGRASP_PLUGIN_INSTALL_DIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(VgraspPlugin)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(app)
if(VGRASP_BUILD_CONSOLE)
  # VTK's config needs MPI findable (libvtk9-dev pulls in OpenMPI headers).
  find_package(MPI COMPONENTS C)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL Charts Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore
               InteractionStyle RenderingAnnotation FiltersSources CommonCore)
  add_subdirectory(ui)
  add_subdirectory(app/console)
endif()

if(VGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# SDK: headers, vgrasp_core, plugins and a CMake package for out-of-tree plugins.
include(CMakePackageConfigHelpers)
install(DIRECTORY core/include/vgrasp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vgraspTargets NAMESPACE vgrasp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vgrasp)
configure_package_config_file(cmake/vgraspConfig.cmake.in
  "${PROJECT_BINARY_DIR}/vgraspConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vgrasp)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/vgraspConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/vgraspConfig.cmake"
              "${PROJECT_BINARY_DIR}/vgraspConfigVersion.cmake"
              cmake/VgraspPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vgrasp)
install(DIRECTORY resources/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vgrasp)
