#!/usr/bin/env bash
# Command-line tests of the cpwalk tool: help, exit codes and messages for bad input, a run's
# outputs (log.csv columns, summary.json keys), the QP dump re-solved by cvxopt, bench --json,
# plot. Usage: test_cli.sh CPWALK_BINARY SOURCE_DIR WORK_DIR
set -u
cpwalk=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
expect_rc() {  # expected_rc description command...
  local want=$1 what=$2; shift 2
  "$@" > "$work/out.txt" 2> "$work/err.txt"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then ok; else bad "$what: exit $rc, expected $want"; cat "$work/err.txt"; fi
}
expect_err() {  # pattern description
  if grep -q -- "$1" "$work/err.txt"; then ok; else bad "$2: stderr lacks '$1'"; cat "$work/err.txt"; fi
}

expect_rc 0 "--help" "$cpwalk" --help
grep -q "run" "$work/out.txt" && grep -q "bench" "$work/out.txt" && ok || bad "--help lists subcommands"
expect_rc 0 "run --help" "$cpwalk" run --help
expect_rc 2 "no subcommand" "$cpwalk"
expect_rc 2 "unknown option" "$cpwalk" run "$src/scenarios/table1.yaml" --frobnicate

printf 'name: x\nduration: [1,\n' > "$work/malformed.yaml"
expect_rc 2 "malformed YAML" "$cpwalk" run "$work/malformed.yaml" --no-plot --out "$work/r"
expect_err "malformed.yaml" "malformed YAML names the file"
printf 'name: x\nduration: 2\ncontroller:\n  weights:\n    cp_trackin: 1.0\n' > "$work/unknown.yaml"
expect_rc 2 "unknown key" "$cpwalk" run "$work/unknown.yaml" --no-plot --out "$work/r"
expect_err "controller.weights.cp_trackin" "unknown key is named"
printf 'name: x\nduration: -1\n' > "$work/negative.yaml"
expect_rc 2 "negative duration" "$cpwalk" run "$work/negative.yaml" --no-plot --out "$work/r"
expect_err "duration" "negative duration names the field"
printf 'name: x\nduration: 2\ncommands:\n  - {t: 0, vx: .nan, vy: 0, wz: 0}\n' > "$work/nan.yaml"
expect_rc 2 "NaN command" "$cpwalk" run "$work/nan.yaml" --no-plot --out "$work/r"
expect_err "vx" "NaN command names the field"
printf 'name: x\nduration: 2\ncontroller:\n  step_duration: 0.5\n' > "$work/tsp.yaml"
expect_rc 2 "T_sp not a multiple of T" "$cpwalk" run "$work/tsp.yaml" --no-plot --out "$work/r"
expect_err "step_duration" "bad step duration is named"
expect_rc 2 "missing file" "$cpwalk" run "$work/does_not_exist.yaml" --no-plot
expect_rc 2 "unknown simulator" "$cpwalk" run "$src/tests/cli/short_push.yaml" --sim nosuch --no-plot --out "$work/r"
expect_err "sim" "unknown simulator is named"
expect_rc 0 "check" "$cpwalk" check "$src/scenarios/table1.yaml"

# A run: outputs, columns, summary, QP dumps re-solved by cvxopt, plots.
expect_rc 0 "run" "$cpwalk" run "$src/tests/cli/short_push.yaml" --out "$work/run" --dump-qp "$work/run/qp"
for f in log.csv summary.json cp_com_zmp.png footprints.png; do
  [ -s "$work/run/$f" ] && ok || bad "run wrote no $f"
done
/usr/bin/python3 - "$work/run" <<'PY' && ok || bad "log columns / summary keys"
import csv, json, math, sys
d = sys.argv[1]
need = ("t cmd_vx cmd_vy cmd_wz com_x com_y com_z com_vx com_vy cp_x cp_y zmp_ref_x zmp_ref_y "
        "zmp_x zmp_y yaw yaw_rate support lfoot_x lfoot_y lfoot_yaw rfoot_x rfoot_y rfoot_yaw "
        "next_x next_y next_yaw cycle_us qp_status fallen").split()
