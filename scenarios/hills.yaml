# Grades up to 6 % and 4 % crossfall on a larger loop at 60 km/h design speed (6 m dashes,
# 9 m gaps, 0.15 m paint): for ground-plane estimation.
version: 1
name: hills
world:
  seed: 3
  origin: {latitude_deg: 30.274, longitude_deg: 120.155, altitude_m: 40.0}
  loop: {width_m: 700, height_m: 420, corner_radius_m: 80, clothoid_m: 50, jitter_m: 25}
  cross_streets: 2
  cross_street_overhang_m: 60
  lanes: {per_direction: 2, cross_per_direction: 1, width_m: 3.5}
  design_speed_kmh: 60
  elevation: {max_grade: 0.06, hills: 4, vertical_curve_m: 50, max_crossfall: 0.04}
  poles:
    lamp_spacing_m: [30, 40]
    lamp_height_m: [9, 12]
    lamp_arrangement: both_sides
    sign_spacing_m: 150
  background_density: 0.3
rig:
  camera: {resolution_scale: 0.5, rate_hz: 10}
routes:
  - name: loop_inner
    road: loop
    direction: forward
    lane: 0
    start_s_m: 0
    laps: 1.0
  - name: loop_reverse
    road: loop
    direction: backward
    lane: 1
    start_s_m: 600
    laps: 1.0
drives:
  - name: map_hills
    role: mapping
    route: loop_inner
    season: summer
    time_of_day_h: 11.0
    traffic_density: 0.2
    cruise_speed_kmh: 55
    seed: 5
  - name: map_reverse      # the loop driven the other way: the map must not depend on it
    role: mapping
    route: loop_reverse
    season: summer
    time_of_day_h: 10.0
    traffic_density: 0.2
    cruise_speed_kmh: 50
    seed: 9
  - name: loc_hills
    role: localization
    route: loop_inner
    season: summer
    time_of_day_h: 17.0
    traffic_density: 0.4
    cruise_speed_kmh: 50
    seed: 6
  - name: loc_reverse
    role: localization
    route: loop_reverse
    season: summer
    time_of_day_h: 9.0
    traffic_density: 0.3
    cruise_speed_kmh: 50
    seed: 8
