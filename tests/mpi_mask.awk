# results.json without its timing fields (issue 6 tests and bench): prints the file unchanged except that,
# inside the top-level "timings" object, the lines of wall_seconds, cpu_seconds, threads, ranks,
# finish_seconds and the rank_busy_seconds / rank_cpu_seconds arrays are left out (rhs_evals stays:
# it is deterministic). Two runs are then compared byte for byte with cmp.
/^ "timings": \{/ { t = 1 }
t && /^ \},?$/ { t = 0 }
t && /"rank_(busy|cpu)_seconds": \[$/ { skip = 1; next }
skip { if ($0 ~ /^  \],?$/) skip = 0; next }
t && /"(wall_seconds|cpu_seconds|threads|ranks|finish_seconds|rank_busy_seconds|rank_cpu_seconds)":/ { next }
{ print }
