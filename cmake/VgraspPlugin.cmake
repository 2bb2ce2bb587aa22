# vgrasp_add_plugin(<target> SOURCES <src>... [LINK <libs>...])
# Builds a vgrasp plugin: a MODULE library linked to vgrasp::core (or the in-tree
# vgrasp_core), placed where vgrasp looks for plugins, with no "lib" prefix so
# the file name is the plugin's name.
function(vgrasp_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "vgrasp_add_plugin(${target}): SOURCES is required")
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET vgrasp::core)
    target_link_libraries(${target} PRIVATE vgrasp::core ${ARG_LINK})
  else()
    target_link_libraries(${target} PRIVATE vgrasp_core ${ARG_LINK})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED VGRASP_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY "${VGRASP_PLUGIN_OUTPUT_DIR}"
      INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION ${VGRASP_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
