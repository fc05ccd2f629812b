#!/usr/bin/env bash
# End-to-end checks of the `ipas` program: exit codes, refusal messages, reproducible records.
# Usage: cli_test.sh IPAS_BINARY SOURCE_DIR CASE
set -u
ipas="$1"; src="$2"; case_name="$3"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

case "$case_name" in
  validate_refuses)
    printf 'sensors:\n  n_s: 0\n' > "$tmp/bad.yaml"
    out="$("$ipas" validate "$tmp/bad.yaml" 2>&1)"; rc=$?
    [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2"
    [ "$out" = "ipas: error: sensors.n_s: must be an integer in [1, 100000], got 0" ] || fail "message: $out"
    out="$("$ipas" run "$tmp/bad.yaml" --out "$tmp/r" 2>&1)"; rc=$?
    [ "$rc" -eq 2 ] || fail "run exit code $rc, expected 2"
    [ ! -e "$tmp/r" ] || fail "a refused scenario must not create a record"
    "$ipas" validate "$src/configs/ipas_illustrative.yaml" >/dev/null || fail "illustrative refused"
    "$ipas" validate "$src/configs/ipas_parameter_rich.yaml" >/dev/null || fail "parameter-rich refused"
    out="$("$ipas" run --seed -4 2>&1)"; rc=$?
    [ "$rc" -eq 2 ] || fail "bad --seed exit code $rc"
    ;;
  run_reproducible)
    "$ipas" run --engine inproc "$src/configs/ipas_illustrative.yaml" --out "$tmp/a" --no-plot --quiet >/dev/null || fail "run a"
    "$ipas" run --engine inproc "$src/configs/ipas_illustrative.yaml" --out "$tmp/b" --no-plot --quiet >/dev/null || fail "run b"
    for f in scenario.yaml events.jsonl summary.json; do [ -s "$tmp/a/$f" ] || fail "missing $f"; done
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/a" "$tmp/b" || fail "records differ"
    "$ipas" run --engine inproc "$src/configs/ipas_illustrative.yaml" --seed 2 --out "$tmp/c" --no-plot --quiet >/dev/null
    if /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/a" "$tmp/c" >/dev/null; then
      fail "a different seed gave the same record"
    fi
    # The resolved scenario reproduces the run.
    "$ipas" run --engine inproc "$tmp/a/scenario.yaml" --out "$tmp/d" --no-plot --quiet >/dev/null || fail "rerun"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/a" "$tmp/d" || fail "resolved scenario differs"
    ;;
  study_quick)
    "$ipas" study static --np 9,16 --ns 2,5 --reps 3 --no-progress --no-plot --out "$tmp/s" > "$tmp/log" 2>&1
    rc=$?
    [ "$rc" -le 1 ] || fail "study exit code $rc"
    lines=$(($(wc -l < "$tmp/s/fields.csv") - 1))
    [ "$lines" -eq $((2 * 2 * 3 * 4)) ] || fail "fields.csv has $lines rows, expected 48"
    cells=$(($(wc -l < "$tmp/s/cells.csv") - 1))
    [ "$cells" -eq 16 ] || fail "cells.csv has $cells rows, expected 16"
    grep -q "IPAS mean suboptimality" "$tmp/s/checks.md" || fail "checks.md incomplete"
    # Deterministic whatever the thread count.
    "$ipas" study static --np 9,16 --ns 2,5 --reps 3 --threads 1 --no-progress --no-plot --out "$tmp/s1" >/dev/null 2>&1
    cmp -s "$tmp/s/fields.csv" "$tmp/s1/fields.csv" || fail "thread count changed the results"
    ;;
  plot_run)
    [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import matplotlib' 2>/dev/null || { echo "SKIP: no matplotlib"; exit 0; }
    "$ipas" run --engine inproc --out "$tmp/p" --quiet > "$tmp/log" || fail "run"
    for f in convergence.png maps.png truth.png; do
      [ -s "$tmp/p/$f" ] || fail "missing figure $f"
      grep -q "figure: $tmp/p/$f" "$tmp/log" || fail "figure path $f not printed"
    done
    ;;
  ipast_run)
    "$ipas" run --engine inproc "$src/configs/ipast_illustrative.yaml" --out "$tmp/a" --no-plot --quiet >/dev/null || fail "ipast run"
    "$ipas" run --engine inproc "$src/configs/ipast_illustrative.yaml" --out "$tmp/b" --no-plot --quiet >/dev/null || fail "ipast run b"
    for f in scenario.yaml events.jsonl summary.json timeline.csv; do [ -s "$tmp/a/$f" ] || fail "missing $f"; done
    grep -q '"outcome": "arrived"' "$tmp/a/summary.json" || fail "illustrative did not arrive"
    /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/a" "$tmp/b" || fail "IPAST records differ"
    cmp -s "$tmp/a/timeline.csv" "$tmp/b/timeline.csv" || fail "timelines differ"
    # A window too short ends with PlanFail and exit code 3.
    sed 's/t_final: 40.0/t_final: 5.0/' "$src/configs/ipast_illustrative.yaml" > "$tmp/short.yaml"
    "$ipas" run --engine inproc "$tmp/short.yaml" --out "$tmp/c" --no-plot --quiet >/dev/null; rc=$?
    [ "$rc" -eq 3 ] || fail "PlanFail exit code $rc, expected 3"
    grep -q '"outcome": "plan_fail"' "$tmp/c/summary.json" || fail "no plan_fail outcome"
    ;;
  dist_invariant)
    # The central invariant: every node its own process over Fast DDS gives the in-process
    # engine's record, bit for bit, for the same scenario and seed.
    domain="${IPAS_TEST_DOMAIN:-113}"
    # The /dev/shm files the mission processes have open or mapped, watched while they run (other
    # tests' missions may run meanwhile: only ours are judged).
    SHM_WATCH_PATTERN="--scenario $tmp/" /usr/bin/python3 "$src/tests/cli/shm_check.py" watch "$tmp/shm_seen" &
    watcher=$!
    trap 'kill "$watcher" 2>/dev/null; rm -rf "$tmp"' EXIT
    for scen in ipast_illustrative ipast_doors ipas_illustrative ipas_parameter_rich; do
      "$ipas" run "$src/configs/$scen.yaml" --engine dist --domain "$domain" --out "$tmp/d_$scen" --no-plot --quiet > "$tmp/d_$scen.log" 2>&1 || { cat "$tmp/d_$scen.log"; fail "distributed $scen"; }
      "$ipas" run "$src/configs/$scen.yaml" --engine inproc --out "$tmp/i_$scen" --no-plot --quiet >/dev/null || fail "in-process $scen"
      /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d_$scen" "$tmp/i_$scen" --ignore engine || fail "$scen: distributed record differs from in-process"
      grep -q '"engine": "dist"' "$tmp/d_$scen/summary.json" || fail "$scen: not a distributed record"
      if [ -f "$tmp/i_$scen/timeline.csv" ]; then
        cmp -s "$tmp/d_$scen/timeline.csv" "$tmp/i_$scen/timeline.csv" || fail "$scen: timelines differ"
      fi
    done
    # Decentralized estimation (docs/PROTOCOL.md, Consensus over DDS): every mode, over DDS between
    # neighbours, equals the in-process engine too (exit code, events, summary, timeline). The disk
    # graph's links drop and return as the sensors move.
    base="$src/configs/ipast_illustrative.yaml"
    for variant in "icf ring 5 1.0 2" "kcf complete 1 1.0 2" "local complete 1 1.0 2" "icf disk 3 0.6 4"; do
      set -- $variant
      name="net_$1_$2"
      sed -e "s/^estimation: {lambda_0: 1000.0}/estimation: {lambda_0: 1000.0, mode: $1, graph: $2, rounds: $3, radius: $4}/" \
          -e "s/^  n_s: 2/  n_s: $5/" "$base" > "$tmp/$name.yaml"
      grep -q "mode: $1" "$tmp/$name.yaml" || fail "$name: scenario not made"
      "$ipas" run "$tmp/$name.yaml" --domain "$domain" --out "$tmp/d_$name" --no-plot --quiet > "$tmp/d_$name.log" 2>&1; drc=$?
      "$ipas" run "$tmp/$name.yaml" --engine inproc --out "$tmp/i_$name" --no-plot --quiet > /dev/null 2>&1; irc=$?
      [ "$drc" -eq "$irc" ] || { cat "$tmp/d_$name.log"; fail "$name: distributed exit $drc, in-process $irc"; }
      /usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d_$name" "$tmp/i_$name" --ignore engine || fail "$name: distributed record differs from in-process"
      cmp -s "$tmp/d_$name/timeline.csv" "$tmp/i_$name/timeline.csv" || fail "$name: timelines differ"
    done
    sleep 0.5
    if pgrep -f "ipas_(field_sim|actor|sensor_agent) --scenario $tmp" >/dev/null; then fail "a mission process outlived the mission"; fi
    kill "$watcher"; wait "$watcher" 2>/dev/null
    [ -s "$tmp/shm_seen" ] || fail "no shared-memory file of the missions was seen (is the watch broken?)"
    /usr/bin/python3 "$src/tests/cli/shm_check.py" check "$tmp/shm_seen" || fail "shared-memory files left behind"
    ;;
  dist_modes)
    # Realtime mode (docs/PROTOCOL.md, Realtime) completes on its own, says so in the record, and
    # the launcher shows live progress; every process logs through spdlog into the record's logs/.
    domain="${IPAS_TEST_DOMAIN:-114}"
    # A read-only monitor watches the (realtime, so long enough to discover) mission.
    "$ipas" monitor --domain "$domain" --idle 60 --every 0 > "$tmp/monitor.log" 2>&1 &
    mon=$!
    sleep 1
    "$ipas" run "$src/configs/ipast_illustrative.yaml" --domain "$domain" --realtime 8 --out "$tmp/rt" --no-plot > "$tmp/rt.log" 2> "$tmp/rt.err"; rc=$?
    for _ in $(seq 50); do kill -0 "$mon" 2>/dev/null || break; sleep 0.1; done
    kill "$mon" 2>/dev/null; wait "$mon" 2>/dev/null
    grep -q "accepted" "$tmp/monitor.log" || { cat "$tmp/monitor.log"; fail "the monitor saw no accepted plan"; }
    grep -q "mission stopped" "$tmp/monitor.log" || { cat "$tmp/monitor.log"; fail "the monitor missed the stop"; }
    [ "$rc" -le 1 ] || { cat "$tmp/rt.log" "$tmp/rt.err"; fail "realtime mission exit $rc"; }
    grep -q '"time_mode": "realtime"' "$tmp/rt/summary.json" || fail "realtime not recorded"
    grep -q 'realtime x8' "$tmp/rt.log" || fail "realtime not announced"
    grep -Eq 'tick [0-9]+/800 .* plans [0-9]+' "$tmp/rt.err" || { cat "$tmp/rt.err"; fail "no live progress line"; }
    for p in field_sim actor sensor_0 sensor_1; do
      grep -Eq '^[0-9T:.-]+ \['"$p"'\] info: exit 0$' "$tmp/rt/logs/$p.log" || { cat "$tmp/rt/logs/$p.log"; fail "$p did not log a clean exit"; }
    done
    # Static IPAS has no clock: realtime is refused before anything starts.
    "$ipas" run "$src/configs/ipas_illustrative.yaml" --domain "$domain" --realtime 2 --out "$tmp/st" --no-plot >/dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "static realtime: exit $rc, want 2"
    "$ipas" run "$src/configs/ipast_illustrative.yaml" --engine inproc --realtime 2 --out "$tmp/ip" --no-plot >/dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "inproc realtime: exit $rc, want 2"
    "$ipas" run "$src/configs/ipast_illustrative.yaml" --engine inproc --start-delay 1 --out "$tmp/ip" --no-plot >/dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "inproc start delay: exit $rc, want 2"
    "$ipas" run "$src/configs/ipast_illustrative.yaml" --start-delay 25 --out "$tmp/ip" --no-plot >/dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "start delay beyond the wait: exit $rc, want 2"
    # The field simulator refuses a start delay its peers would not wait for.
    "$(dirname "$ipas")/../../bin/ipas_field_sim" --scenario "$src/configs/ipast_illustrative.yaml" --wait 2 --start-delay 3 >/dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "field sim start delay beyond --wait: exit $rc, want 2"
    sleep 0.5
    if pgrep -f "ipas_(field_sim|actor|sensor_agent) --scenario $tmp" >/dev/null; then fail "a mission process outlived the mission"; fi
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
