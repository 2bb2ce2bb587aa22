# head_eye: the head_eye_calibrator components (shen2007, refined, and five
# OpenCV methods). Ceres lives only in nls.cpp, OpenCV only in opencv_methods.cpp;
# variance_components.cpp is Eigen only (tests compile it directly).
vgrasp_add_plugin(head_eye
  SOURCES head_eye_plugin.cpp shen2007.cpp nls.cpp variance_components.cpp opencv_methods.cpp
  LINK Ceres::ceres opencv_core opencv_calib3d)