rows = list(csv.DictReader(open(f"{d}/log.csv")))
missing = [c for c in need if c not in rows[0]]
assert not missing, f"missing columns {missing}"
# a row per controller cycle: 75 of 40 ms, and the re-plans inside a cycle after the push
assert 75 <= len(rows) <= 90, len(rows)
ts = [float(r["t"]) for r in rows]
assert all(b > a for a, b in zip(ts, ts[1:])), "time not increasing"
assert all(math.isfinite(float(v)) for r in rows for v in r.values()), "non-finite value"
s = json.load(open(f"{d}/summary.json"))
for k in ("scenario", "sim", "duration_s", "fallen", "steps", "sole_polygon", "cycle_us"):
    assert k in s, f"summary lacks {k}"
for k in ("median", "p99", "max"):
    assert s["cycle_us"][k] > 0
assert s["fallen"] is False and s["steps"] >= 2 and len(s["sole_polygon"]) >= 3
PY
for kind in orientation translation; do
  /usr/bin/python3 "$src/tests/oracle/check_cvxopt.py" "$work/run/qp/$kind.qp" > "$work/cvx.txt" 2>&1 \
    && ok || { bad "cvxopt disagrees on the controller's $kind QPs"; cat "$work/cvx.txt"; }
done
expect_rc 0 "plot" "$cpwalk" plot "$work/run" --format svg
[ -s "$work/run/footprints.svg" ] && ok || bad "plot --format svg"
expect_rc 2 "plot of a missing dir" "$cpwalk" plot "$work/nothing_here"

# The full robot (MuJoCo): a short run with a rendered video and contact sheet.
printf 'name: mj\nduration: 1.0\n' > "$work/mj.yaml"
expect_rc 0 "run --sim mujoco --video" "$cpwalk" run "$work/mj.yaml" --sim mujoco --no-plot \
  --out "$work/mj" --video "$work/mj/video.mp4"
[ -s "$work/mj/video.mp4" ] && [ -s "$work/mj/video.png" ] && ok || bad "mujoco video or contact sheet"
grep -q '"sim": "mujoco"' "$work/mj/summary.json" && grep -q real_time_factor "$work/mj/summary.json" \
  && ok || bad "mujoco summary"
head -1 "$work/mj/log.csv" | grep -q pelvis_z && ok || bad "mujoco log has pelvis_z"
expect_rc 2 "--video without --sim mujoco" "$cpwalk" run "$work/mj.yaml" --no-plot --out "$work/r" --video "$work/x.mp4"
expect_rc 2 "missing model" "$cpwalk" run "$work/mj.yaml" --sim mujoco --no-plot --out "$work/r" --model "$work/none.xml"
expect_err "none.xml" "missing model is named"
printf '<mujoco><worldbody><body name="a">' > "$work/broken.xml"
expect_rc 2 "malformed model" "$cpwalk" run "$work/mj.yaml" --sim mujoco --no-plot --out "$work/r" --model "$work/broken.xml"
expect_err "broken.xml" "malformed model is named"

# sweep: a tiny grid on the ideal robot writes cells.csv (documented columns, one row per cell),
# summary.json (mean_ratio, min_ratio per simulator), a polar plot per phase and a replay
# scenario per cell; a second run resumes (nothing left to do); bad settings exit 2 naming the key.
expect_rc 0 "sweep" "$cpwalk" sweep --directions 2 --phases 1 --out "$work/sw" "$src/scenarios/sweep/default.yaml"
/usr/bin/python3 -c "
import csv, json, math, os
rows = list(csv.DictReader(open('$work/sw/cells.csv')))
need = 'sim direction_deg phase vx vy wz duration_s push_time push_duration survived_impulse bound_impulse ratio'.split()
assert all(c in rows[0] for c in need), rows[0].keys()
assert len(rows) == 2, len(rows)
assert sorted(float(r['direction_deg']) for r in rows) == [0.0, 180.0]
for r in rows:
    assert r['sim'] == 'lipm' and r['status'] == 'ok', r
    # the step timing adaptation (the default) beats the fixed-timing bound, never the free one
    assert 0 < float(r['survived_impulse']) <= float(r['free_bound_impulse']) + 0.25, r
    assert math.isfinite(float(r['ratio'])), r
    assert float(r['push_time']) + float(r['push_duration']) < float(r['duration_s'])
