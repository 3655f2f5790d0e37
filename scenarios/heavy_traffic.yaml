# Occlusion: town_loop's world and summer mapping drive, localized in traffic of density 1.0
# (cars ahead and beside hide lanes, ground signs and the roadside). Parked cars are the world's
# (background density 0.5): a denser roadside would be another world, not this map's.
version: 1
name: heavy_traffic
world: {from: town_loop.yaml}
rig: {from: town_loop.yaml}
routes: {from: town_loop.yaml}
drives:
  - {name: map_summer, role: mapping, route: loop_outer, season: summer, time_of_day_h: 12.0, traffic_density: 0.2, cruise_speed_kmh: 40, seed: 11}
  - {name: loc_traffic, role: localization, route: loop_outer, season: summer, time_of_day_h: 16.0, traffic_density: 1.0, cruise_speed_kmh: 35, seed: 61}
  - {name: loc_traffic_turns, role: localization, route: loop_cross_loop, season: summer, time_of_day_h: 17.5, traffic_density: 1.0, cruise_speed_kmh: 30, seed: 62}
