# The figures scenarios/faults.yaml meets today (`semroad run scenarios/faults.yaml --out DIR
# --expect scenarios/faults.bounds.yaml`), measured at the commit that added them; the room
# above each is for a change that moves it a little (the run is deterministic). A 50 m GPS jump
# for 5 s and a 2 s camera dropout while tracking: neither may cost the lock.
localization.loc_gps_jump.rmse_after_lock_m: {max: 0.07}            # 0.045 m
localization.loc_gps_jump.max_after_lock_m: {max: 0.35}             # 0.230 m
localization.loc_gps_jump.share.tight_tracking: {min: 0.9}          # 94.7 %
localization.loc_gps_jump.false_locks: {max: 0}
localization.loc_camera_dropout.rmse_after_lock_m: {max: 0.2}       # 0.154 m
localization.loc_camera_dropout.max_after_lock_m: {max: 1.5}        # 1.105 m (the dropout)
localization.loc_camera_dropout.share.tight_tracking: {min: 0.85}   # 89.4 %
localization.loc_camera_dropout.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}                                # the semantic map localizes both
table_ii.0.drives.1.failed: {max: 0}
table_ii.7.drives.0.false_locks: {max: 0}                           # the unsparsified point map
table_ii.7.drives.1.false_locks: {max: 0}
