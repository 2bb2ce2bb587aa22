# vgrasp_core: interfaces, registry, math, io and the engine. Public headers use
# only Eigen and the standard library; yaml-cpp and nlohmann-json are private.
# urdfdom (the URDF reader, robot/urdf_reader.cpp) is private too: no public
# header names it. Sources are globbed (CONFIGURE_DEPENDS) so adding a unit is adding its files.
file(GLOB_RECURSE VGRASP_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
find_package(urdfdom REQUIRED)  # no version file: asking for a version fails
add_library(vgrasp_core SHARED ${VGRASP_CORE_SOURCES})
add_library(vgrasp::core ALIAS vgrasp_core)
set_target_properties(vgrasp_core PROPERTIES EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vgrasp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vgrasp_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json urdfdom::urdfdom_model ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(vgrasp_core PRIVATE
  VGRASP_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
  VGRASP_PLUGIN_RELATIVE_DIR="${VGRASP_PLUGIN_INSTALL_DIR}")
target_compile_options(vgrasp_core PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
install(TARGETS vgrasp_core EXPORT vgraspTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Embed resources/**/*.yaml into the library (regenerated when any of them changes).
file(GLOB_RECURSE VGRASP_RESOURCE_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/resources/*.yaml")
string(REPLACE ";" "|" VGRASP_RESOURCE_ARG "${VGRASP_RESOURCE_FILES}")
set(VGRASP_EMBEDDED_CPP "${CMAKE_CURRENT_BINARY_DIR}/embedded_resources.cpp")
add_custom_command(OUTPUT "${VGRASP_EMBEDDED_CPP}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${VGRASP_EMBEDDED_CPP} -DROOT=${PROJECT_SOURCE_DIR}/resources
          "-DFILES=${VGRASP_RESOURCE_ARG}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedResources.cmake
  DEPENDS ${VGRASP_RESOURCE_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedResources.cmake
  COMMENT "Embedding resources/ into vgrasp_core" VERBATIM)
target_sources(vgrasp_core PRIVATE "${VGRASP_EMBEDDED_CPP}")
