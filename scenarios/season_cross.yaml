# Cross-season relocalization (the paper's Table II, cross-validation): town_loop's world and its
# summer mapping drive, then second visits in winter, at dusk, at night and in rain, each on
# another lane, start and speed than the mapping drive (the seasons' visits).
version: 1
name: season_cross
world: {from: town_loop.yaml}
rig: {from: town_loop.yaml}
routes: {from: seasons.yaml}
drives:
  - {name: map_summer, role: mapping, route: loop_outer, season: summer, time_of_day_h: 12.0, traffic_density: 0.2, cruise_speed_kmh: 40, seed: 11}
  - {name: winter_visit, role: localization, route: loop_second_visit, season: winter, time_of_day_h: 10.5, traffic_density: 0.4, cruise_speed_kmh: 35, seed: 111}
  - {name: dusk_visit, role: localization, route: loop_second_visit, season: autumn, time_of_day_h: 17.8, traffic_density: 0.4, cruise_speed_kmh: 50, seed: 112}
  - {name: night_visit, role: localization, route: loop_second_visit, season: night, time_of_day_h: 22.5, traffic_density: 0.4, cruise_speed_kmh: 38, seed: 113}
  - {name: rain_visit, role: localization, route: loop_second_visit, season: rain, time_of_day_h: 15.0, traffic_density: 0.4, cruise_speed_kmh: 45, seed: 114}
