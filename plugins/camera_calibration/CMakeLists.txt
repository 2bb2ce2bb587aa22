# camera_calibration: the `camera_calibrator` component ceres_ba — a Ceres
# bundle adjustment of any camera_model (mono or stereo), initialised with
# OpenCV's planar closed form. Ceres stays in this plugin (one translation unit).
vgrasp_add_plugin(camera_calibration SOURCES ceres_ba.cpp LINK Ceres::ceres ${OpenCV_LIBS})
target_compile_options(camera_calibration PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
