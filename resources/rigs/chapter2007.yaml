# The stereo rig calibrated in Shen et al. 2007 (Tables 1 and 5, eq. 47).
# Units: mm and pixels. Camera model radial2: ku, kv are the CORRECTION
# coefficients of eq. 5 (real -> ideal). T_right_left maps left-camera
# coordinates to right-camera coordinates (p_right = T_right_left * p_left);
# its printed rotation was rounded to 4 digits and is orthonormalised on load.
units: mm
image_size: [768, 576]
left:  {model: radial2, kx: 1082.3, ky: 1067.8, u0: 324.6, v0: 248.3, ku: 4.2180e-7, kv: 3.6959e-7}
right: {model: radial2, kx: 1252.2, ky: 1242.3, u0: 335.0, v0: 292.0, ku: 3.4849e-7, kv: 3.6927e-7}
T_right_left:
  - [0.9998, -0.0198, -0.0063, -93.4482]
  - [0.0195,  0.9990, -0.0403,   1.4111]
  - [0.0071,  0.0402,  0.9991, 125.7946]
  - [0, 0, 0, 1]
