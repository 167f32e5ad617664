#!/bin/sh
# ./vireo demo's process handling (shared/tools/run_demo.sh) with the real agent and a stand-in
# ground station (a shell that records its pid and waits): closing the ground station stops the
# agent; SIGTERM to the demo stops both; a port already held fails with the agent's own message
# and starts no ground station.
#   demo_test.sh RUN_DEMO AGENT
set -u
run_demo=$1 agent=$2
dir=$(mktemp -d)
holder=""
cleanup() {
  [ -n "$holder" ] && kill "$holder" 2>/dev/null
  pkill -f "$dir/" 2>/dev/null
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$agent" --gen-key "$dir/k" >/dev/null || fail "gen-key"
port=$(( 40000 + $$ % 20000 ))

# The stand-in ground station: records its pid, then waits for $dir/close (the window closing).
cat > "$dir/gs" <<GS
#!/bin/sh
echo \$\$ > "$dir/gs.pid"
while [ ! -f "$dir/close" ]; do sleep 0.1; done
GS
chmod +x "$dir/gs"

agent_running() { pgrep -f -- "--listen 127.0.0.1:$port" >/dev/null; }
wait_until() {  # wait_until SECONDS COMMAND...: 0 once COMMAND succeeds
  n=$(( $1 * 10 )); shift
  while [ $n -gt 0 ]; do "$@" && return 0; sleep 0.1; n=$((n - 1)); done
  return 1
}
gs_started() { [ -f "$dir/gs.pid" ]; }
not() { ! "$@"; }

# 1. Closing the window stops the agent, and the demo exits with the ground station's status.
"$run_demo" "$agent" "$dir/gs" "$dir/k" "$port" > "$dir/1.log" 2>&1 &
demo=$!
wait_until 15 gs_started || fail "1: the ground station did not start: $(cat "$dir/1.log")"
agent_running || fail "1: no agent while the ground station runs"
touch "$dir/close"
wait $demo || fail "1: the demo exited $? after the window closed"
wait_until 5 not agent_running || fail "1: the agent still runs after the window closed"
grep -q "unbound variable" "$dir/1.log" && fail "1: $(grep 'unbound variable' "$dir/1.log")"

# 2. SIGTERM to the demo stops both.
rm -f "$dir/close" "$dir/gs.pid"
"$run_demo" "$agent" "$dir/gs" "$dir/k" "$port" > "$dir/2.log" 2>&1 &
demo=$!
wait_until 15 gs_started || fail "2: the ground station did not start: $(cat "$dir/2.log")"
gs=$(cat "$dir/gs.pid")
kill -TERM $demo
wait $demo
[ $? -eq 143 ] || fail "2: the demo did not exit 143 on SIGTERM"
wait_until 5 not agent_running || fail "2: the agent still runs after SIGTERM"
kill -0 "$gs" 2>/dev/null && fail "2: the ground station still runs after SIGTERM"

# 3. The port is held by another agent: the demo fails with that agent's message, and no ground
#    station starts against the old agent.
rm -f "$dir/gs.pid"
"$agent" --key "$dir/k" --listen "127.0.0.1:$port" 2> "$dir/holder.log" &
holder=$!
wait_until 5 grep -q "listening on" "$dir/holder.log" || fail "3: holder: $(cat "$dir/holder.log")"
"$run_demo" "$agent" "$dir/gs" "$dir/k" "$port" > "$dir/3.log" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "3: the demo exited $rc with the port in use: $(cat "$dir/3.log")"
grep -q "vireo: the agent did not start (exit [1-9][0-9]*): .*[Aa]ddress already in use" "$dir/3.log" \
  || fail "3: no clear message: $(cat "$dir/3.log")"
gs_started && fail "3: a ground station was started against the old agent"
echo "demo: stops with its window, stops on SIGTERM, fails clearly on a held port"
