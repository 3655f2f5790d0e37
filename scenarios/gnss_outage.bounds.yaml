# The figures scenarios/gnss_outage.yaml meets today (`semroad run scenarios/gnss_outage.yaml
# --out DIR --expect scenarios/gnss_outage.bounds.yaml`), measured at the commit that added
# them; the room above each is for a change that moves it a little (the run is deterministic).
# Through the 60 s without GNSS the map alone holds the pose.
localization.loc_outage.first_tight_lock_s: {max: 5}        # 2.0 s
localization.loc_outage.rmse_after_lock_m: {max: 0.10}      # 0.073 m
localization.loc_outage.max_after_lock_m: {max: 0.6}        # 0.422 m
localization.loc_outage.share.tight_tracking: {min: 0.88}   # 93.5 %
localization.loc_outage.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}                        # the semantic map localizes it
table_ii.7.drives.0.false_locks: {max: 0}                   # the unsparsified point map
