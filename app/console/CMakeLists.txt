add_executable(vgrasp-console main.cpp)
target_link_libraries(vgrasp-console PRIVATE vgrasp_ui)
install(TARGETS vgrasp-console RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
