#!/usr/bin/env bash
# The demo's two processes, started and stopped together (./vireo demo; tests/tools/demo_test.sh):
#   run_demo.sh AGENT GROUNDSTATION KEY PORT [AGENT ARGS...]
# The agent starts first. If it does not say "listening on" within 10 s, or exits (a port in use,
# a bad option), the demo fails with the agent's own message and the ground station is not
# started. Closing the ground station's window, Ctrl+C or SIGTERM stops both.
set -uo pipefail

agent=$1 groundstation=$2 key=$3 port=$4
shift 4

agent_pid=""
gs_pid=""
log=$(mktemp)

stop_both() {
  trap - EXIT INT TERM
  for pid in $gs_pid $agent_pid; do kill "$pid" 2>/dev/null || true; done
  for pid in $gs_pid $agent_pid; do wait "$pid" 2>/dev/null || true; done
  rm -f "$log"
}
# Globals, not locals: the EXIT trap runs after any function has returned.
trap stop_both EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# The agent's messages still reach the terminal; a copy tells us when it is listening.
"$agent" --key "$key" --listen "127.0.0.1:$port" "$@" 2> >(tee "$log" >&2) &
agent_pid=$!
for _ in $(seq 100); do
  grep -q "listening on" "$log" && break
  if ! kill -0 "$agent_pid" 2>/dev/null; then
    wait "$agent_pid"
    rc=$?
    agent_pid=""
    sleep 0.2  # let tee flush the agent's last lines
    echo "vireo: the agent did not start (exit $rc): $(grep -v '^$' "$log" | tail -n 1)" >&2
    exit 1
  fi
  sleep 0.1
done
grep -q "listening on" "$log" || { echo "vireo: the agent did not start listening within 10 s" >&2; exit 1; }

"$groundstation" --agent "127.0.0.1:$port" --key "$key" &
gs_pid=$!
wait "$gs_pid"
rc=$?
gs_pid=""
exit "$rc"
