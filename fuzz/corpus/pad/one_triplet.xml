<pad name="small" size_m="0.5" inner_ratios="0 0.4">
  <triplet disc_radius_m="0.03" side_m="0.12" rotation_deg="15" codes="1 0 0"/>
</pad>
