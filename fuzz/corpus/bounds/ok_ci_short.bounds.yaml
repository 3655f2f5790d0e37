# The figures scenarios/ci_short.yaml meets today (`semroad run scenarios/ci_short.yaml --out DIR
# --point-maps all --expect scenarios/ci_short.bounds.yaml`), measured at the commit that added
# them; the room above each is for a change that moves it a little (the run is deterministic).
map.kb_per_km: {max: 12}                                   # 9.9
map.landmark_median_m: {max: 0.06}                         # 0.041 m
map.lane_rms_m: {max: 0.05}                                # 0.033 m
map.lanes_within_20cm: {min: 0.99}                         # 99.9 %
localization.loc_short.first_tight_lock_s: {max: 10}       # 6.4 s
localization.loc_short.rmse_after_lock_m: {max: 0.05}      # 0.014 m
localization.loc_short.max_after_lock_m: {max: 0.2}        # 0.073 m
localization.loc_short.share.tight_tracking: {min: 0.75}   # 85.7 %
localization.loc_short.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}                       # the semantic map localizes
