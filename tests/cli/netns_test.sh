#!/usr/bin/env bash
# Several hosts on one machine (docs/PROTOCOL.md, Deployment): three network namespaces a, b, c
# joined by veth pairs to a Linux bridge (in a fourth namespace, the "switch"; addresses only inside
# the namespaces, 10.77.0.0/24), `ipas launch --host X` in each, and the record of host a
# (field_sim + actor) must equal the in-process run of the same scenario.
#   multicast: simple discovery over SPDP multicast (multicast route on every host).
#   server:    a Fast DDS Discovery Server on host a; multicast is off on every host's interface
#              and there is no multicast route. A packet counter on the switch proves that no
#              UDP multicast frame crossed it (and the multicast variant proves it counts them).
# Usage: netns_test.sh IPAS_BINARY SOURCE_DIR multicast|server
# Exit 77 (CTest SKIP_RETURN_CODE) only when network namespaces cannot be created.
set -u
ipas="$1"; src="$2"; variant="$3"
py=/usr/bin/python3
domain="${IPAS_TEST_DOMAIN:-120}"
ds_port="${IPAS_TEST_DS_PORT:-11960}"
bound=90  # seconds for the whole distributed mission
p="ipt$$"   # namespace prefix: unique per test run
hosts=(a b c)
tmp="$(mktemp -d)"
launch_pids=()
sniffer=""
# The /dev/shm files the mission processes have open or mapped, watched while they run (/dev/shm
# and /proc are shared by all namespaces; other tests' missions may run meanwhile: only ours are
# judged at the end, tests/cli/shm_check.py).
SHM_WATCH_PATTERN="--scenario $tmp/" "$py" "$src/tests/cli/shm_check.py" watch "$tmp/shm_seen" &
watcher=$!
shm_check() {
  kill "$watcher" 2>/dev/null; wait "$watcher" 2>/dev/null
  [ -s "$tmp/shm_seen" ] || fail "no shared-memory file of the mission was seen (is the watch broken?)"
  "$py" "$src/tests/cli/shm_check.py" check "$tmp/shm_seen" || fail "shared-memory files left behind"
}

cleanup() {
  local pid ns
  kill "$watcher" 2>/dev/null
  for pid in "${launch_pids[@]}" $sniffer; do kill -TERM "$pid" 2>/dev/null; done
  # A launcher stops its children (their signal, then SIGTERM, then SIGKILL, 3 s apart).
  for _ in $(seq 100); do
    local alive=0
    for pid in "${launch_pids[@]}" $sniffer; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for ns in "${hosts[@]/#/$p}" "${p}sw"; do
    # Anything still running inside our namespaces is ours.
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() { echo "FAIL: $*"; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }

case "$variant" in multicast|server|local_server|pair) ;; *) fail "unknown variant $variant" ;; esac
# pair: the server variant at scale: 24 sensors over the three hosts and a redundant pair of
# discovery servers (server 0 on host a, server 1 on host b), server 0 SIGKILLed as soon as it
# listens, while the clients are still discovering: the mission must complete through server 1.
mode="$variant"; [ "$variant" = pair ] && mode=server

