localization.loc_short.rmse_after_lock_m: {min: abc}
