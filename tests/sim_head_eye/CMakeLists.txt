# `vgrasp simulate head-eye` end to end: simulated stereo images → chessboard
# corners → board poses → dataset.yaml → `calibrate head-eye` (issue 4, item 5).
vgrasp_add_test(sim_head_eye_cli SOURCES test_sim_head_eye.cpp)
foreach(plugin sim camera_models head_eye)
  if(TARGET ${plugin})
    add_dependencies(sim_head_eye_cli ${plugin})
  endif()
endforeach()
if(TARGET calib_targets)
  add_dependencies(sim_head_eye_cli calib_targets)
endif()
# The pieces the command is made of (core/calib, the robot model), on exact
# synthetic data and against independent computations.
vgrasp_add_test(sim_head_eye_parts SOURCES test_stereo_board_pose.cpp test_head_pose_covariance.cpp
                test_head_eye_motion_plan.cpp)
foreach(plugin sim camera_models)
  if(TARGET ${plugin})
    add_dependencies(sim_head_eye_parts ${plugin})
  endif()
endforeach()
