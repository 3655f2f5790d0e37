# The town_loop world driven once under every appearance preset, for perception evaluation
# across seasons, light and weather (`semroad eval-perception`), and driven again on another
# lane, start and speed for cross-season localization on town_loop's map. Same world as
# town_loop.yaml.
version: 1
name: seasons
world: {from: town_loop.yaml}
rig: {from: town_loop.yaml}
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
  # A second visit as a real one would be: another lane, another start, another speed.
  - name: loop_second_visit
    road: loop
    direction: forward
    lane: 0
    start_s_m: 260
    laps: 0.55
    lane_changes:
      - {at_m: 380, to_lane: 1, length_m: 60}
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
  # These drive the mapping drive's own route and speed (town_loop's map_summer): every frame
  # lies near a mapping pose. Perception tests pick frames of them by time.
  - {name: summer_noon, role: localization, route: loop_outer, season: summer, time_of_day_h: 12.5, traffic_density: 0.4, cruise_speed_kmh: 40, seed: 101}
  - {name: autumn_dusk, role: localization, route: loop_outer, season: autumn, time_of_day_h: 17.6, traffic_density: 0.4, cruise_speed_kmh: 40, seed: 102}
  - {name: winter_day, role: localization, route: loop_outer, season: winter, time_of_day_h: 11.0, traffic_density: 0.4, cruise_speed_kmh: 40, seed: 103}
  - {name: rain_day, role: localization, route: loop_outer, season: rain, time_of_day_h: 14.0, traffic_density: 0.4, cruise_speed_kmh: 40, seed: 104}
  - {name: night, role: localization, route: loop_outer, season: night, time_of_day_h: 23.0, traffic_density: 0.4, cruise_speed_kmh: 40, seed: 105}
  # Second visits, as real ones would be: another lane, start and speed (cross-season
  # localization on the summer map).
  - {name: winter_visit, role: localization, route: loop_second_visit, season: winter, time_of_day_h: 10.5, traffic_density: 0.4, cruise_speed_kmh: 35, seed: 111}
  - {name: dusk_visit, role: localization, route: loop_second_visit, season: autumn, time_of_day_h: 17.8, traffic_density: 0.4, cruise_speed_kmh: 50, seed: 112}
  - {name: night_visit, role: localization, route: loop_second_visit, season: night, time_of_day_h: 22.5, traffic_density: 0.4, cruise_speed_kmh: 38, seed: 113}
  - {name: rain_visit, role: localization, route: loop_second_visit, season: rain, time_of_day_h: 15.0, traffic_density: 0.4, cruise_speed_kmh: 45, seed: 114}
