# A localization drive of the town_loop world (same world, same mapping drive as
# town_loop.yaml) through 60 s without GNSS: an urban canyon over the loop's north side that
# only the consumer receiver meets (the mapping drive kept its RTK there).
version: 1
name: gnss_outage
world: {from: town_loop.yaml}
rig:
  camera: {resolution_scale: 0.5, rate_hz: 10}   # 640x400 keeps CI fast
  camera_mount: {forward_m: 1.8, height_m: 1.5, pitch_down_deg: 5}
  imu_position_m: [0, 0, 0.5]
  antenna_position_m: [0, 0, 1.7]
  gnss:
    outages:
      - {center_m: [13, 138], radius_m: 240, kind: urban_canyon, receivers: consumer}
routes: {from: town_loop.yaml}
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
