#!/usr/bin/env bash
# Recomputes the localization RMSE that `semroad run` put in DIR/results.json from the files a
# user would check it with: each drive's estimated trajectory (DIR/localization/<drive>/
# trajectory.tum) against the dataset's ground truth (DIR/datasets/<drive>/groundtruth.tum),
# matched by timestamp, without alignment (the map is georeferenced). Code of its own (awk),
# sharing nothing with core/eval. Usage: check_run_results.sh DIR
set -euo pipefail
dir=${1:?usage: check_run_results.sh RUN_DIR}
results="$dir/results.json"
[ -f "$results" ] || { echo "check_run_results: no $results" >&2; exit 1; }

# RMSE of the estimated positions (file 2) against the true ones (file 1) at the same times (to
# the millisecond), over the estimates at or after `from_ms` (0: all).
rmse() {
  awk -v from_ms="$3" '
    function ms(t) { return sprintf("%.0f", t * 1000) }
    /^#/ { next }
    FNR == NR { x[ms($1)] = $2; y[ms($1)] = $3; z[ms($1)] = $4; next }
    {
      k = ms($1)
      if (k + 0 < from_ms + 0) next
      if (!(k in x)) { print "no ground truth at " $1 > "/dev/stderr"; exit 1 }
      s += ($2 - x[k]) ^ 2 + ($3 - y[k]) ^ 2 + ($4 - z[k]) ^ 2; n++
    }
    END { if (n == 0) print "none"; else printf "%.9f\n", sqrt(s / n) }' "$1" "$2"
}

# Agreement to a micrometre: the TUM files round positions to the nanometre.
same() {
  awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-6) }'
}

failed=0
checked=0
for drive in $(jq -r '.localization | keys[]' "$results"); do
  estimate="$dir/localization/$drive/trajectory.tum"
  truth="$dir/datasets/$drive/groundtruth.tum"
  states="$dir/localization/$drive/states.csv"
  all=$(rmse "$truth" "$estimate" 0)
  reported_all=$(jq -r ".localization.\"$drive\".rmse_all_m" "$results")
  # After the first tight lock: from the first frame states.csv has in tight tracking.
  first_tight_ns=$(awk -F, 'NR > 1 && $3 == "tight_tracking" { print $2; exit }' "$states")
  reported_lock=$(jq -r ".localization.\"$drive\".rmse_after_lock_m" "$results")
  if [ -n "$first_tight_ns" ]; then
    lock=$(rmse "$truth" "$estimate" "$(awk -v t="$first_tight_ns" 'BEGIN { printf "%.0f", t / 1e6 }')")
  else
    lock=null
  fi
  for pair in "all $all $reported_all" "after_lock $lock $reported_lock"; do
    set -- $pair
    checked=$((checked + 1))
    if [ "$2" = null ] || [ "$2" = none ]; then
      [ "$3" = null ] && continue
    elif [ "$3" != null ] && same "$2" "$3"; then
      echo "$drive rmse_$1: $2 m recomputed, $3 m reported"
      continue
    fi
    echo "check_run_results: $drive rmse_$1: $2 m recomputed from $estimate, results.json says $3" >&2
    failed=$((failed + 1))
  done
done
[ "$checked" -gt 0 ] || { echo "check_run_results: no drives in $results" >&2; exit 1; }
[ "$failed" -eq 0 ] || exit 1
echo "check_run_results: $checked RMSE figures of $results agree with the TUM files"
