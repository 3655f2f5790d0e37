# The figures scenarios/south_three_lanes.yaml meets today (`semroad run
# scenarios/south_three_lanes.yaml --out DIR --expect scenarios/south_three_lanes.bounds.yaml`),
# measured at the commit that added them; the room above each is for a change that moves it a
# little (the run is deterministic). A world for the mapping: loc_south drives the loop the other
# way in its inner lane, off the map by the on-map rule, and is judged by its false locks only.
map.kb_per_km: {max: 10}                                    # 8.5
map.landmark_median_m: {max: 0.06}                          # 0.041 m
map.lane_rms_m: {max: 0.06}                                 # 0.045 m
map.lanes_within_20cm: {min: 0.99}                          # 99.5 %
localization.loc_south.false_locks: {max: 0}
table_ii.7.drives.0.false_locks: {max: 0}                   # the unsparsified point map
table_v.0.rmse_m: {max: 0.015}                              # semantic mapping: 0.0118 m
table_v.2.rmse_m: {max: 0.015}                              # conventional mapping: 0.0111 m
