# `vgrasp calibrate stereo --model radial2` on stereo images rendered by the
# simulator (robot_backend `sim`) of a chessboard in 14 poses; the recovered rig
# is compared with the scenario's TRUE rig (issue 3, last item).
vgrasp_add_test(sim_stereo_calibration_cli SOURCES test_sim_stereo_calibration.cpp LINK ${OpenCV_LIBS})
foreach(plugin sim camera_models camera_calibration)
  if(TARGET ${plugin})
    add_dependencies(sim_stereo_calibration_cli ${plugin})
  endif()
endforeach()
