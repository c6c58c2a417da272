# A fisheye camera_info (equidistant model, OpenCV fisheye k1..k4), 1280x800.
image_width: 1280
image_height: 800
camera_name: fisheye
camera_matrix:
  rows: 3
  cols: 3
  data: [420.0, 0.0, 641.5, 0.0, 419.0, 399.5, 0.0, 0.0, 1.0]
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [0.021, -0.0065, 0.0011, -0.0002]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [420.0, 0.0, 641.5, 0.0, 0.0, 419.0, 399.5, 0.0, 0.0, 0.0, 1.0, 0.0]
