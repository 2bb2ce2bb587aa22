# head_eye: the head_eye_calibrator components (shen2007, refined, and five
# OpenCV methods). Ceres lives only in zyz_refinement.cpp and refined_solver.cpp
# (pattern_pose_residual.h's functor), OpenCV only in opencv_methods.cpp;
# noise_models.cpp and variance_components.cpp are Eigen only (the variance
# components' test compiles that file directly).
vgrasp_add_plugin(head_eye
  SOURCES head_eye_plugin.cpp shen2007.cpp zyz_refinement.cpp pattern_pose_residual.cpp noise_models.cpp
          refined_solver.cpp variance_components.cpp opencv_methods.cpp
  LINK Ceres::ceres opencv_core opencv_calib3d)
