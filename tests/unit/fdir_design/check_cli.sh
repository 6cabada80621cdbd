#!/bin/sh
# The real fdir_design binary: exit status and JSON on stdout.
# usage: check_cli.sh FDIR_DESIGN SCENARIO_DIR PYTHON3
set -u
bin=$1
dir=$2
py=$3
lf=$dir/ch3_leader_follower.yaml
fail=0

# expect CODE KEYS -- ARGS...: exit status CODE; with KEYS, stdout is one JSON object having them.
expect() {
  code=$1 keys=$2
  shift 3
  out=$("$bin" "$@" 2>/tmp/fdir_design_cli.$$)
  rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "FAIL: fdir_design $*: exit $rc, expected $code; stderr: $(cat /tmp/fdir_design_cli.$$)"
    fail=1
  elif [ -n "$keys" ]; then
    if ! printf '%s' "$out" | "$py" -c '
import json, sys
d = json.load(sys.stdin)
missing = [k for k in sys.argv[1].split(",") if k not in d]
if missing: sys.exit("missing keys %s" % missing)' "$keys"; then
      echo "FAIL: fdir_design $*: stdout is not the expected JSON: $out"
      fail=1
    fi
  elif [ "$code" -ne 0 ] && [ -n "$out" ]; then
    echo "FAIL: fdir_design $*: error printed to stdout: $out"
    fail=1
  fi
  rm -f /tmp/fdir_design_cli.$$
}

all=P,K,feedforward,stuck_compensation,stuck_residual,certificate,mode,status,solve_ms
expect 0 "$all" -- "$lf" --json
expect 0 "$all" -- "$lf" --vehicle 1 --fault 'actuator=2,type=outage' --json
expect 0 "$all" -- "$lf" --vehicle 3 --fault 'actuator=2,type=stuck,value=1.0' --json
expect 0 "$all" -- "$lf" --vehicle 5 --fault 'actuator=1,type=loe,effectiveness=0.55,bound=0.055' \
                 --fault 'actuator=2,type=loe,effectiveness=0.33,bound=0.033' --mode thesis --json
expect 0 "$all" -- "$dir/ch3_leaderless.yaml" --json
expect 0 "" -- "$lf" --help
expect 2 "" -- "$lf" --vehicle 1 --fault 'actuator=3,type=outage' --json
expect 2 "" -- "$lf" --fault 'actuator=2,type=outage' --json
expect 2 "" -- "$dir/no_such_scenario.yaml" --json
expect 1 "" -- "$lf" --vehicle 1 --fault 'actuator=1,type=outage' --fault 'actuator=2,type=outage' --json
exit $fail
