<?xml version="1.0"?>
<!-- The default landing pad (docs: ../shared/PAD.md of the project's design notes).
     Five triplets of black discs with a common centre on a white square of 2.2 m.
     Triplet k: disc radius r_k, triangle side d_k = 4 r_k, turned by rotation_deg;
     disc j sits at angle 90 + 120 j + rotation_deg (counter-clockwise from +x, seen
     from above) on the circumcircle of radius d_k / sqrt(3). Codes: the white inner
     disc of each disc, as an index into inner_ratios (0: none). -->
<pad name="witas5" size_m="2.2" inner_ratios="0 0.30 0.55">
  <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0"  codes="1 0 0"/>
  <triplet disc_radius_m="0.04" side_m="0.16" rotation_deg="60" codes="1 1 0"/>
  <triplet disc_radius_m="0.08" side_m="0.32" rotation_deg="0"  codes="2 1 0"/>
  <triplet disc_radius_m="0.16" side_m="0.64" rotation_deg="60" codes="2 2 0"/>
  <triplet disc_radius_m="0.32" side_m="1.28" rotation_deg="0"  codes="2 0 0"/>
</pad>
