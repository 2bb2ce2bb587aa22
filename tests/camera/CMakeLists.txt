# Camera models, rig files, triangulation, camera file import/export, the
# camera CLI and calibration. Tests that create cameras need the camera_models
# plugin; calibration tests need camera_calibration too.
vgrasp_add_test(camera_model_tests SOURCES test_camera_models.cpp LINK ${OpenCV_LIBS})
add_dependencies(camera_model_tests camera_models)


vgrasp_add_test(camera_rig_tests SOURCES test_rig_file.cpp test_cli_camera.cpp)
add_dependencies(camera_rig_tests camera_models)

vgrasp_add_test(camera_geometry_tests SOURCES test_triangulation.cpp test_camera_io.cpp test_undistorter.cpp
                LINK ${OpenCV_LIBS})
add_dependencies(camera_geometry_tests camera_models)

vgrasp_add_test(camera_calibration_tests SOURCES test_calibration.cpp test_calibration_rendered.cpp LINK ${OpenCV_LIBS})
add_dependencies(camera_calibration_tests camera_models camera_calibration)

# The stereo benchmark (tests/benchmarks/) loads both plugins at run time.
if(TARGET bench_stereo_calibration)
  add_dependencies(bench_stereo_calibration camera_models camera_calibration)
endif()
