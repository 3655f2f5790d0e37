# The short scenario CI runs with its bounds (ci_short.bounds.yaml): town_loop's world, half a
# kilometre of the loop mapped in summer, and 40 s of it driven again in the afternoon traffic.
version: 1
name: ci_short
world: {from: town_loop.yaml}
rig: {from: town_loop.yaml}
routes:
  - {name: loop_map, road: loop, direction: forward, lane: 1, start_s_m: 20, length_m: 500}
  - {name: loop_again, road: loop, direction: forward, lane: 1, start_s_m: 60, length_m: 400}
drives:
  - {name: map_short, role: mapping, route: loop_map, season: summer, time_of_day_h: 12.0, traffic_density: 0.2, cruise_speed_kmh: 40, seed: 11}
  - {name: loc_short, role: localization, route: loop_again, season: summer, time_of_day_h: 15.5, traffic_density: 0.5, cruise_speed_kmh: 40, seed: 23}
