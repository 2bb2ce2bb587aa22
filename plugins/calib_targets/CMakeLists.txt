# The calib_targets plugin: feature detectors for calibration targets
# (`chessboard`: OpenCV's chessboard corners, sub-pixel refined, optionally in
# the board frame's order). Used by `vgrasp calibrate camera|stereo|head-eye`
# and `vgrasp simulate head-eye` through the registry.
vgrasp_add_plugin(calib_targets
  SOURCES calib_targets_plugin.cpp chessboard_detector.cpp
  LINK opencv_core opencv_imgproc opencv_calib3d)
target_compile_options(calib_targets PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
