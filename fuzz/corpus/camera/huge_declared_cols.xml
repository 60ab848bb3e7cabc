<?xml version="1.0"?>
<opencv_storage>
<image_width>95</image_width>
<image_height>72</image_height>
<camera_matrix type_id="opencv-matrix"><rows>3</rows><cols>Ò</cols><dt>d</dt>
  <data>90. 0. 47.5 0. 90. 35.5 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix"><rows>1</rows><cols>4</cols><dt>d</dt>
  <data>-5.1 2030.0 .001 -0.001</data></distortion_coefficients>
</opencv_storage>
