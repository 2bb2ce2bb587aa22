# vgrasp_ui: Qt5 widgets and VTK views of the operator console. Knows core,
# never a plugin.
set(CMAKE_AUTOMOC ON)
file(GLOB VGRASP_UI_SOURCES CONFIGURE_DEPENDS src/*.cpp include/vgrasp_ui/*.h)
add_library(vgrasp_ui STATIC ${VGRASP_UI_SOURCES})
target_include_directories(vgrasp_ui PUBLIC include)
target_link_libraries(vgrasp_ui PUBLIC vgrasp_core Qt5::Widgets Qt5::OpenGL Qt5::Charts ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS vgrasp_ui MODULES ${VTK_LIBRARIES})
