# feature_detector `chessboard` (plugins/calib_targets) on boards rendered
# here with exact corners.
vgrasp_add_test(calib_targets_chessboard SOURCES test_chessboard_detector.cpp)
if(TARGET calib_targets)
  add_dependencies(calib_targets_chessboard calib_targets)
endif()
