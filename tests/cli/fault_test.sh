#!/usr/bin/env bash
# Fault tests (docs/PROTOCOL.md, Membership and Faults and restarts), each during an IPAST
# mission over Fast DDS:
#   fault_test.sh IPAS SRC CASE      CASE: sensor_kill | sensor_kill_liveliness | sensor_stop |
#                                          field_death | actor_death |
#                                          actor_restart | actor_kill_anywhere | faults_demo |
#                                          sensor_restart | sensor_kill_anywhere |
#                                          consensus_restart |
#                                          launcher_kill | full_disk | teardown_abort
# Every case checks that the mission completes (or ends with a clear reason), that the record
# lists the fault and every membership change, that no process of ours outlives its bound, and
# that /dev/shm keeps nothing of the mission that no live process uses (tests/cli/shm_check.py:
# the files the mission's processes had open or mapped are watched while they run).
set -u
ipas="$1"; src="$2"; case_name="$3"
domain="${IPAS_TEST_DOMAIN:-128}"
tmp="$(mktemp -d)"
SHM_WATCH_PATTERN="--scenario $tmp/" /usr/bin/python3 "$src/tests/cli/shm_check.py" watch "$tmp/shm_seen" &
watcher=$!
trap 'kill "$watcher" 2>/dev/null; pkill -KILL -f -- "--scenario $tmp/" 2>/dev/null; umount "$tmp/small" 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
base="$src/configs/ipast_illustrative.yaml"
scenario() {  # n_s, then the faults section's lines
  local n="$1"; shift
  sed -e "s/^  n_s: 2/  n_s: $n/" "$base" > "$tmp/s.yaml"
  printf '%s\n' "$@" >> "$tmp/s.yaml"
}
# Once the command $1 (it prints a count) reaches 100 + (pid mod 150), SIGKILLs the processes
# matching $2 from outside: a moment they did not choose. Leaves the last count in n; fails when
# the mission ($run) ended first.
kill_from_outside() {
  local count="$1" pattern="$2" want=$(( 100 + $$ % 150 ))
  n=0
  for _ in $(seq 3000); do
    n=$(eval "$count" 2>/dev/null || echo 0)
    if [ "$n" -ge "$want" ]; then pkill -KILL -f "$pattern" && return 0; break; fi
    kill -0 "$run" 2>/dev/null || break
    sleep 0.005
  done
  fail "the mission ended before the process matching '$pattern' could be killed"
}
no_leftovers() {
  sleep 0.5
  if pgrep -f -- "--scenario $tmp/" >/dev/null; then pgrep -af -- "--scenario $tmp/"; fail "a mission process outlived the mission"; fi
  kill "$watcher"; wait "$watcher" 2>/dev/null
  /usr/bin/python3 "$src/tests/cli/shm_check.py" check "$tmp/shm_seen" || fail "the mission left files in /dev/shm"
  [ -s "$tmp/shm_seen" ] || fail "no shared-memory file of the mission was seen (is the watch broken?)"
}

case "$case_name" in
  teardown_abort)
    # The field simulator, then sensor 1, dies by SIGABRT after its mission work and output are
    # done (the test hook IPAS_TEST_ABORT_AFTER_OUTPUT, as a Fast DDS assertion while leaving
    # would kill it under load). The mission is finished, so it is not a failure: exit 0, the
    # record written and equal to the in-process run but for the note naming the process, and
    # the launcher's warning says what happened.
    scenario 2
    "$ipas" run "$tmp/s.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process run"
    for victim in field_sim sensor_1; do
      IPAS_TEST_ABORT_AFTER_OUTPUT=$victim "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d_$victim" --no-plot --quiet > "$tmp/d_$victim.log" 2>&1; rc=$?
      [ "$rc" -eq 0 ] || { cat "$tmp/d_$victim.log"; fail "$victim aborted after its output: mission exit $rc"; }
      name="${victim/_/ }"; [ "$victim" = field_sim ] && name=field_sim
      grep -q "ipas: warning: a mission process failed while leaving, after its work was done and written" "$tmp/d_$victim.log" || { cat "$tmp/d_$victim.log"; fail "no warning for $victim"; }
      grep -q "^  $name: killed (signal 6) after writing its whole output" "$tmp/d_$victim.log" || { cat "$tmp/d_$victim.log"; fail "the warning does not name $name and its signal"; }
      /usr/bin/python3 - "$tmp/d_$victim/summary.json" "$name" <<'PY' || fail "the record does not name the process that failed while leaving"
