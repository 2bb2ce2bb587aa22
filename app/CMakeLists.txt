# vgrasp (headless CLI). Subcommands are cmd_*.cpp files, one each, globbed.
file(GLOB VGRASP_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_executable(vgrasp ${VGRASP_CLI_SOURCES})
target_link_libraries(vgrasp PRIVATE vgrasp_core CLI11::CLI11 ${OpenCV_LIBS})
target_compile_definitions(vgrasp PRIVATE VGRASP_VERSION="${PROJECT_VERSION}")
target_compile_options(vgrasp PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
install(TARGETS vgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