s = json.load(open('$work/sw/summary.json'))
assert 0 < s['lipm']['min_ratio'] <= s['lipm']['mean_ratio'], s
assert 0 < s['lipm']['free_min_ratio'] <= s['lipm']['free_mean_ratio'] <= 1.0, s
assert os.path.isfile('$work/sw/sweep_phase0.png')
" && ok || bad "sweep outputs"
replay=$(ls "$work/sw/replay/"lipm_stepping_d000_p0.yaml 2>/dev/null)
expect_rc 0 "sweep replay survives" "$cpwalk" run "$replay" --no-plot -q --out "$work/sw_replay"
grep -q '"fallen": false' "$work/sw_replay/summary.json" && ok || bad "replayed cell does not fall"
expect_rc 0 "sweep resume" "$cpwalk" sweep --directions 2 --phases 1 --out "$work/sw" --no-plot
grep -q "2 done before" "$work/out.txt" && [ "$(wc -l < "$work/sw/cells.csv")" -eq 3 ] && ok || bad "sweep resumes"
printf 'phasez: 2\n' > "$work/sw_bad.yaml"
expect_rc 2 "sweep unknown key" "$cpwalk" sweep --out "$work/sw_bad" "$work/sw_bad.yaml"
expect_err "phasez" "sweep unknown key is named"
printf 'max_impulse: -1\n' > "$work/sw_bad.yaml"
expect_rc 2 "sweep bad value" "$cpwalk" sweep --out "$work/sw_bad" "$work/sw_bad.yaml"
expect_err "sweep.max_impulse = -1" "sweep bad value is named"
expect_rc 2 "sweep without --out" "$cpwalk" sweep
# Ctrl-C: the completed cells stay in cells.csv (whole lines), summary.json is written, exit 130.
"$cpwalk" sweep --out "$work/sw_int" --no-plot > "$work/int.txt" 2>&1 &
int_pid=$!
for _ in $(seq 300); do  # until the first cell is in (at most 30 s), then Ctrl-C
  [ "$(wc -l < "$work/sw_int/cells.csv" 2>/dev/null || echo 0)" -ge 2 ] && break
  sleep 0.1
done
kill -INT "$int_pid"
wait "$int_pid"
int_rc=$?
[ "$int_rc" -eq 130 ] && grep -q interrupted "$work/int.txt" && [ -f "$work/sw_int/summary.json" ] \
  && /usr/bin/python3 -c "
import csv
rows = list(csv.DictReader(open('$work/sw_int/cells.csv')))
assert 0 < len(rows) < 48 and all(r['wall_s'] not in (None, '') for r in rows), len(rows)
" && ok || { bad "sweep interrupted (exit $int_rc)"; cat "$work/int.txt"; }

# bench --json prints the documented keys.
expect_rc 0 "bench --json" "$cpwalk" bench --json
/usr/bin/python3 -c "
import json,sys; b=json.load(open('$work/out.txt'))
for k in ('cycle_us','reference_cycle_us'):
    assert all(b[k][q] > 0 for q in ('median','p99','max')), k
assert b['ratio'] > 0 and b['fallen'] is False
" && ok || bad "bench --json keys"

# bench --worst: the stress loop's tail percentiles, properties only (timings are not asserted).
expect_rc 0 "bench --worst --json" "$cpwalk" bench --worst --cycles 3000 --qp-max-iterations 200 --json
/usr/bin/python3 -c "
import json; b=json.load(open('$work/out.txt'))
assert b['cycles'] == 3000 and b['qp_max_iterations'] == 200, b
for k in ('all', 'after_push'):
    s = b[k]
    assert s['cycles'] > 0 and 0 < s['median'] <= s['p99'] <= s['p99_9'] <= s['max'], (k, s)
assert b['invalid_input_cycles'] >= 2 and b['translation_iterations_max'] <= 200, b
assert isinstance(b['max_within_budget'], bool)
" && ok || bad "bench --worst keys"
expect_rc 0 "bench --worst --repeat 2 --json" "$cpwalk" bench --worst --cycles 1500 --repeat 2 --json
/usr/bin/python3 -c "
import json; b=json.load(open('$work/out.txt'))
assert b['cycles'] == 1500 and b['repeats'] == 2, b
s = b['all']
assert s['cycles'] > 0 and 0 < s['median'] <= s['p99'] <= s['p99_9'] <= s['max'], s
" && ok || bad "bench --worst --repeat keys"
expect_rc 2 "bench --worst --horizons" "$cpwalk" bench --worst --horizons

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