if [ "$variant" = local_server ]; then
  # `ipas run --engine dist` with deployment.discovery: server: every process here, clients of a
  # private discovery server on 127.0.0.1 at a free port. And `ipas launch` refusals.
  command -v fast-discovery-server >/dev/null || fail "fast-discovery-server (Debian fastdds-tools) is not installed"
  scen="$tmp/ipast_ds.yaml"
  cp "$src/configs/ipast_illustrative.yaml" "$scen"
  printf 'deployment:\n  discovery: server\n  server: {host: a, address: 10.77.0.1, port: 11811}\n  hosts:\n    a: {processes: [field_sim, actor]}\n    b: {processes: [sensor 0, sensor 1]}\n' >> "$scen"
  "$ipas" run "$scen" --engine dist --domain "$domain" --out "$tmp/d" --no-plot --quiet > "$tmp/d.log" 2>&1 ||
    { cat "$tmp/d.log"; fail "distributed run with a local discovery server"; }
  "$ipas" run "$scen" --engine inproc --out "$tmp/i" --no-plot --quiet > /dev/null || fail "in-process run"
  "$py" "$src/tests/cli/record_compare.py" "$tmp/d" "$tmp/i" --ignore engine || fail "records differ"
  grep -q "discovery server (fast-discovery-server -i 0) listening on 127.0.0.1:" "$tmp/d.log" ||
    { cat "$tmp/d.log"; fail "no local discovery server"; }
  grep -q "Server is running" "$tmp/d/discovery_server.log" || fail "no discovery server log"
  grep -q "Server shut down" "$tmp/d/discovery_server.log" || fail "the discovery server was not shut down cleanly"
  grep -q "^  discovery: server" "$tmp/d/scenario.yaml" || fail "the resolved scenario lost the deployment"
  # Refusals: exit 2, a message naming the problem, nothing started.
  out="$("$ipas" launch --host z "$scen" --out "$tmp/z" 2>&1)"; rc=$?
  [ "$rc" -eq 2 ] || fail "unknown host: exit $rc"
  [ "$out" = "ipas: error: --host: must be one of the deployment hosts (a | b), got 'z'" ] || fail "message: $out"
  [ ! -e "$tmp/z" ] || fail "a refused launch made a directory"
  out="$("$ipas" launch --host a "$src/configs/ipast_illustrative.yaml" 2>&1)"; rc=$?
  [ "$rc" -eq 2 ] || fail "no deployment: exit $rc"
  [ "$out" = "ipas: error: --host a: the scenario 'ipast_illustrative' has no deployment section" ] || fail "message: $out"
  sed 's/port: 11811/port: 0/' "$scen" > "$tmp/bad.yaml"
  out="$("$ipas" launch --host a "$tmp/bad.yaml" 2>&1)"; rc=$?
  [ "$rc" -eq 2 ] || fail "bad port: exit $rc"
  case "$out" in *"deployment.server.port: must be an integer in [1, 65535], got 0"*) ;; *) fail "message: $out" ;; esac
  sleep 0.3
  port="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$tmp/d.log")"
  ! pgrep -f "fast-discovery-server -i 0 -l 127.0.0.1 -p $port\$" >/dev/null || fail "the discovery server outlived the run"
  ! pgrep -f "ipas_(field_sim|actor|sensor_agent) --scenario $tmp" >/dev/null || fail "a mission process outlived the mission"
  shm_check
  echo "ok: $variant"
  exit 0
fi
command -v ip >/dev/null || skip "no 'ip' program (iproute2): cannot create network namespaces"
ip netns add "${p}sw" 2>"$tmp/netns.err" ||
  skip "cannot create network namespaces here ($(head -1 "$tmp/netns.err")); needs root or CAP_SYS_ADMIN + CAP_NET_ADMIN"
if [ "$mode" = server ]; then
  command -v fast-discovery-server >/dev/null || fail "fast-discovery-server (Debian fastdds-tools) is not installed"
fi

# --- the network ---------------------------------------------------------------------------
net() { "$@" 2>"$tmp/net.err" || fail "network set-up: $* ($(cat "$tmp/net.err"))"; }
net ip netns exec "${p}sw" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
net ip -n "${p}sw" link set lo up
net ip -n "${p}sw" link add br0 type bridge
net ip -n "${p}sw" link set br0 up
i=1
for h in "${hosts[@]}"; do
  ns="$p$h"
  net ip netns add "$ns"
  # IPv4 only, so the only multicast would be DDS's (IPv6 sends neighbour discovery multicast).
  net ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
  net ip -n "$ns" link set lo up
  net ip -n "${p}sw" link add "p$h" type veth peer name eth0 netns "$ns"
  net ip -n "${p}sw" link set "p$h" master br0 up
  net ip -n "$ns" addr add "10.77.0.$i/24" dev eth0
  if [ "$mode" = server ]; then
    net ip -n "$ns" link set eth0 multicast off
  fi
  net ip -n "$ns" link set eth0 up
  if [ "$variant" = multicast ]; then
    net ip -n "$ns" route add 224.0.0.0/4 dev eth0
  fi
  i=$((i + 1))
