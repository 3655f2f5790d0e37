# The figures scenarios/long_route.yaml meets today (`semroad run scenarios/long_route.yaml --out
# DIR --point-maps all --keep-frames no --expect scenarios/long_route.bounds.yaml`: about an hour
# on 2 cores, not in CI), measured at the commit that added them; the room above each is for a
# change that moves it a little (the run is deterministic). The localization's RMSE carries its
# first minute, locked a dash period off along the road until the fixes' mean caught it.
map.kb_per_km: {max: 9}                                     # 7.0
map.landmark_median_m: {max: 0.05}                          # 0.039 m
map.lane_rms_m: {max: 0.04}                                 # 0.030 m
map.lanes_within_20cm: {min: 0.99}                          # 99.9 %
localization.loc_summer.first_tight_lock_s: {max: 12}       # 8.4 s
localization.loc_summer.rmse_after_lock_m: {max: 2.0}       # 1.651 m
localization.loc_summer.share.tight_tracking: {min: 0.93}   # 95.7 %
localization.loc_summer.false_locks: {max: 3}               # 3: the first minute
table_ii.0.drives.0.failed: {max: 0}                        # the semantic map localizes it
table_ii.2.drives.0.false_locks: {max: 0}                   # the unsparsified point map
table_v.0.rmse_m: {max: 0.01}                               # semantic mapping: 0.0073 m
table_v.2.rmse_m: {max: 0.01}                               # conventional mapping: 0.0062 m