import json, sys
s = json.load(open(sys.argv[1]))
f = s.get("processes_failed_after_output")
assert f == [{"process": sys.argv[2], "exit": "killed", "signal": 6}], f
PY
      /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d_$victim" "$tmp/i" --ignore engine --ignore processes_failed_after_output || fail "the record of the run where $victim aborted differs"
    done
    echo "teardown_abort: field_sim and sensor 1 aborted after their output; both missions exit 0 with whole records"
    ;;
  sensor_kill)
    # Sensor 1 SIGKILLs itself when it reaches tick 120. The actor waits report_timeout, drops it
    # from the barrier and gives its basis to a live sensor: the record equals the in-process
    # engine's with the same injected fault, bit for bit, and lists the fault and the loss.
    scenario 3 'faults:' '  report_timeout: 1.0' '  inject:' '    - {sensor: 1, tick: 120, kind: kill}'
    start=$(date +%s)
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1; rc=$?
    [ "$rc" -eq 0 ] || { cat "$tmp/d.log"; fail "distributed mission exit $rc"; }
    [ $(( $(date +%s) - start )) -le 60 ] || fail "the mission took longer than its bound"
    "$ipas" run "$tmp/s.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process mission"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/i" --ignore engine || fail "record differs from in-process"
    cmp -s "$tmp/d/timeline.csv" "$tmp/i/timeline.csv" || fail "timelines differ"
    grep -q '"event":"fault","kind":"kill","process":"sensor","sensor":1,"t":6.0,"tick":120' "$tmp/d/events.jsonl" || fail "the fault is not in the record"
    grep -q '"change":"lost","event":"membership","reason":"no report","sensor":1,"t":6.0,"tick":120' "$tmp/d/events.jsonl" || fail "the loss is not in the record"
    grep -q "sensor agent ended early" "$tmp/d.log" || fail "the launcher did not report the dead sensor"
    # Nothing is written to the dropped sensor: its last samples are those of ticks 120 and 121
    # (the look-ahead one, sent before tick 120's tick-done dropped it); the others get all.
    /usr/bin/python3 - "$tmp/d/referee.json" <<'PY' || fail "the field simulator wrote to the dropped sensor"
import json, sys
r = json.load(open(sys.argv[1]))
w, ticks = r["truth_written"], r["ticks"]
print(f"truth samples written per sensor: {w} over {ticks} ticks; withheld: {r['truth_withheld']}")
if w[1] > 122 + 5:  # ticks 0-121 and at most a few revised samples
    sys.exit(f"sensor 1 got {w[1]} samples after its loss at tick 120")
if min(w[0], w[2]) < ticks or r["truth_withheld"] < ticks - 125:
    sys.exit("the live sensors did not get every tick, or the withheld count is off")
PY
    # No reconfiguration after the loss commands sensor 1.
    /usr/bin/python3 - "$tmp/d/events.jsonl" <<'PY' || fail "a lost sensor was commanded"
import json, sys
for line in open(sys.argv[1]):
    e = json.loads(line)
    if e["event"] == "reconfigure" and e["tick"] >= 120 and len(e["targets"]) != 2:
        sys.exit(f"reconfiguration at tick {e['tick']} commands {len(e['targets'])} sensors")
