# Training set for the learned detector (models/training/README.md): a world whose seed is no
# scenario's in scenarios/, driven under every appearance preset at 2 frames a second.
version: 1
name: train_d
world:
  seed: 1004
  origin: {latitude_deg: 30.274, longitude_deg: 120.155, altitude_m: 20.0}
  loop: {width_m: 640, height_m: 380, corner_radius_m: 70, clothoid_m: 45, jitter_m: 22}
  cross_streets: 2
  cross_street_overhang_m: 70
  lanes: {per_direction: 2, cross_per_direction: 2, width_m: 3.5}
  design_speed_kmh: 60
  elevation: {max_grade: 0.04, hills: 3, vertical_curve_m: 60, max_crossfall: 0.03}
  poles:
    lamp_spacing_m: [30, 42]
    lamp_height_m: [9, 12]
    lamp_arrangement: staggered
    sign_spacing_m: 140
  background_density: 0.3
rig:
  camera: {resolution_scale: 0.5, rate_hz: 2}
  camera_mount: {forward_m: 1.8, height_m: 1.5, pitch_down_deg: 5}
  imu_position_m: [0, 0, 0.5]
  antenna_position_m: [0, 0, 1.7]
routes:
  - {name: loop_forward, road: loop, direction: forward, lane: 0, start_s_m: 10, laps: 0.55}
  - {name: loop_backward, road: loop, direction: backward, lane: 1, start_s_m: 30, laps: 0.55}
  - {name: cross, road: cross_0, direction: forward, lane: 0, start_s_m: 10, length_m: 250}
drives:
  - {name: summer_0, role: mapping, route: loop_backward, season: summer, time_of_day_h: 12.5, traffic_density: 0.3, cruise_speed_kmh: 50, seed: 10040}
  - {name: autumn_1, role: localization, route: cross, season: autumn, time_of_day_h: 17.6, traffic_density: 0.6, cruise_speed_kmh: 35, seed: 10041}
  - {name: winter_2, role: localization, route: loop_forward, season: winter, time_of_day_h: 10.5, traffic_density: 0.4, cruise_speed_kmh: 40, seed: 10042}
  - {name: rain_3, role: localization, route: loop_forward, season: rain, time_of_day_h: 14.5, traffic_density: 0.8, cruise_speed_kmh: 45, seed: 10043}
  - {name: night_4, role: localization, route: loop_backward, season: night, time_of_day_h: 22.5, traffic_density: 0.5, cruise_speed_kmh: 50, seed: 10044}
  - {name: summer_5, role: localization, route: loop_forward, season: summer, time_of_day_h: 16.5, traffic_density: 1.0, cruise_speed_kmh: 35, seed: 10045}
