# `vgrasp simulate head-eye` end to end: simulated stereo images → chessboard
# corners → board poses → dataset.yaml → `calibrate head-eye` (issue 4, item 5).
vgrasp_add_test(sim_head_eye_cli SOURCES test_sim_head_eye.cpp)
foreach(plugin sim camera_models head_eye)
  if(TARGET ${plugin})
    add_dependencies(sim_head_eye_cli ${plugin})
  endif()
endforeach()
