#!/usr/bin/env bash
# DDS-Security end to end (docs/RELIABILITY.md, Security cases tried), each on its own domain
# ($IPAS_TEST_DOMAIN):
#   secured_record  `ipas run` of the IPAST illustrative mission with security on (credentials made
#                   by the launcher through tools/make_security) gives the in-process record; a
#                   secured monitor (monitor role) follows it.
#   intruders       during a secured mission: a participant without credentials and one with
#                   another CA's actor credentials publish forged sensor commands on
#                   ipas/actor_tick_done (no secured reader ever matches them); one holding sensor_0's
#                   credentials is refused the writer locally by access control; a participant
#                   without credentials reads ipas/sensor_report (0 samples, 0 matches). The
#                   mission's record is unchanged.
# Usage: security_test.sh IPAS INTRUDER SOURCE_DIR CASE. Exit 77 (skip): openssl is missing.
set -u
ipas="$1"; intruder="$2"; src="$3"; case_name="$4"
tmp="$(mktemp -d)"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v openssl >/dev/null || { echo "SKIP: openssl is not installed (Debian package openssl): no DDS-Security credentials can be made"; exit 77; }
domain="${IPAS_TEST_DOMAIN:-123}"
shm_before="$(ls /dev/shm 2>/dev/null | grep -c fastrtps || true)"

# The illustrative IPAST scenario with security on; the credentials directory starts empty.
scen="$tmp/secured.yaml"
cat "$src/configs/ipast_illustrative.yaml" > "$scen"
printf '\nsecurity:\n  enabled: true\n  dir: %s\n' "$tmp/creds" >> "$scen"
"$ipas" validate "$scen" >/dev/null || fail "the secured scenario is refused"

# The intruder's JSON line (Fast DDS prints its own errors on stdout too).
json_field() { /usr/bin/python3 -c 'import json,sys; print([json.loads(l) for l in sys.stdin if l.startswith("{\"mode\"")][-1][sys.argv[1]])' "$1"; }

