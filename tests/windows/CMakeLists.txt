# Tracking windows (perception.camera_windows): the simulator renders only the
# window, detectors scan only the valid region and give the whole frame's
# result, stages::Look requests windows (whole frame when lost), the engine
# forwards the requests to the backend. stage_common.cpp is compiled in for Look().
set(_stages_dir "${PROJECT_SOURCE_DIR}/plugins/stages")
vgrasp_add_test(windows_tracking_test SOURCES test_windows.cpp ${_stages_dir}/stage_common.cpp LINK vgrasp_sim)
target_include_directories(windows_tracking_test PRIVATE "${_stages_dir}")
add_dependencies(windows_tracking_test sim perception camera_models stages)
