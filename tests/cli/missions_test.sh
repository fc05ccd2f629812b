#!/usr/bin/env bash
# Two missions on one DDS domain at once (docs/PROTOCOL.md, Mission identity): the IPAST
# illustrative and doors missions together, then two copies of the illustrative one, each pair
# started at the same instant on $IPAS_TEST_DOMAIN. Every mission must exit 0 with the record of
# its solo (in-process) run, the two missions of a pair must carry different mission ids, and at
# least one process log of a pair must name the other mission's id as seen on the domain.
#   missions_test.sh IPAS SRC
set -u
ipas="$1"; src="$2"
domain="${IPAS_TEST_DOMAIN:-137}"
tmp="$(mktemp -d)"
trap 'pkill -KILL -f -- "--scenario $tmp/" 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3
# The mission_id of a JSON file (empty when it has none).
mission_of() { "$py" -c 'import json,sys; print(json.load(open(sys.argv[1])).get("mission_id", ""))' "$1"; }

for scen in ipast_illustrative ipast_doors; do
  "$ipas" run "$src/configs/$scen.yaml" --engine inproc --out "$tmp/solo_$scen" --no-plot --quiet > /dev/null ||
    fail "solo in-process run of $scen"
done

# pair NAME SCENARIO_A SCENARIO_B: both at once on one domain.
pair() {
  local name="$1" a="$2" b="$3"
  "$ipas" run "$src/configs/$a.yaml" --domain "$domain" --out "$tmp/${name}_a" --no-plot --quiet \
    > "$tmp/${name}_a.log" 2>&1 &
  local pa=$!
  "$ipas" run "$src/configs/$b.yaml" --domain "$domain" --out "$tmp/${name}_b" --no-plot --quiet \
    > "$tmp/${name}_b.log" 2>&1 &
  local pb=$!
  wait "$pa"; local ra=$?
  wait "$pb"; local rb=$?
  [ "$ra" -eq 0 ] || { cat "$tmp/${name}_a.log"; fail "$name: $a exit $ra beside $b"; }
  [ "$rb" -eq 0 ] || { cat "$tmp/${name}_b.log"; fail "$name: $b exit $rb beside $a"; }
  "$py" "$src/tests/cli/record_compare.py" "$tmp/${name}_a" "$tmp/solo_$a" --ignore engine ||
    fail "$name: $a's record differs from its solo run"
  "$py" "$src/tests/cli/record_compare.py" "$tmp/${name}_b" "$tmp/solo_$b" --ignore engine ||
    fail "$name: $b's record differs from its solo run"
  local ma mb
  ma="$(mission_of "$tmp/${name}_a/summary.json")"; mb="$(mission_of "$tmp/${name}_b/summary.json")"
  [ -n "$ma" ] && [ -n "$mb" ] || fail "$name: a record without a mission id ('$ma', '$mb')"
  [ "$ma" != "$mb" ] || fail "$name: both missions got the id $ma"
  grep -q "mission $ma" "$tmp/${name}_a.log" || { cat "$tmp/${name}_a.log"; fail "$name: the launcher did not print mission $ma"; }
  # The processes' own outputs carry the id too.
  for f in actor.json referee.json; do
    [ "$(mission_of "$tmp/${name}_a/$f")" = "$ma" ] || fail "$name: $f is not of mission $ma"
  done
  # Each mission saw the other's participants on the domain (at least one log says so, naming it).
  local seen=0
  grep -qs "another mission ($mb)" "$tmp/${name}_a"/logs/*.log && seen=1
  grep -qs "another mission ($ma)" "$tmp/${name}_b"/logs/*.log && seen=1
  [ "$seen" -eq 1 ] || { grep -hs "mission" "$tmp/${name}_a"/logs/*.log "$tmp/${name}_b"/logs/*.log; fail "$name: no log says another mission was seen"; }
  # A process reports each other mission once.
  local most
  most="$(for f in "$tmp/${name}_a"/logs/*.log "$tmp/${name}_b"/logs/*.log; do grep -c "another mission (" "$f"; done | sort -n | tail -1)"
  [ "$most" -le 1 ] || fail "$name: a process reported the other mission $most times"
  echo "$name: $a (mission $ma) and $b (mission $mb) on domain $domain: both equal their solo runs"
}

# Refused before anything starts: a malformed id, an id for an in-process run.
"$ipas" run "$src/configs/ipast_illustrative.yaml" --mission 'a b' --out "$tmp/bad" --no-plot > /dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "a malformed --mission: exit $rc, want 2"
"$ipas" run "$src/configs/ipast_illustrative.yaml" --engine inproc --mission m1 --out "$tmp/bad" --no-plot > /dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "--mission with --engine inproc: exit $rc, want 2"
[ ! -e "$tmp/bad" ] || fail "a refused run made a record"

pair different ipast_illustrative ipast_doors
pair copies ipast_illustrative ipast_illustrative
sleep 0.5
if pgrep -f "ipas_(field_sim|actor|sensor_agent) --scenario $tmp" >/dev/null; then fail "a mission process outlived the mission"; fi
echo "ok: two missions on one domain"
