#!/usr/bin/env bash
# Consensus over DDS when a neighbour's reader goes and comes back (docs/PROTOCOL.md, Consensus
# over DDS, No message lost): lockstep ICF (5 rounds) and KCF on the ring 0 - 1 - 2 - actor (3) - 0.
# Test hooks in the mission processes (runtime/consensus_link.h, IPAS_TEST_CONSENSUS_HOOK) make
# the race deterministic at step S, the filter step's last round R:
#   - sensor 0 (neighbours 1 and the actor), once it has written its messages of (S, R), deletes
#     its inbox reader and makes a new one 2 s later: every writer to its inbox loses its reader
#     and matches a new one, which is what a participant lease lapse does to a stalled process;
#   - sensor 1 waits 1 s before writing its messages of (S, R), so that they are written while
#     sensor 0 has no reader.
# Case `mid`: S is a step in the middle of the mission; sensor 1 goes on to the next tick, and
# sensor 0 must still get its message when its new reader matches. Case `end`: S is the last
# step (the tick the mission arrives at); sensor 1 then has all it needs and leaves the mission,
# and sensor 0 must still get its message. Each mission must end with every process's exit 0,
# within its bound, and its record must equal the in-process engine's (exit code, events,
# summary, timeline).
# Usage: consensus_test.sh IPAS_BINARY SOURCE_DIR CASE
set -u
ipas="$1"; src="$2"; case_name="$3"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
domain="${IPAS_TEST_DOMAIN:-142}"
base="$src/configs/ipast_illustrative.yaml"
cmp="/usr/bin/python3 $src/tests/cli/record_compare.py"

for variant in "icf 5" "kcf 1"; do
  set -- $variant
  mode=$1; rounds=$2; last_round=$((rounds - 1))
  name="${mode}_$case_name"
  sed -e "s/^estimation: {lambda_0: 1000.0}/estimation: {lambda_0: 1000.0, mode: $mode, graph: ring, rounds: $rounds}/" \
      -e "s/^  n_s: 2/  n_s: 3/" "$base" > "$tmp/$name.yaml"
  grep -q "mode: $mode" "$tmp/$name.yaml" || fail "$name: scenario not made"
  "$ipas" run "$tmp/$name.yaml" --engine inproc --out "$tmp/i_$name" --no-plot --quiet > /dev/null 2>&1; irc=$?
  arrival=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["arrival_tick"])' "$tmp/i_$name/summary.json") ||
    fail "$name: no arrival tick in the in-process record"
  case "$case_name" in
    mid) step=$((arrival / 2)) ;;
    end) step=$arrival ;;
    *) fail "unknown case $case_name" ;;
  esac
  hook="rematch:0:$step:$last_round:2,delay:1:$step:$last_round:1"
  start=$(date +%s)
  IPAS_TEST_CONSENSUS_HOOK="$hook" "$ipas" run "$tmp/$name.yaml" --domain "$domain" --wait 10 \
    --out "$tmp/d_$name" --no-plot --quiet > "$tmp/d_$name.log" 2>&1; drc=$?
  took=$(( $(date +%s) - start ))
  echo "$name: hooks $hook; distributed exit $drc in ${took} s, in-process exit $irc"
  grep -q "test hook: inbox reader deleted after step $step, round $last_round" "$tmp/d_$name/logs/sensor_0.log" ||
    fail "$name: the rematch hook did not strike in sensor 0"
  grep -q "test hook: delay 1 s before the messages of step $step, round $last_round" "$tmp/d_$name/logs/sensor_1.log" ||
    fail "$name: the delay hook did not strike in sensor 1"
  for f in "$tmp/d_$name"/logs/*.log; do
    grep -Eq '\] info: exit 0$' "$f" || { cat "$tmp/d_$name.log"; tail -n 5 "$f"; fail "$name: $(basename "$f" .log) did not exit 0"; }
  done
  ! grep -h "consensus messages missing" "$tmp/d_$name"/logs/*.log || fail "$name: a node waited for a consensus message"
  [ "$drc" -eq "$irc" ] || { cat "$tmp/d_$name.log"; fail "$name: distributed exit $drc, in-process $irc"; }
  # Hooks of 1 and 2 s; a mission that waited out its 10 s bound somewhere took longer.
  [ "$took" -le 40 ] || fail "$name: the mission took $took s"
  $cmp "$tmp/d_$name" "$tmp/i_$name" --ignore engine || fail "$name: distributed record differs from in-process"
  cmp -s "$tmp/d_$name/timeline.csv" "$tmp/i_$name/timeline.csv" || fail "$name: timelines differ"
done
sleep 0.5
if pgrep -f "ipas_(field_sim|actor|sensor_agent) --scenario $tmp" >/dev/null; then fail "a mission process outlived the mission"; fi
exit 0
