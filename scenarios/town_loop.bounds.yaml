# The figures scenarios/town_loop.yaml meets today (`semroad run scenarios/town_loop.yaml --out DIR
# --expect scenarios/town_loop.bounds.yaml`, the main job), measured at the commit that added
# them; the room above each is for a change that moves it a little (the run is deterministic).
map.kb_per_km: {max: 11}                                    # 8.9
map.landmark_median_m: {max: 0.06}                          # 0.048 m
map.lane_rms_m: {max: 0.05}                                 # 0.035 m
map.lanes_within_20cm: {min: 0.99}                          # 99.9 %
localization.loc_summer.first_tight_lock_s: {max: 5}        # 1.6 s
localization.loc_summer.rmse_after_lock_m: {max: 0.07}      # 0.049 m
localization.loc_summer.max_after_lock_m: {max: 0.35}       # 0.226 m
localization.loc_summer.share.tight_tracking: {min: 0.85}   # 91.4 %
localization.loc_summer.false_locks: {max: 0}
localization.loc_turns.false_locks: {max: 0}
localization.loc_cross.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}                        # the semantic map localizes loc_summer
table_ii.0.drives.1.rmse_m: {max: 0.5}                      # loc_turns on the map: 0.368 m
table_ii.7.drives.0.false_locks: {max: 0}                   # the unsparsified point map
table_v.2.rmse_m: {max: 0.02}                               # conventional mapping: 0.0129 m
table_ii.8.drives.1.false_locks: {max: 0}                   # the 512-bit point map on loc_turns (66 % tracked)