done
if [ "$mode" = server ]; then
  # No multicast can leave a host: there is no route for it.
  out="$(ip netns exec "${p}b" "$py" -c "
import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
try:
    s.sendto(b'x', ('239.255.0.1', 7400)); print('sent')
except OSError as e:
    print('refused', e.errno)" 2>&1)"
  case "$out" in refused*) ;; *) fail "multicast is not off on host b: $out" ;; esac
fi

# --- a packet counter on the switch: UDP multicast frames entering its ports ------------------
cat > "$tmp/sniff.py" <<'EOF'
import signal, socket, sys
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))
s.settimeout(0.2)
mcast = ucast = 0
stop = False
def on_term(*_):
    global stop
    stop = True
signal.signal(signal.SIGTERM, on_term)
open(sys.argv[1] + ".ready", "w").close()
while not stop:
    try:
        frame, addr = s.recvfrom(65535)
    except (socket.timeout, InterruptedError):
        continue
    ifname, proto, pkttype = addr[0], addr[1], addr[2]
    if pkttype == socket.PACKET_OUTGOING or proto != 0x0800 or ifname == "br0" or len(frame) < 34:
        continue
    if frame[23] != 17:  # IPv4 protocol field: UDP only (not IGMP)
        continue
    if frame[0] & 1 and frame[:6] != b"\xff" * 6:
        mcast += 1
    else:
        ucast += 1
with open(sys.argv[1], "w") as f:
    f.write(f"{mcast} {ucast}\n")
EOF
ip netns exec "${p}sw" "$py" "$tmp/sniff.py" "$tmp/frames" &
sniffer=$!
for _ in $(seq 50); do [ -e "$tmp/frames.ready" ] && break; sleep 0.1; done
[ -e "$tmp/frames.ready" ] || fail "the packet counter did not start"

# --- the scenario: the illustrative IPAST mission on three hosts ------------------------------
scen="$tmp/ipast_3hosts.yaml"
if [ "$variant" = pair ]; then
  sed -e 's/^  n_s: 2$/  n_s: 24/' "$src/configs/ipast_illustrative.yaml" > "$scen"
  list() { local from="$1" to="$2" out="" k; for k in $(seq "$from" "$to"); do out="$out, sensor $k"; done; echo "${out#, }"; }
  {
    echo "deployment:"
    echo "  discovery: server"
    echo "  domain: $domain"
    echo "  server:"
    echo "    - {host: a, address: 10.77.0.1, port: $ds_port}"
    echo "    - {host: b, address: 10.77.0.2, port: $((ds_port + 1))}"
    echo "  hosts:"
    echo "    a: {processes: [field_sim, actor, $(list 0 7)]}"
    echo "    b: {processes: [$(list 8 15)]}"
    echo "    c: {processes: [$(list 16 23)]}"
  } >> "$scen"
else
  cp "$src/configs/ipast_illustrative.yaml" "$scen"
  {
    echo "deployment:"
    echo "  discovery: $variant"
    echo "  domain: $domain"
    [ "$variant" = server ] && echo "  server: {host: a, address: 10.77.0.1, port: $ds_port}"
    echo "  hosts:"
    echo "    a: {processes: [field_sim, actor]}"
    echo "    b: {processes: [sensor 0]}"
    echo "    c: {processes: [sensor 1]}"
  } >> "$scen"
fi
"$ipas" validate "$scen" >/dev/null || fail "the generated deployment is refused"

"$ipas" run "$scen" --engine inproc --out "$tmp/inproc" --no-plot --quiet > "$tmp/inproc.log" 2>&1 ||
  { cat "$tmp/inproc.log"; fail "in-process run"; }

