# The default scenario: a town block loop (about 1.4 km) crossed by one street, two lanes per
# direction on the loop and one on the street, every sign and pole type, gentle hills.
version: 1
name: town_loop
world:
  seed: 7
  origin: {latitude_deg: 30.274, longitude_deg: 120.155, altitude_m: 10.0}
  loop: {width_m: 420, height_m: 260, corner_radius_m: 45, clothoid_m: 30, jitter_m: 15}
  cross_streets: 1
  cross_street_overhang_m: 80
  lanes: {per_direction: 2, cross_per_direction: 1, width_m: 3.5}
  design_speed_kmh: 50
  elevation: {max_grade: 0.03, hills: 2, vertical_curve_m: 60, max_crossfall: 0.02}
  poles:
    lamp_spacing_m: [25, 40]
    lamp_height_m: [8, 12]
    lamp_arrangement: st