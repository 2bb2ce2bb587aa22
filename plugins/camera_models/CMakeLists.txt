# camera_models: the `camera_model` components radial2 (the chapter's lens
# model), opencv (pinhole + Brown-Conrady, as cv::projectPoints) and pinhole.
# Eigen only: no OpenCV, no Ceres.
vgrasp_add_plugin(camera_models SOURCES
  camera_models_plugin.cpp
  radial2_camera.cpp
  opencv_camera.cpp
  pinhole_camera.cpp)
target_compile_options(camera_models PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
