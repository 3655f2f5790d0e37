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
    lamp_arrangement: staggered
    sign_spacing_m: 110
  background_density: 0.5
rig:
  camera: {resolution_scale: 0.5, rate_hz: 10}   # 640x400 keeps CI fast
  camera_mount: {forward_m: 1.8, height_m: 1.5, pitch_down_deg: 5}
  imu_position_m: [0, 0, 0.5]
  antenna_position_m: [0, 0, 1.7]
routes:
  - name: loop_outer
    road: loop
    direction: forward
    lane: 1
    start_s_m: 20
    laps: 1.15
    lane_changes:
      - {at_m: 450, to_lane: 0, length_m: 60}
      - {at_m: 900, to_lane: 1, length_m: 60}
  - name: cross_north
    road: cross_0
    direction: forward
    lane: 0
    start_s_m: 10
    length_m: 400
  - name: loop_cross_loop
    road: loop
    direction: forward
    lane: 0
    start_s_m: 20
    length_m: 15          # then left at the next junction with cross_0, and left again
    turns:
      - {road: cross_0, direction: forward, lane: 0, length_m: 100}
      - {road: loop, direction: forward, lane: 0, length_m: 300}
drives:
  - name: map_summer
    role: mapping
    route: loop_outer
    season: summer
    time_of_day_h: 12.0
    traffic_density: 0.2
    cruise_speed_kmh: 40
    seed: 11
  - name: loc_summer
    role: localization
    route: loop_outer
    season: summer
    time_of_day_h: 15.5
    traffic_density: 0.5
    cruise_speed_kmh: 45
    seed: 23
  - name: loc_turns
    role: localization
    route: loop_cross_loop
    season: summer
    time_of_day_h: 17.0
    traffic_density: 0.4
    cruise_speed_kmh: 40
    seed: 41
  - name: loc_cross
    role: localization
    route: cross_north
    season: summer
    time_of_day_h: 10.0
    traffic_density: 0.3
    cruise_speed_kmh: 35
    seed: 31
