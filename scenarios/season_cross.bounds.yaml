# The figures scenarios/season_cross.yaml meets today (`semroad run scenarios/season_cross.yaml
# --out DIR --expect scenarios/season_cross.bounds.yaml`), measured at the commit that added
# them; the room above each is for a change that moves it a little (the run is deterministic).
# The issue's bar is 0.25 m in every season, where the conventional maps fail.
localization.winter_visit.rmse_after_lock_m: {max: 0.15}     # 0.087 m
localization.dusk_visit.rmse_after_lock_m: {max: 0.15}       # 0.077 m
localization.night_visit.rmse_after_lock_m: {max: 0.10}      # 0.034 m
localization.rain_visit.rmse_after_lock_m: {max: 0.10}       # 0.054 m
localization.winter_visit.first_tight_lock_s: {max: 20}      # 13.8 s
localization.dusk_visit.first_tight_lock_s: {max: 20}        # 12.4 s
localization.night_visit.first_tight_lock_s: {max: 20}       # 12.4 s
localization.rain_visit.first_tight_lock_s: {max: 20}        # 13.5 s
localization.winter_visit.false_locks: {max: 0}
localization.dusk_visit.false_locks: {max: 0}
localization.night_visit.false_locks: {max: 0}
localization.rain_visit.false_locks: {max: 0}
table_ii.0.drives.0.failed: {max: 0}
table_ii.0.drives.1.failed: {max: 0}
table_ii.0.drives.2.failed: {max: 0}
table_ii.0.drives.3.failed: {max: 0}
table_ii.7.drives.0.false_locks: {max: 0}                    # the unsparsified point map
table_ii.8.drives.0.false_locks: {max: 0}                    # the 512-bit point map: never locks in winter
