# Perception tests (issue 6). Synthetic images come from perception_fixtures.h
# (test fixtures: ray-cast marks + OpenCV clutter), until the simulator renders.
vgrasp_add_test(perception_rectangle_pose SOURCES test_rectangle_pose.cpp LINK ${OpenCV_LIBS})
vgrasp_add_test(perception_plugin SOURCES test_detectors.cpp test_estimators.cpp LINK ${OpenCV_LIBS})
add_dependencies(perception_plugin perception)
vgrasp_add_test(perception_cli SOURCES test_cli_measure.cpp LINK ${OpenCV_LIBS})
add_dependencies(perception_cli perception)
if(TARGET camera_models)
  add_dependencies(perception_cli camera_models)  # the embedded rig's radial2 cameras
endif()
# The perception benchmark (tests/benchmarks/bench_perception.cpp) renders its
# stereo pairs with the simulator's renderer and the camera_models' radial2.
if(TARGET bench_perception)
  target_link_libraries(bench_perception PRIVATE vgrasp_sim)
  add_dependencies(bench_perception perception)
  if(TARGET camera_models)
    add_dependencies(bench_perception camera_models)
  endif()
endif()
# Simulator-rendered stereo pairs (sim_stereo.h): edge bias, side assignment,
# Cramér–Rao multiples.
vgrasp_add_test(perception_sim SOURCES test_sim_renders.cpp LINK vgrasp_sim ${OpenCV_LIBS})
add_dependencies(perception_sim perception)
if(TARGET camera_models)
  add_dependencies(perception_sim camera_models)
endif()
# The colour table (HsvLut) against the exact HSV test on all 2^24 colours:
# color_segmentation.cpp is compiled in (internal to the plugin).
vgrasp_add_test(perception_color_lut SOURCES test_color_lut.cpp
                ${PROJECT_SOURCE_DIR}/plugins/perception/color_segmentation.cpp LINK opencv_core opencv_imgproc)
# The maximum-likelihood estimators (shape_ml_stereo, shape_ml) on exact
# synthetic edge samples and corners, against the Cramér–Rao bounds of the
# measurements they use; option validation of every perception component.
vgrasp_add_test(perception_shape_ml SOURCES test_shape_ml.cpp LINK ${OpenCV_LIBS})
add_dependencies(perception_shape_ml perception)