PY
    echo "sensor_kill: $(grep -c '"event":"reconfigure"' "$tmp/d/events.jsonl") reconfigurations, record equal to in-process"
    ;;
  faults_demo)
    # configs/ipast_faults.yaml: sensor 1 and the actor killed at tick 150; the restarted actor
    # does not know the sensor is dead (its journal counts it live) and must not wait for it
    # beyond its bounds: it is lost at tick 150 by the report bound.
    # Distributed equals in-process; the record lists both faults, the loss and the restart.
    "$ipas" run "$src/configs/ipast_faults.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1; rc=$?
    [ "$rc" -eq 0 ] || { cat "$tmp/d.log"; fail "distributed mission exit $rc"; }
    "$ipas" run "$src/configs/ipast_faults.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process mission"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/i" --ignore engine --ignore dropped_samples || fail "record differs from in-process"
    for e in '"event":"fault","kind":"kill","process":"sensor","sensor":1' '"event":"fault","kind":"kill","process":"actor"' \
             '"change":"lost","event":"membership","reason":"no report","sensor":1' '"event":"actor_restart"'; do
      grep -q "$e" "$tmp/d/events.jsonl" || fail "not in the record: $e"
    done
    echo "faults_demo: $(grep -c . "$tmp/d/events.jsonl") events, equal to in-process"
    ;;
  sensor_kill_liveliness)
    # The same kill with a report bound (15 s) longer than the DDS participant lease (6 s): the
    # actor does not wait the bound out; it drops the sensor once its report writer is gone by
    # liveliness (Fast DDS 2.9 reports a SIGKILLed writer at the participant lease, not at the
    # writer's 1 s liveliness lease). The record still equals the in-process engine's.
    scenario 3 'faults:' '  report_timeout: 15' '  inject:' '    - {sensor: 1, tick: 120, kind: kill}'
    t0=$(date +%s.%N)
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1; rc=$?
    took=$(/usr/bin/python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
    [ "$rc" -eq 0 ] || { cat "$tmp/d.log"; fail "distributed mission exit $rc"; }
    grep -q "sensor 1 lost at tick 120: no report, its liveliness lapsed" "$tmp/d/logs/actor.log" || { grep lost "$tmp/d/logs/actor.log"; fail "the loss was not decided by liveliness"; }
    /usr/bin/python3 -c "import sys; sys.exit(0 if $took < 14 else 1)" || fail "the mission took $took s: the actor waited the report bound out"
    "$ipas" run "$tmp/s.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process mission"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/i" --ignore engine --ignore dropped_samples || fail "record differs from in-process"
    echo "sensor_kill_liveliness: mission $took s wall with a 15 s report bound; the loss decided by liveliness"
    ;;
  sensor_stop)
    # Sensor 2 SIGSTOPs itself at tick 60 for 0.1 s (a hang): it is lost at tick 60 after the
    # 0.05 s bound, the mission goes on, and once continued it rejoins, or (if the mission ran
    # out first) catches up and exits cleanly. Not deterministic: no comparison of records.
    scenario 3 'faults:' '  report_timeout: 0.05' '  inject:' '    - {sensor: 2, tick: 60, kind: stop, seconds: 0.1}'
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1; rc=$?
    [ "$rc" -le 1 ] || [ "$rc" -eq 3 ] || { cat "$tmp/d.log"; fail "mission exit $rc"; }
    grep -q "\"outcome\"" "$tmp/d/summary.json" || fail "no outcome in the record"
    grep -q '"event":"fault","kind":"stop","process":"sensor","seconds":0.1,"sensor":2' "$tmp/d/events.jsonl" || fail "the fault is not in the record"
    grep -q '"change":"lost","event":"membership","reason":"no report","sensor":2,"t":3.0,"tick":60' "$tmp/d/events.jsonl" || fail "the loss at tick 60 is not in the record"
    grep -q "continued after the stop" "$tmp/d/logs/sensor_2.log" || fail "the stopped sensor did not continue"
    grep -q "info: exit 0" "$tmp/d/logs/sensor_2.log" || fail "the stopped sensor did not exit cleanly"
    if grep -q '"change":"rejoined".*"sensor":2' "$tmp/d/events.jsonl"; then
      echo "sensor_stop: lost at tick 60, rejoined at tick $(grep -o '"change":"rejoined".*"sensor":2,"t":[0-9.]*,"tick":[0-9]*' "$tmp/d/events.jsonl" | head -1 | grep -o '[0-9]*$')"
    else
      echo "sensor_stop: lost at tick 60; the mission ended before the sensor caught up"
    fi
    ;;
  field_death|actor_death)
    # The field simulator (or the actor) is SIGKILLed 2 s into a realtime mission: every other
    # process notices its liveliness lapse and ends with that reason, within seconds.
    proc=ipas_field_sim; [ "$case_name" = actor_death ] && proc=ipas_actor
    scenario 2
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --realtime 1 --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 &
    run=$!
    sleep 2.5
    pkill -KILL -f "$proc --scenario $tmp/" || fail "no $proc to kill"
    t0=$(date +%s.%N)
    wait "$run"; rc=$?
    took=$(/usr/bin/python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
    [ "$rc" -eq 3 ] || { cat "$tmp/d.log"; fail "exit $rc, want 3"; }
    /usr/bin/python3 -c "import sys; sys.exit(0 if $took < 15 else 1)" || fail "the others took $took s to stop"
    if [ "$case_name" = field_death ]; then
      grep -q "actor: mission aborted: the field simulator is gone" "$tmp/d.log" || { cat "$tmp/d.log"; fail "no clear reason"; }
    else
      grep -q "field_sim: mission aborted: the actor is gone" "$tmp/d.log" || { cat "$tmp/d.log"; fail "no clear reason"; }
    fi
    echo "$case_name: the mission ended $took s after the kill: $(grep -m1 'mission aborted' "$tmp/d.log" | sed 's/^ *//')"
    ;;
  actor_restart|actor_kill_anywhere)
    # actor_restart: the actor SIGKILLs itself at ticks 150 and 300, each time once it has taken
    # the tick's reports and before it applies them (they were delivered to a process that is
    # gone). The launcher restarts it (faults.actor_restarts: 2); it replays its journal, checks
    # the state against its checkpoint, and the sensors' durable report history gives it the
    # reports again. The record equals the in-process engine's with the same faults, which
    # equals the clean run's but for the fault and restart events.
    # actor_kill_anywhere: no injected fault; the test SIGKILLs the actor from outside at a moment
    # it does not choose (after ~N journaled ticks: between any two instructions). The record
    # equals the clean run's but for the restart.
    # Both: every report and every measurement the sensors published is taken exactly once
    # (counted), the copies the restarted actor was given again are refused as duplicates.
    if [ "$case_name" = actor_restart ]; then
      scenario 2 'faults:' '  actor_restarts: 2' '  inject:' '    - {process: actor, tick: 150, kind: kill}' '    - {process: actor, tick: 300, kind: kill}'
    else
      scenario 2 'faults:' '  actor_restarts: 1'
    fi
    "$ipas" run "$base" --engine inproc --out "$tmp/clean" --no-plot --quiet > /dev/null || fail "clean in-process mission"
    start=$(date +%s)
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 &
    run=$!
    if [ "$case_name" = actor_kill_anywhere ]; then
      # Kill once the journal has 100 + (pid mod 150) ticks.
      kill_from_outside "grep -c '\"type\":\"tick\"' '$tmp/d/checkpoint/journal.jsonl'" "ipas_actor --scenario $tmp/"
      echo "killed the actor from outside after $n journaled ticks"
    fi
    wait "$run"; rc=$?
    [ "$rc" -eq 0 ] || { cat "$tmp/d.log"; tail -n 20 "$tmp/d/logs/actor.log"; fail "distributed mission exit $rc"; }
    [ $(( $(date +%s) - start )) -le 90 ] || fail "the mission took longer than its bound"
    cmp="/usr/bin/python3 $src/tests/cli/record_compare.py"
    if [ "$case_name" = actor_restart ]; then
      "$ipas" run "$tmp/s.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process mission"
      $cmp "$tmp/d" "$tmp/i" --ignore engine --ignore dropped_samples || fail "record differs from in-process with the same faults"
      cmp -s "$tmp/d/timeline.csv" "$tmp/i/timeline.csv" || fail "timelines differ"
      for t in 150 300; do
        grep -q "\"event\":\"fault\",\"kind\":\"kill\",\"process\":\"actor\",\"t\":[0-9.]*,\"tick\":$t}" "$tmp/d/events.jsonl" || fail "the fault at tick $t is not in the record"
        grep -q "\"event\":\"actor_restart\",\"replayed_ticks\":$t,\"resumed_from\":$((t - 1)),\"t\":[0-9.]*,\"tick\":$t}" "$tmp/d/events.jsonl" || fail "the restart at tick $t is not in the record"
      done
      grep -q "actor: restarted 2 times" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not report the restarts"; }
    else
      grep -q '"event":"actor_restart"' "$tmp/d/events.jsonl" || fail "the restart is not in the record"
      grep -q "actor: restarted 1 time" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not report the restart"; }
    fi
    # The restarts changed nothing: the record is the clean run's but for the fault events.
    $cmp "$tmp/d" "$tmp/clean" --ignore engine --ignore dropped_samples --ignore faults_injected \
      --ignore actor_restarts --skip-event fault --skip-event actor_restart || fail "the restarted mission differs from the clean one"
    cat "$tmp"/d/logs/sensor_*.log > "$tmp/sensors.log"
    /usr/bin/python3 - "$tmp/d/actor.json" "$tmp/sensors.log" "$tmp/clean/summary.json" <<'PY' || fail "not every measurement was applied exactly once"
