# A ROS camera_info file as camera_calibration writes it (plumb_bob, 640x480).
image_width: 640
image_height: 480
camera_name: front_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [525.5, 0.0, 319.2, 0.0, 523.1, 241.7, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [480.2, 0.0, 320.4, 0.0, 0.0, 478.9, 240.1, 0.0, 0.0, 0.0, 1.0, 0.0]
