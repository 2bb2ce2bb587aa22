# The perception plugin (issues 6, 15): feature detectors color_marks and
# rect_vertices (OpenCV imgproc), pose estimators shape_ml_stereo and shape_ml
# (Ceres' TinySolver), shape_constraint, shape_constraint_stereo (Ceres),
# stereo_triangulation and ippe (OpenCV calib3d).
# OpenCV and Ceres headers are confined to the files that need them.
vgrasp_add_plugin(perception
  SOURCES perception_plugin.cpp color_segmentation.cpp color_marks.cpp rect_vertices.cpp
          estimator_common.cpp pose_estimators.cpp stereo_refine.cpp ippe_estimator.cpp
          side_samples.cpp rectangle_fit.cpp shape_ml.cpp
  LINK opencv_core opencv_imgproc opencv_calib3d Ceres::ceres)
target_compile_options(perception PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