import json, re, sys
actor = json.load(open(sys.argv[1]))
published = [tuple(map(int, m.groups())) for m in re.finditer(r"(\d+) reports, (\d+) measurements", open(sys.argv[2]).read())]
reports, measurements = sum(p[0] for p in published), sum(p[1] for p in published)
clean = json.load(open(sys.argv[3]))
dup = actor["dropped_samples"].get("duplicate", 0)
print(f"published by the sensors: {reports} reports, {measurements} measurements; taken by the actor "
      f"(all incarnations): {actor['reports_taken']} reports, {actor['measurement_reports_taken']} "
      f"measurements; applied {actor['measurements_applied']} (clean run {clean['measurements_applied']}); "
      f"{dup} redelivered copies refused as duplicates; restarts {actor['actor_restarts']}")
ok = (len(published) == 2 and actor["reports_taken"] == reports and
      actor["measurement_reports_taken"] == measurements and
      actor["measurements_applied"] == clean["measurements_applied"] and dup > 0)
sys.exit(0 if ok else 1)
PY
    ;;
  consensus_restart)
    # Restarts in the network modes (docs/PROTOCOL.md, Restarts in the network modes): an ICF
    # mission on the ring of 3 sensors and the actor; sensor 1 SIGKILLs itself at ticks 120 and
    # 300, sensor 0 at tick 200, each at the start of the tick, between two filter steps. The
    # launcher restarts each with --resume; the new process takes its schedule from its
    # checkpoint and its filter's prior from its neighbours' estimates of the end of the last
    # step (state transfer), then reports. The record equals the in-process engine's with the
    # same faults and lists every restart and state transfer; it is not the clean run's.
    scenario 3 'faults:' '  sensor_restarts: 2' '  inject:' \
      '    - {sensor: 1, tick: 120, kind: kill}' '    - {sensor: 0, tick: 200, kind: kill}' \
      '    - {sensor: 1, tick: 300, kind: kill}'
    sed -i -e "s/^estimation: {lambda_0: 1000.0}/estimation: {lambda_0: 1000.0, mode: icf, graph: ring, rounds: 3}/" "$tmp/s.yaml"
    grep -q "mode: icf" "$tmp/s.yaml" || fail "the scenario has no estimation.mode icf"
    start=$(date +%s)
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1; rc=$?
    [ "$rc" -eq 0 ] || { cat "$tmp/d.log"; tail -n 20 "$tmp"/d/logs/*.log; fail "distributed mission exit $rc"; }
    [ $(( $(date +%s) - start )) -le 90 ] || fail "the mission took longer than its bound"
    "$ipas" run "$tmp/s.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process mission"
    cmp="/usr/bin/python3 $src/tests/cli/record_compare.py"
    $cmp "$tmp/d" "$tmp/i" --ignore engine --ignore dropped_samples || fail "record differs from in-process with the same faults"
    cmp -s "$tmp/d/timeline.csv" "$tmp/i/timeline.csv" || fail "timelines differ"
    # On the ring 0 - 1 - 2 - actor (3) - 0: sensor 1's neighbours are 0 and 2, sensor 0's 1 and 3.
    for e in '"from":[0,2],"sensor":1,"t":6.0,"tick":120' '"from":[1,3],"sensor":0,"t":10.0,"tick":200' \
             '"from":[0,2],"sensor":1,"t":15.0,"tick":300'; do
      grep -qF "\"event\":\"state_transfer\",$e}" "$tmp/d/events.jsonl" || { grep state_transfer "$tmp/d/events.jsonl"; fail "the state transfer $e is not in the record"; }
    done
    [ "$(grep -c '"event":"sensor_restart"' "$tmp/d/events.jsonl")" -eq 3 ] || fail "not 3 restarts in the record"
    grep -q '"state_transfers": 3' "$tmp/d/summary.json" || fail "the summary does not count the state transfers"
    grep -q "state transfer at tick 200: the prior from node(s) 1, 3" "$tmp"/d/logs/sensor_0*.log || fail "sensor 0 did not log its state transfer"
    ! grep -q '"event":"membership"' "$tmp/d/events.jsonl" || fail "a restarted sensor was dropped"
    sed -e "s/^  n_s: 2/  n_s: 3/" -e "s/^estimation: {lambda_0: 1000.0}/estimation: {lambda_0: 1000.0, mode: icf, graph: ring, rounds: 3}/" "$base" > "$tmp/clean.yaml"
    "$ipas" run "$tmp/clean.yaml" --engine inproc --out "$tmp/clean" --no-plot --quiet > /dev/null || fail "clean in-process mission"
    ! cmp -s "$tmp/d/timeline.csv" "$tmp/clean/timeline.csv" || fail "the restarted mission's timeline is the clean one's: was the state transfer exact?"
    no_leftovers
    ;;
  sensor_restart|sensor_kill_anywhere)
    # sensor_restart: sensor 1 SIGKILLs itself at ticks 120 and 300, sensor 0 at tick 200, each
    # time at the start of the tick, before its report (faults.sensor_restarts: 2). The launcher
    # restarts each with --resume; the new process reads its checkpoint (vertex, report numbers,
    # noise stream), is given the tick's truth sample by the field simulator's durable history and
    # reports with a new incarnation. The record equals the in-process engine's with the same
    # faults, which equals the clean run's but for the fault and restart events: the actor never
    # dropped the sensor.
    # sensor_kill_anywhere: no injected fault; the test SIGKILLs sensor 1 from outside at a moment
    # it does not choose (once its checkpoint is past tick 100 + pid mod 150: between any two
    # instructions, perhaps after its report of the tick has left). The record equals the clean
    # run's but for the restart.
    # Both: every report of the sensors (each report number once, whichever incarnation sent it;
    # the counts carry over in the checkpoint) is taken exactly once.
    if [ "$case_name" = sensor_restart ]; then
      scenario 3 'faults:' '  report_timeout: 1.0' '  sensor_restarts: 2' '  inject:' \
        '    - {sensor: 1, tick: 120, kind: kill}' '    - {sensor: 0, tick: 200, kind: kill}' \
        '    - {sensor: 1, tick: 300, kind: kill}'
    else
      scenario 3 'faults:' '  report_timeout: 1.0' '  sensor_restarts: 1'
    fi
    sed -e "s/^  n_s: 2/  n_s: 3/" "$base" > "$tmp/clean.yaml"
    "$ipas" run "$tmp/clean.yaml" --engine inproc --out "$tmp/clean" --no-plot --quiet > /dev/null || fail "clean in-process mission"
    start=$(date +%s)
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 &
    run=$!
    if [ "$case_name" = sensor_kill_anywhere ]; then
      # Kill once sensor 1's checkpoint is of tick 100 + (pid mod 150) or later.
      kill_from_outside "/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[\"tick\"])' '$tmp/d/checkpoint/sensor_1.json'" \
        "ipas_sensor_agent --scenario $tmp/.* --id 1 "
      echo "killed sensor 1 from outside at its checkpoint of tick $n"
    fi
    wait "$run"; rc=$?
    [ "$rc" -eq 0 ] || { cat "$tmp/d.log"; tail -n 20 "$tmp"/d/logs/sensor_*.log; fail "distributed mission exit $rc"; }
    [ $(( $(date +%s) - start )) -le 90 ] || fail "the mission took longer than its bound"
    cmp="/usr/bin/python3 $src/tests/cli/record_compare.py"
    if [ "$case_name" = sensor_restart ]; then
      "$ipas" run "$tmp/s.yaml" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process mission"
      $cmp "$tmp/d" "$tmp/i" --ignore engine --ignore dropped_samples || fail "record differs from in-process with the same faults"
      cmp -s "$tmp/d/timeline.csv" "$tmp/i/timeline.csv" || fail "timelines differ"
      for e in '"incarnation":1,"sensor":1,"t":6.0,"tick":120' '"incarnation":1,"sensor":0,"t":10.0,"tick":200' \
               '"incarnation":2,"sensor":1,"t":15.0,"tick":300'; do
        grep -q "\"event\":\"sensor_restart\",$e}" "$tmp/d/events.jsonl" || fail "the restart $e is not in the record"
      done
      grep -q "sensor 1: restarted 2 times" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not report the restarts"; }
    else
      grep -q '"event":"sensor_restart","incarnation":1,"sensor":1' "$tmp/d/events.jsonl" || fail "the restart is not in the record"
      grep -q "sensor 1: restarted 1 time" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not report the restart"; }
    fi
    ! grep -q '"event":"membership"' "$tmp/d/events.jsonl" || fail "a restarted sensor was dropped"
    $cmp "$tmp/d" "$tmp/clean" --ignore engine --ignore dropped_samples --ignore faults_injected \
      --ignore sensor_restarts --skip-event fault --skip-event sensor_restart || fail "the restarted mission differs from the clean one"
    /usr/bin/python3 - "$tmp/d" "$tmp/clean/summary.json" <<'PY' || fail "not every report was taken exactly once"
import json, sys
d = sys.argv[1]
actor = json.load(open(f"{d}/actor.json"))
sensors = [json.load(open(f"{d}/sensor_{k}.json")) for k in range(3)]
clean = json.load(open(sys.argv[2]))
reports = sum(s["reports"] for s in sensors)
measurements = sum(s["measurements"] for s in sensors)
dup = actor["dropped_samples"].get("duplicate", 0)
print(f"published by the sensors (all incarnations): {reports} reports, {measurements} measurements; "
      f"taken by the actor: {actor['reports_taken']} reports, {actor['measurement_reports_taken']} "
      f"measurements; applied {actor['measurements_applied']} (clean run {clean['measurements_applied']}); "
      f"{dup} copies refused as duplicates")
ok = (actor["reports_taken"] == reports and actor["measurement_reports_taken"] == measurements and
      actor["measurements_applied"] == clean["measurements_applied"])
sys.exit(0 if ok else 1)
PY
    ;;
  launcher_kill)
    # The launcher itself SIGKILLed 2.5 s into a realtime (x1) mission: the kernel gives each of
    # its children its stop signal (PR_SET_PDEATHSIG), so none runs on as an orphan; they end
    # within a second or two, deleting their DDS participants. The record is marked incomplete.
    scenario 2
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --realtime 1 --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 &
    run=$!
    sleep 2.5
    n=$(pgrep -c -f -- "--scenario $tmp/")
    [ "$n" -eq 4 ] || { pgrep -af -- "--scenario $tmp/"; fail "$n mission processes run, want 4"; }
    kill -KILL "$run"
    t0=$(date +%s.%N)
    for _ in $(seq 100); do pgrep -f -- "--scenario $tmp/" >/dev/null || break; sleep 0.1; done
    took=$(/usr/bin/python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
    if pgrep -f -- "--scenario $tmp/" >/dev/null; then pgrep -af -- "--scenario $tmp/"; fail "mission processes outlived the launcher by $took s"; fi
    /usr/bin/python3 -c "import sys; sys.exit(0 if $took < 5 else 1)" || fail "the orphans took $took s to end"
    [ -e "$tmp/d/INCOMPLETE" ] || fail "the record is not marked incomplete"
    [ ! -e "$tmp/d/summary.json" ] || fail "a summary was written"
    echo "launcher_kill: the $n mission processes were gone $took s after the launcher's SIGKILL"
    ;;
  full_disk)
    # The record directory on a 40 KB filesystem (a tmpfs the test mounts): actor.json does not
    # fit. The actor says which file and why (No space left on device) and exits 5; the launcher
    # says so and that the disk is full; no file of the record is cut short (each is whole or
    # absent) and the record is marked incomplete.
    mkdir -p "$tmp/small"
    mount -t tmpfs -o size=40k tmpfs "$tmp/small" 2>/dev/null || { echo "SKIP: cannot mount a tmpfs here (needs root)"; exit 77; }
    scenario 2
    "$ipas" run "$tmp/s.yaml" --domain "$domain" --out "$tmp/small/d" --no-plot --quiet > "$tmp/d.log" 2>&1; rc=$?
    cp -r "$tmp/small/d" "$tmp/d"; umount "$tmp/small"
    [ "$rc" -eq 3 ] || { cat "$tmp/d.log"; fail "exit $rc, want 3"; }
    grep -q "a mission process failed (actor: exit 5: a file it must write could not be written" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not say the actor could not write"; }
    grep -q "ipas: the filesystem of $tmp/small/d is full or nearly: [0-9]* bytes free of 40960" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not say the disk is full"; }
    grep -q "cannot write $tmp/small/d/actor.json: No space left on device" "$tmp/d.log" "$tmp/d/logs/actor.log" || { cat "$tmp/d.log" "$tmp/d/logs/actor.log"; fail "the file and the reason were not named"; }
    grep -q "json.exception" "$tmp/d.log" && fail "a JSON parse error instead of the reason"
    [ -e "$tmp/d/INCOMPLETE" ] || fail "the record is not marked incomplete"
    [ ! -e "$tmp/d/summary.json" ] || fail "a summary was written"
    ls "$tmp/d" | grep -q '\.tmp$' && fail "a temporary file was left"
    /usr/bin/python3 - "$tmp/d" <<'PY' || fail "a record file was cut short"
import json, os, sys
d = sys.argv[1]
for name in sorted(os.listdir(d)):
    if name.endswith(".json"):
        json.load(open(os.path.join(d, name)))  # whole, or it would not be there
print("record files:", " ".join(sorted(os.listdir(d))))
PY
    echo "full_disk: $(grep -m1 'a mission process failed' "$tmp/d.log" | sed 's/^ *//')"
    ;;
  *) fail "unknown case $case_name" ;;
esac
no_leftovers
echo "ok: $case_name"
