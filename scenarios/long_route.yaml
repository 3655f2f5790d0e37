# The scaling figures (time and peak memory of mapping and localization per km, map size per km
# for both kinds of map): a loop of about 10.5 km with two cross streets, mapped once in summer
# and driven again in the afternoon. Not run in CI: about 16 minutes of driving a drive.
version: 1
name: long_route
world:
  seed: 19
  origin: {latitude_deg: 30.274, longitude_deg: 120.155, altitude_m: 10.0}
  loop: {width_m: 3200, height_m: 2100, corner_radius_m: 60, clothoid_m: 40, jitter_m: 25}
  cross_streets: 2
  cross_street_overhang_m: 80
  lanes: {per_direction: 2, cross_per_direction: 1, width_m: 3.5}
  design_speed_kmh: 50
  elevation: {max_grade: 0.03, hills: 6, vertical_curve_m: 60, max_crossfall: 0.02}
  poles:
    lamp_spacing_m: [25, 40]
    lamp_height_m: [8, 12]
    lamp_arrangement: staggered
    sign_spacing_m: 110
  background_density: 0.5
rig: {from: town_loop.yaml}
routes:
  - {name: loop_once, road: loop, direction: forward, lane: 1, start_s_m: 20, laps: 1.0}
  - {name: loop_again, road: loop, direction: forward, lane: 1, start_s_m: 120, laps: 0.98}
drives:
  - {name: map_summer, role: mapping, route: loop_once, season: summer, time_of_day_h: 12.0, traffic_density: 0.2, cruise_speed_kmh: 40, seed: 11}
  - {name: loc_summer, role: localization, route: loop_again, season: summer, time_of_day_h: 15.5, traffic_density: 0.5, cruise_speed_kmh: 45, seed: 23}
