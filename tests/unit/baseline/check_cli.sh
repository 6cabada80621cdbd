#!/bin/sh
# The real hls_baseline binary: exit status, the field named on bad input, summary.json keys.
# usage: check_cli.sh HLS_BASELINE SCENARIO_DIR PYTHON3
set -u
bin=$1
dir=$2
py=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

# expect CODE PATTERN -- ARGS...: exit status CODE and stderr matching PATTERN (grep -E).
expect() {
  code=$1 pattern=$2
  shift 3
  "$bin" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "FAIL: hls_baseline $*: exit $rc, expected $code; stderr: $(cat "$tmp/stderr")"
    fail=1
  elif [ -n "$pattern" ] && ! grep -Eq "$pattern" "$tmp/stderr"; then
    echo "FAIL: hls_baseline $*: stderr does not match '$pattern': $(cat "$tmp/stderr")"
    fail=1
  fi
}

# A short faulty mission: vehicle 1 loses its stern plane at 20 s, oracle FDI 5 s later.
sed -e 's/duration: 1000.0/duration: 60.0/' -e 's/mode: estimator/mode: oracle\n  delay: 5/' \
  "$dir/ch3_leader_follower.yaml" >"$tmp/short.yaml"
printf 'faults:\n  - {t: 20, vehicle: 1, actuator: 2, type: outage}\n' >>"$tmp/short.yaml"
expect 0 "" -- --scenario "$tmp/short.yaml" --out "$tmp/out"
if ! "$py" - "$tmp/out/summary.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
need = ["scenario", "mode", "J", "J_per_vehicle", "final_consensus_error", "reconfigurations", "duration", "wall_seconds"]
missing = [k for k in need if k not in d]
if missing: sys.exit("missing keys %s" % missing)
if d["mode"] != "centralized_lqr": sys.exit("mode %r" % d["mode"])
if sorted(d["J_per_vehicle"]) != ["1", "2", "3", "4", "5", "6"]: sys.exit("J_per_vehicle keys %s" % sorted(d["J_per_vehicle"]))
if not (math.isfinite(d["J"]) and abs(d["J"] - sum(d["J_per_vehicle"].values())) <= 1e-9 * d["J"]): sys.exit("J %r" % d["J"])
r = d["reconfigurations"]
if len(r) != 1 or r[0]["vehicle"] != 1 or abs(r[0]["t_reported"] - 25.0) > 1e-9 or r[0]["status"] != "certified":
    sys.exit("reconfigurations %s" % r)
PY
then
  echo "FAIL: summary.json: $(cat "$tmp/out/summary.json")"
  fail=1
fi

sed 's/control_period: 0.05/control_period: -1/' "$dir/ch3_leader_follower.yaml" >"$tmp/bad.yaml"
expect 2 "timing.control_period" -- --scenario "$tmp/bad.yaml" --out "$tmp/bad"
expect 2 "no_such_scenario.yaml" -- --scenario "$dir/no_such_scenario.yaml" --out "$tmp/missing"
expect 2 "required" -- --scenario "$dir/ch3_leader_follower.yaml"
expect 2 "not expected" -- --scenario "$dir/ch3_leader_follower.yaml" --out "$tmp/x" --bogus
expect 0 "" -- --help
[ -e "$tmp/bad" ] && { echo "FAIL: an output folder was created for an invalid scenario"; fail=1; }
exit $fail
