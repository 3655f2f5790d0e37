# A world nobody tuned on: every knob away from town_loop's and hills' (southern hemisphere, west
# of Greenwich, three lanes a side at 70 km/h design speed, lamps on both sides closer and lower,
# dense background, the loop mapped backward in its outer lane through 45 s of RTK float).
version: 1
name: south_three_lanes
world:
  seed: 21
  origin: {latitude_deg: -34.905, longitude_deg: -56.165, altitude_m: 35.0}
  loop: {width_m: 640, height_m: 380, corner_radius_m: 65, clothoid_m: 40, jitter_m: 30}
  cross_streets: 2
  cross_street_overhang_m: 50
  lanes: {per_direction: 3, cross_per_direction: 2, width_m: 3.3}
  design_speed_kmh: 70
  elevation: {max_grade: 0.06, hills: 6, vertical_curve_m: 40, max_crossfall: 0.03}
  poles:
    lamp_spacing_m: [20, 30]
    lamp_height_m: [7, 10]
    lamp_arrangement: both_sides
    sign_spacing_m: 90
  background_density: 0.8
rig:
  camera: {resolution_scale: 0.5, rate_hz: 10}
  camera_mount: {forward_m: 1.6, height_m: 1.4, pitch_down_deg: 4}
  imu_position_m: [0.2, 0, 0.4]
  antenna_position_m: [-0.3, 0, 1.6]
  gnss:
    base_station_m: [-900, 500, 10]
routes:
  - name: loop_back_outer
    road: loop
    direction: backward
    lane: 2
    start_s_m: 300
    laps: 1.0
  - name: loop_forward_inner
    road: loop
    direction: forward
    lane: 0
    start_s_m: 100
    laps: 1.0
drives:
  - name: map_south
    role: mapping
    route: loop_back_outer
    season: autumn
    time_of_day_h: 9.5
    traffic_density: 0.3
    cruise_speed_kmh: 45
    rtk_float:
      - {at_s: 60, duration_s: 30, sigma_m: 0.75}
      - {at_s: 130, duration_s: 15, sigma_m: 1.0}
    seed: 61
  - name: loc_south
    role: localization
    route: loop_forward_inner
    season: summer
    time_of_day_h: 16.0
    traffic_density: 0.5
    cruise_speed_kmh: 50
    seed: 62
