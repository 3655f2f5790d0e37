# A localization drive of the town_loop world (same world, same mapping drive as
# town_loop.yaml) through 60 s without GNSS: an urban canyon over the loop's north side that
# only the consumer receiver meets (the mapping drive kept its RTK there).
version: 1
name: gnss_outage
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
  gnss:
    outages:
      - {center_m: [13, 138], radius_m: 240, kind: urban_canyon, receivers: consumer}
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
drives:
  - name: map_summer
    role: mapping
    route: loop_outer
    season: summer
    time_of_day_h: 12.0
    traffic_density: 0.2
    cruise_speed_kmh: 40
    seed: 11
  - name: loc_outage
    role: localization
    route: loop_outer
    season: summer
    time_of_day_h: 15.5
    traffic_density: 0.4
    cruise_speed_kmh: 45
    seed: 61