case "$case_name" in
  secured_record)
    "$ipas" run --engine inproc "$scen" --out "$tmp/i" --no-plot --quiet >/dev/null || fail "in-process run"
    # 1. The launcher makes the missing credentials, then runs the secured mission.
    t0=$(date +%s%N)
    "$ipas" run "$scen" --engine dist --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 || { cat "$tmp/d.log"; grep -hv "Function" "$tmp"/d/logs/*.log | tail -n 40; fail "secured distributed run"; }
    t1=$(date +%s%N)
    grep -q "making the DDS-Security credentials" "$tmp/d.log" || { cat "$tmp/d.log"; fail "the launcher did not make the credentials"; }
    [ "$(wc -l < "$tmp/creds/roles")" -eq 5 ] || fail "roles: $(cat "$tmp/creds/roles")"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/i" --ignore engine || fail "secured distributed record differs from in-process"
    cmp -s "$tmp/d/timeline.csv" "$tmp/i/timeline.csv" || fail "timelines differ"
    grep -q "security:" "$tmp/d/scenario.yaml" || fail "the resolved scenario lost the security section"
    # 2. Credentials present: a secured monitor (monitor role) follows a second mission, an
    #    unsecured one sees nothing of it.
    "$ipas" monitor --domain "$domain" --security "$tmp/creds" --idle 60 --every 0 > "$tmp/monitor.log" 2>&1 &
    mon=$!; pids+=("$mon")
    "$ipas" monitor --domain "$domain" --idle 10 --every 0 > "$tmp/plain_monitor.log" 2>&1 &
    plain=$!; pids+=("$plain")
    sleep 2
    # Tick 0 waits 2 s so that the monitors surely have discovered the (lockstep) mission.
    "$ipas" run "$scen" --engine dist --domain "$domain" --start-delay 2 --out "$tmp/d2" --no-plot --quiet > "$tmp/d2.log" 2>&1 || { cat "$tmp/d2.log"; grep -hv "Function" "$tmp"/d2/logs/*.log | tail -n 40; fail "second secured run"; }
    grep -q "making the DDS-Security" "$tmp/d2.log" && fail "credentials were remade"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d2" "$tmp/i" --ignore engine || fail "second secured record differs"
    for _ in $(seq 100); do kill -0 "$mon" 2>/dev/null || break; sleep 0.1; done
    grep -q "accepted" "$tmp/monitor.log" || { grep -v Function "$tmp/monitor.log"; fail "the secured monitor saw no accepted plan"; }
    grep -q "mission stopped" "$tmp/monitor.log" || { grep -v Function "$tmp/monitor.log"; fail "the secured monitor missed the stop"; }
    wait "$plain"; rc=$?
    [ "$rc" -eq 1 ] || { cat "$tmp/plain_monitor.log"; fail "an unsecured monitor exit $rc, expected 1 (idle: saw nothing)"; }
    grep -q "accepted" "$tmp/plain_monitor.log" && fail "an unsecured monitor saw a plan"
    echo "secured mission incl. making the credentials: $(( (t1 - t0) / 1000000 )) ms wall"
    ;;
  intruders)
    "$ipas" run --engine inproc "$scen" --out "$tmp/i" --no-plot --quiet >/dev/null || fail "in-process run"
    "$src/tools/make_security" "$tmp/creds" --sensors 2 >/dev/null || fail "make_security"
    "$src/tools/make_security" "$tmp/rogue_ca" --sensors 1 >/dev/null || fail "make_security (rogue CA)"
    # Tick 0 waits 4 s: the intruders are surely on the domain while the mission runs. They join
    # once the mission's own participants have matched (the field simulator holds tick 0): when
    # they joined during the mission's own authentication handshakes, Fast DDS 2.9.1 left the
    # actor-sensor 0 handshake unfinished in 2 of about 40 runs, and the mission ended after its
    # 20 s bound ("did not subscribe in time"; docs/RELIABILITY.md).
    "$ipas" run "$scen" --engine dist --domain "$domain" --start-delay 4 --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 &
    run=$!; pids+=("$run")
    matched() { grep -q "holding tick 0" "$tmp/d/logs/field_sim.log" 2>/dev/null && grep -q "sensors and the field simulator matched" "$tmp/d/logs/actor.log" 2>/dev/null; }
    for _ in $(seq 300); do matched && break; sleep 0.1; done
    matched || { cat "$tmp/d.log"; fail "the secured mission did not match within 30 s"; }
    secs=12
    "$intruder" --domain "$domain" --mode write --seconds "$secs" --sensors 2 > "$tmp/w_none.json" 2>"$tmp/w_none.err" &
    pids+=($!)
    "$intruder" --domain "$domain" --mode write --security "$tmp/creds" --role sensor_0 --seconds "$secs" > "$tmp/w_sensor.json" 2>"$tmp/w_sensor.err" &
    pids+=($!)
    "$intruder" --domain "$domain" --mode write --security "$tmp/rogue_ca" --role actor --seconds "$secs" --sensors 2 > "$tmp/w_rogue.json" 2>"$tmp/w_rogue.err" &
    pids+=($!)
    "$intruder" --domain "$domain" --mode read --seconds "$secs" > "$tmp/r_none.json" 2>"$tmp/r_none.err" &
    pids+=($!)
    "$intruder" --domain "$domain" --mode read --security "$tmp/creds" --role monitor --seconds 2 > "$tmp/r_monitor.json" 2>"$tmp/r_monitor.err" &
    pids+=($!)
    wait "$run" || { cat "$tmp/d.log"; fail "secured distributed run under intrusion"; }
    wait
    for f in w_none w_sensor w_rogue r_none r_monitor; do echo "$f: $(grep '^{"mode"' "$tmp/$f.json")"; done
    # No credentials: the writer exists and writes, but no secured reader (sensor, field) matches.
    [ "$(json_field created < "$tmp/w_none.json")" = True ] || fail "unsecured writer not created"
    [ "$(json_field written < "$tmp/w_none.json")" -gt 0 ] || fail "unsecured writer wrote nothing"
    [ "$(json_field matched_max < "$tmp/w_none.json")" -eq 0 ] || fail "an unsecured command writer matched a reader"
    # A sensor's credentials: access control refuses the command writer locally.
    [ "$(json_field created < "$tmp/w_sensor.json")" = False ] || fail "a sensor's credentials got a command writer"
    json_field error < "$tmp/w_sensor.json" | grep -q "cannot create a DataWriter on topic 'ipas/actor_tick_done'" || fail "sensor-credential refusal: $(cat "$tmp/w_sensor.json")"
    # Another CA's actor: authentication fails, nothing matches.
    [ "$(json_field created < "$tmp/w_rogue.json")" = True ] || fail "rogue-CA writer not created: $(cat "$tmp/w_rogue.json")"
    [ "$(json_field matched_max < "$tmp/w_rogue.json")" -eq 0 ] || fail "a rogue-CA command writer matched a reader"
    # No credentials: nothing of the measurements.
    [ "$(json_field received < "$tmp/r_none.json")" -eq 0 ] || fail "an unsecured reader received sensor reports"
    [ "$(json_field matched_max < "$tmp/r_none.json")" -eq 0 ] || fail "an unsecured report reader matched a writer"
    # The monitor role may not read the measurements either.
    [ "$(json_field created < "$tmp/r_monitor.json")" = False ] || fail "the monitor role got a report reader"
    # No sensor acted on a forged command: the record is the in-process one.
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/i" --ignore engine || fail "the mission's record changed under intrusion"
    cmp -s "$tmp/d/timeline.csv" "$tmp/i/timeline.csv" || fail "timelines differ under intrusion"
    ;;
  *) fail "unknown case $case_name" ;;
esac
sleep 0.5
if pgrep -f "ipas_(field_sim|actor|sensor_agent) --scenario $tmp" >/dev/null; then fail "a mission process outlived the mission"; fi
shm_after="$(ls /dev/shm 2>/dev/null | grep -c fastrtps || true)"
[ "$shm_after" -le "$shm_before" ] || echo "note: shared-memory files $shm_before -> $shm_after (other tests may be running)"
echo "ok: $case_name"
