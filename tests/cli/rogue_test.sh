#!/usr/bin/env bash
# Bad input (docs/PROTOCOL.md, Sample validation): a rogue publisher (no DDS-Security) floods the
# mission's topics with every kind of malformed or out-of-range sample it knows
# (tests/transport/rogue_publisher.cc) and replays every genuine report and tick-done it receives
# twice (--replay 2), while a lockstep IPAST mission runs. Every bad sample is dropped and counted,
# every replayed copy is refused (reports by their sequence numbers, tick-dones by their ticks), and
# the record equals the clean in-process run's. (Forged samples that are well-formed and new only
# DDS-Security keeps out: security.intruders.)
#   rogue_test.sh IPAS ROGUE SRC
set -u
ipas="$1"; rogue="$2"; src="$3"
domain="${IPAS_TEST_DOMAIN:-132}"
tmp="$(mktemp -d)"
trap 'kill "${rp:-0}" 2>/dev/null; pkill -KILL -f -- "--scenario $tmp/" 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
scen="$src/configs/ipast_illustrative.yaml"
kinds="$("$rogue" --list | awk '{print $1}' | paste -sd, -)"
n_kinds="$(echo "$kinds" | tr ',' '\n' | wc -l)"
[ "$n_kinds" -ge 20 ] || fail "only $n_kinds kinds of bad sample"
"$ipas" run "$scen" --engine inproc --out "$tmp/clean" --no-plot --quiet > /dev/null || fail "clean in-process run"
"$rogue" --domain "$domain" --n-s 2 --n-g 400 --n-p 9 --final-tick 800 --duration 8 --period-ms 10 \
  --kinds "$kinds" --replay 2 --json "$tmp/rogue.json" > "$tmp/rogue.log" 2>&1 &
rp=$!
sleep 1.5
# The lockstep mission is over in ~0.5 s, less than the rogue may need to discover all its
# readers (the first run in CI missed the field simulator's); tick 0 waits 2 s for it.
"$ipas" run "$scen" --domain "$domain" --start-delay 2 --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 || { cat "$tmp/d.log"; fail "mission under attack failed"; }
kill "$rp" 2>/dev/null; wait "$rp" 2>/dev/null
/usr/bin/python3 "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/clean" --ignore engine --ignore dropped_samples || fail "the bad samples changed the mission"
/usr/bin/python3 - "$tmp/d/summary.json" "$tmp/rogue.json" "$n_kinds" <<'PY' || fail "bad samples were not all dropped and counted"
import json, sys
summary = json.load(open(sys.argv[1]))
rogue = json.load(open(sys.argv[2]))
dropped = summary.get("dropped_samples", {})
actor, field = dropped.get("actor", {}), dropped.get("field_sim", {})
sensors = {}  # the sensors' counts, in the record (summed over the sensors)
for name, counts in dropped.items():
    if name.startswith("sensor_"):
        for k, v in counts.items():
            sensors[k] = sensors.get(k, 0) + v
sent = {k["name"]: k["sent"] for k in rogue["kinds"]}
print(f"rogue: {len(sent)} kinds, {sum(sent.values())} samples sent")
if len(sent) != int(sys.argv[3]) or min(sent.values()) == 0:
    sys.exit("the rogue did not send every kind")
print(f"dropped by the actor: {actor}")
print(f"dropped by the field simulator: {field}")
print(f"dropped by the sensors: {sensors}")
reasons = set(actor) | set(field) | set(sensors)
print(f"replayed: {rogue['replayed_reports']} genuine reports, {rogue['replayed_tick_dones']} "
      f"tick-dones; the actor refused {actor.get('duplicate', 0)} reports as duplicates")
ok = sum(actor.values()) > 0 and sum(field.values()) > 0 and sum(sensors.values()) > 0 and len(reasons) >= 10
ok = ok and rogue["replayed_reports"] > 0 and rogue["replayed_tick_dones"] > 0 and actor.get("duplicate", 0) > 0
print(f"{len(reasons)} distinct reasons: {sorted(reasons)}")
sys.exit(0 if ok else 1)
PY
sleep 0.5
if pgrep -f -- "--scenario $tmp/" >/dev/null; then fail "a mission process outlived the mission"; fi
echo "ok: rogue"
