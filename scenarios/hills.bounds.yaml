# The figures scenarios/hills.yaml meets today (`semroad run scenarios/hills.yaml --out DIR
# --expect scenarios/hills.bounds.yaml`), measured at the commit that added them; the room above
# each is for a change that moves it a little (the run is deterministic). loc_reverse drives the
# loop against the map's way: off the map, judged only by its false locks.
map.kb_per_km: {max: 11}                                    # 9.3
map.landmark_median_m: {max: 0.06}                          # 0.042 m
map.lane_rms_m: {max: 0.09}                                 # 0.068 m
map.lanes_within_20cm: {min: 0.99}                          # 99.7 %
localization.loc_hills.first_tight_lock_s: {max: 12}        # 7.6 s
localization.loc_hills.rmse_after_lock_m: {max: 0.09}       # 0.063 m
localization.loc_hills.max_after_lock_m: {max: 0.6}         # 0.389 m
localization.loc_hills.share.tight_tracking: {min: 0.68}    # 73.4 %
localization.loc_hills.false_locks: {max: 0}
localization.loc_reverse.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}                        # the semantic map localizes loc_hills
table_ii.7.drives.0.false_locks: {max: 0}                   # the unsparsified point map
table_v.0.rmse_m: {max: 0.01}                               # semantic mapping: 0.0040 m
