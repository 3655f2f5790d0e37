# Faults for the localizer on the town_loop world (same world, same mapping drive as
# town_loop.yaml): a 50 m GPS jump for 5 s and a 2 s camera dropout while tracking. The third
# fault, a restart, is `semroad localize --restart-at S` on any drive.
version: 1
name: faults
world: {from: town_loop.yaml}
rig: {from: town_loop.yaml}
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
  - name: loc_gps_jump
    role: localization
    route: loop_outer
    season: summer
    time_of_day_h: 15.5
    traffic_density: 0.4
    cruise_speed_kmh: 45
    gps_jumps:
      - {at_s: 60, duration_s: 5, offset_m: 50, direction_deg: 30}
    seed: 51
  - name: loc_camera_dropout
    role: localization
    route: loop_outer
    season: summer
    time_of_day_h: 16.0
    traffic_density: 0.4
    cruise_speed_kmh: 45
    camera_dropouts:
      - {at_s: 70, duration_s: 2}
    seed: 52
