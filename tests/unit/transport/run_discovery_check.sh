#!/usr/bin/env bash
# run_discovery_check.sh TOOL DOMAIN N_FAST N_CYCLONE [TIMEOUT_S]
#
# Launches N_FAST Fast DDS and N_CYCLONE Cyclone DDS transport_discovery_check
# processes in one domain, waits for all, prints each report and a summary.
# Exit status 0 when every process heard every other one.
set -u
tool=$1 domain=$2 n_fast=$3 n_cyclone=$4 timeout=${5:-60}
count=$((n_fast + n_cyclone))
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

start=$(date +%s.%N)
pids=()
for ((id = 0; id < count; ++id)); do
  backend=cyclone
  ((id < n_fast)) && backend=fast
  "$tool" --backend "$backend" --id "$id" --count "$count" --domain "$domain" \
    --timeout "$timeout" >"$out/$id.log" 2>&1 &
  pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do
  wait "$pid" || failed=$((failed + 1))
done
end=$(date +%s.%N)

cat "$out"/*.log
slowest=$(grep -ho 'discovered_after=[0-9.-]*' "$out"/*.log | cut -d= -f2 | sort -g | tail -1)
printf 'discovery check: %d fast + %d cyclone, %d failed, slowest full discovery %ss, total %.1fs\n' \
  "$n_fast" "$n_cyclone" "$failed" "${slowest:-?}" "$(awk "BEGIN { print $end - $start }")"
exit $((failed > 0))