# --- one `ipas launch --host` per namespace ---------------------------------------------------
t0=$(date +%s.%N)
for h in c b a; do   # the record host last: the others wait for it
  # Every host is given the same mission id (docs/PROTOCOL.md, Mission identity).
  ip netns exec "$p$h" "$ipas" launch --host "$h" "$scen" --out "$tmp/host_$h" --no-plot --quiet \
    --mission "deploy_$variant" --timeout "$bound" > "$tmp/launch_$h.log" 2>&1 &
  launch_pids+=($!)
done
declare -A rc
if [ "$variant" = pair ]; then
  # Server 0 dies as soon as it listens: discovery has to go through server 1 alone.
  for _ in $(seq 300); do
    grep -q "fast-discovery-server -i 0) listening" "$tmp/launch_a.log" 2>/dev/null && break
    sleep 0.02
  done
  pkill -KILL -f "fast-discovery-server -i 0 -l 10.77.0.1 -p $ds_port" ||
    fail "discovery server 0 was not running to be killed"
  echo "discovery server 0 killed at $(date +%T.%N)"
fi
deadline=$(( $(date +%s) + bound + 15 ))
for idx in "${!launch_pids[@]}"; do
  pid=${launch_pids[$idx]}
  while kill -0 "$pid" 2>/dev/null && [ "$(date +%s)" -lt "$deadline" ]; do sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then rc[$idx]=timeout; else wait "$pid"; rc[$idx]=$?; fi
done
t1=$(date +%s.%N)
kill -TERM "$sniffer" 2>/dev/null; wait "$sniffer" 2>/dev/null; sniffer=""
ok=1
for idx in "${!launch_pids[@]}"; do
  h=$(echo c b a | cut -d' ' -f$((idx + 1)))
  if [ "${rc[$idx]}" != 0 ]; then
    ok=0
    echo "--- host $h: exit ${rc[$idx]}"; cat "$tmp/launch_$h.log"
  fi
done
[ "$ok" -eq 1 ] || fail "a host's launch failed"
printf 'three hosts (%s discovery): mission in %.2f s wall\n' "$variant" "$(echo "$t1 - $t0" | bc 2>/dev/null || echo 0)"

# --- the record of host a is the in-process one ------------------------------------------------
"$py" "$src/tests/cli/record_compare.py" "$tmp/host_a" "$tmp/inproc" --ignore engine ||
  fail "the three-host record differs from the in-process one"
grep -q '"engine": "dist"' "$tmp/host_a/summary.json" || fail "not a distributed record"
grep -q "\"mission_id\": \"deploy_$variant\"" "$tmp/host_a/summary.json" || fail "the record lacks the mission id deploy_$variant"
cmp -s "$tmp/host_a/timeline.csv" "$tmp/inproc/timeline.csv" || fail "timelines differ"
for h in b c; do
  grep -q "all done" "$tmp/launch_$h.log" || { cat "$tmp/launch_$h.log"; fail "host $h did not report its processes done"; }
  [ ! -e "$tmp/host_$h/summary.json" ] || fail "host $h wrote a record it does not own"
done

# --- discovery really went the chosen way -------------------------------------------------------
read -r mcast ucast < "$tmp/frames" || fail "no packet count"
echo "switch: $mcast UDP multicast frames, $ucast UDP unicast frames"
[ "$ucast" -gt 0 ] || fail "no UDP traffic crossed the switch: the hosts did not talk over the network"
if [ "$mode" = multicast ]; then
  [ "$mcast" -gt 0 ] || fail "no multicast frame crossed the switch with multicast discovery"
else
  [ "$mcast" -eq 0 ] || fail "$mcast multicast frames crossed the switch with multicast off"
  grep -q "discovery server (fast-discovery-server -i 0) listening on 10.77.0.1:$ds_port" "$tmp/launch_a.log" ||
    { cat "$tmp/launch_a.log"; fail "host a did not start the discovery server"; }
  grep -q "Server is running" "$tmp/host_a/discovery_server.log" || fail "no discovery server log"
  if [ "$variant" = pair ]; then
    grep -q "discovery server (fast-discovery-server -i 1) listening on 10.77.0.2:$((ds_port + 1))" "$tmp/launch_b.log" ||
      { cat "$tmp/launch_b.log"; fail "host b did not start discovery server 1"; }
    grep -q "Server is running" "$tmp/host_b/discovery_server_1.log" || fail "no log of discovery server 1"
  fi
