# The figures scenarios/heavy_traffic.yaml meets today (`semroad run scenarios/heavy_traffic.yaml
# --out DIR --expect scenarios/heavy_traffic.bounds.yaml`), measured at the commit that added
# them; the room above each is for a change that moves it a little (the run is deterministic).
localization.loc_traffic.rmse_after_lock_m: {max: 0.15}        # 0.109 m
localization.loc_traffic.first_tight_lock_s: {max: 5}          # 2.0 s
localization.loc_traffic.share.tight_tracking: {min: 0.8}      # 88.4 %
localization.loc_traffic.false_locks: {max: 0}
localization.loc_traffic_turns.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}                           # the semantic map localizes
table_ii.7.drives.0.false_locks: {max: 0}                      # the unsparsified point map
