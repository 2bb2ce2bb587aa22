# Robot descriptions (URDF, D-H) and serial-chain kinematics. KDL is the
# independent reference for FK and Jacobians and is linked here only; its
# Debian config gives variables, not a target. The reference chain is built from
# urdfdom's own model, so urdfdom is linked too.
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
add_library(vgrasp_kdl_reference STATIC kdl_reference.cpp)
target_include_directories(vgrasp_kdl_reference PUBLIC ${orocos_kdl_INCLUDE_DIRS} "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vgrasp_kdl_reference PUBLIC ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model Eigen3::Eigen)

vgrasp_add_test(robot_urdf_reader SOURCES test_urdf_reader.cpp)
vgrasp_add_test(robot_serial_chain SOURCES test_serial_chain.cpp LINK vgrasp_kdl_reference)
vgrasp_add_test(robot_arm_ik SOURCES test_arm_ik.cpp LINK vgrasp_kdl_reference)
vgrasp_add_test(robot_vendor_urdf SOURCES test_vendor_urdf.cpp LINK vgrasp_kdl_reference)
vgrasp_add_test(robot_cli SOURCES test_cli_robot.cpp LINK vgrasp_kdl_reference)
vgrasp_add_test(robot_humanoid_urdf SOURCES test_humanoid_urdf.cpp)