fi

# --- control: with multicast off, multicast discovery cannot find the other hosts --------------
if [ "$variant" = server ]; then
  sed -e 's/^  discovery: server$/  discovery: multicast/' -e '/^  server: /d' "$scen" > "$tmp/control.yaml"
  # The processes give up by themselves (--wait 2: exit 3, participants deleted), nothing is killed.
  ip netns exec "${p}b" "$ipas" launch --host b "$tmp/control.yaml" --out "$tmp/control_b" \
    --wait 2 --timeout 30 > "$tmp/control_b.log" 2>&1 &
  cb=$!; launch_pids+=($cb)
  ip netns exec "${p}a" "$ipas" launch --host a "$tmp/control.yaml" --out "$tmp/control_a" \
    --no-plot --quiet --wait 2 --timeout 30 > "$tmp/control_a.log" 2>&1
  crc=$?
  wait "$cb"; cbrc=$?
  [ "$crc" -ne 0 ] && [ "$cbrc" -ne 0 ] ||
    { cat "$tmp/control_a.log" "$tmp/control_b.log"; fail "multicast discovery worked with multicast off (exit $crc, $cbrc): the server variant proves nothing"; }
  # The processes log (spdlog) into the record's logs/.
  cat "$tmp"/control_a/logs/*.log > "$tmp/control_a_processes.log" 2>/dev/null
  grep -q "did not subscribe in time" "$tmp/control_a_processes.log" || { cat "$tmp/control_a.log" "$tmp/control_a_processes.log"; fail "control: unexpected failure"; }
  echo "control: multicast discovery with multicast off fails as it must (host a exit $crc, host b exit $cbrc)"
fi

# --- control: with one server, its death at the start leaves the clients nobody to discover by -
if [ "$variant" = pair ]; then
  awk '/^  server:$/ {print "  server: {host: a, address: 10.77.0.1, port: '"$ds_port"'}"; skip=2; next}
       skip > 0 {skip--; next} {print}' "$scen" > "$tmp/control.yaml"
  grep -q "^  server: {host: a" "$tmp/control.yaml" || fail "control scenario not made"
  cpids=()
  for h in c b a; do
    ip netns exec "$p$h" "$ipas" launch --host "$h" "$tmp/control.yaml" --out "$tmp/control_$h" \
      --mission control --no-plot --quiet --wait 10 --timeout 60 > "$tmp/control_$h.log" 2>&1 &
    cpids+=($!); launch_pids+=($!)
  done
  for _ in $(seq 300); do
    grep -q "fast-discovery-server -i 0) listening" "$tmp/control_a.log" 2>/dev/null && break
    sleep 0.02
  done
  pkill -KILL -f "fast-discovery-server -i 0 -l 10.77.0.1 -p $ds_port" || fail "control: no server to kill"
  crcs=""
  for pid in "${cpids[@]}"; do wait "$pid"; crcs="$crcs $?"; done
  case "$crcs" in *" 0"*) cat "$tmp"/control_*.log; fail "control: a host's mission succeeded with its only server dead (exits:$crcs): the pair variant proves nothing" ;; esac
  cat "$tmp"/control_a/logs/*.log > "$tmp/control_a_processes.log" 2>/dev/null
  grep -q "did not subscribe in time" "$tmp/control_a_processes.log" || { cat "$tmp/control_a.log"; fail "control: unexpected failure"; }
  echo "control: with its only server dead the mission cannot discover (exits:$crcs)"
fi

# --- hygiene ----------------------------------------------------------------------------------
for h in "${hosts[@]}"; do
  left="$(ip netns pids "$p$h" 2>/dev/null)"
  [ -z "$left" ] || fail "processes left in namespace $h: $(ps -o pid=,args= -p $left | tr '\n' ';')"
done
shm_check
echo "ok: netns_$variant"
