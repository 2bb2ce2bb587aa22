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
# The second image source (issue 15): the independent area-coverage renderer
# (no code shared with plugins/sim — it links neither vgrasp_sim nor its
# sources), and the peer estimators (OpenCV IPPE/SQPnP, Ceres LM, triangulation
# + Umeyama) for the perception tests and benchmarks.
add_library(vgrasp_independent_renderer STATIC independent_renderer.cpp)
target_link_libraries(vgrasp_independent_renderer PUBLIC vgrasp_core opencv_core opencv_imgproc)
target_include_directories(vgrasp_independent_renderer PUBLIC "${PROJECT_SOURCE_DIR}/tests")
add_library(vgrasp_pose_peers STATIC pose_peers.cpp)
target_link_libraries(vgrasp_pose_peers PUBLIC vgrasp_core opencv_core opencv_calib3d Ceres::ceres)
target_include_directories(vgrasp_pose_peers PUBLIC "${PROJECT_SOURCE_DIR}/tests")
# The perception benchmarks (tests/benchmarks/bench_perception*.cpp) render their
# stereo pairs with the simulator's renderer and the independent one.
foreach(bench bench_perception bench_perception_robustness)
  if(TARGET ${bench})
    target_link_libraries(${bench} PRIVATE vgrasp_sim vgrasp_independent_renderer vgrasp_pose_peers)
    add_dependencies(${bench} perception)
    if(TARGET camera_models)
      add_dependencies(${bench} camera_models)
    endif()
  endif()
endforeach()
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
# The independent renderer against exact geometry and the ray-cast definition,
# and accuracy on both image sources against ground truth (issue 15).
vgrasp_add_test(perception_two_sources SOURCES test_independent_renderer.cpp test_two_sources.cpp
                LINK vgrasp_sim vgrasp_independent_renderer vgrasp_pose_peers ${OpenCV_LIBS})
add_dependencies(perception_two_sources perception)
if(TARGET camera_models)
  add_dependencies(perception_two_sources camera_models)
endif()
