<?xml version="1.0"?>
<opencv_storage>
<!-- fisheyetri test fixture in the layout of OpenCV's camera_calibration sample (out_camera_data.xml);
     camera_matrix and distortion_coefficients are the values printed in OpenCV's calibration tutorial. -->
<calibration_time>"Thu 24 Dec 2026 10:00:00 UTC"</calibration_time>
<nr_of_frames>2</nr_of_frames>
<image_width>640</image_width>
<image_height>480</image_height>
<board_width>9</board_width>
<board_height>6</board_height>
<square_size>50.</square_size>
<flags>0</flags>
<fisheye_model>0</fisheye_model>
<camera_matrix type_id="opencv-matrix">
<rows>3</rows>
<cols>3</cols>
<dt>d</dt>
<data>
 6.5746697944293521e+002 0. 3.1950000000000000e+002 0.
 6.5746697944293521e+002 2.3950000000000000e+002 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
<rows>5</rows>
<cols>1</cols>
<dt>d</dt>
<data>
 -4.1802327176423804e-001 5.0715244063187526e-001 0. 0.
 -5.7843597214487474e-001</data></distortion_coefficients>
<avg_reprojection_error>3.2e-01</avg_reprojection_error>
<extrinsic_parameters type_id="opencv-matrix">
<rows>2</rows>
<cols>6</cols>
<dt>d</dt>
<data>
 0.1 -0.2 0.05 -0.2 0.1 1.5
 -0.3 0.1 0.2 0.1 -0.05 2.0</data></extrinsic_parameters>
</opencv_storage>
