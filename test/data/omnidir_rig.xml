<?xml version="1.0"?>
<opencv_storage>
<nFrames>3</nFrames>
<image_width>1200</image_width>
<image_height>800</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    300. 0. 600. 0. 200. 400. 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>1</rows>
  <cols>4</cols>
  <dt>d</dt>
  <data>
    0. 0. 0. 0.</data></distortion_coefficients>
<xi>5.0000000000000000e-01</xi>
<!-- a set of 6-tuples (rotation vector + translation vector) for each view -->
<extrinsic_parameters type_id="opencv-matrix">
  <rows>3</rows>
  <cols>6</cols>
  <dt>d</dt>
  <data>
    2.5551304623184596e+00 -8.7242949935743175e-01
    1.2013434387321937e+00 -1.0841238306682904e+01
    3.6696322295826278e+01 8.8846697104547076e+01 1.5957178945513211e+00
    -6.5090809804135874e-01 -1.0175665966671672e+00
    5.5981323864808189e+01 -6.0286690148797419e+01
    5.1900164729931383e+01 4.8726045924655365e-01 2.2823128657224996e+00
    1.9910224155936447e+00 6.8495277335067868e+01 2.8954846585412692e+01
    3.4355989915346861e+01</data></extrinsic_parameters>
</opencv_storage>
