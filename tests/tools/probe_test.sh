#!/bin/sh
# vireo-link probe: exit 0 against a live agent, 1 against a silent port or the wrong key,
# 2 for a bad key file.
set -u
agent=$1
probe=$2
dir=$(mktemp -d)
trap 'kill $pid 2>/dev/null; rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$agent" --gen-key "$dir/k" >/dev/null || fail "gen-key"
"$agent" --gen-key "$dir/wrong" >/dev/null || fail "gen-key"
"$agent" --key "$dir/k" --listen 127.0.0.1:0 2>"$dir/agent.log" &
pid=$!
port=
for _ in $(seq 50); do
  port=$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$dir/agent.log")
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || fail "agent did not start: $(cat "$dir/agent.log")"

"$probe" probe --agent 127.0.0.1:$port --key "$dir/k" --seconds 1.5 >"$dir/ok.txt"
[ $? -eq 0 ] || { cat "$dir/ok.txt"; fail "healthy agent not reported healthy"; }
grep -q HEALTHY "$dir/ok.txt" || fail "no HEALTHY line"

"$probe" probe --agent 127.0.0.1:$port --key "$dir/wrong" --seconds 1 >"$dir/wrong.txt"
[ $? -eq 1 ] || fail "wrong key not reported unhealthy"
grep -q "UNHEALTHY" "$dir/wrong.txt" || fail "no UNHEALTHY line for the wrong key"

"$probe" probe --agent 127.0.0.1:$((port + 1)) --key "$dir/k" --seconds 1 >/dev/null
[ $? -eq 1 ] || fail "silent port not reported unhealthy"

printf 'abc' >"$dir/short" && chmod 600 "$dir/short"
"$probe" probe --agent 127.0.0.1:$port --key "$dir/short" 2>"$dir/err.txt"
[ $? -eq 2 ] || fail "short key file not exit 2"
grep -q "expected 64 hex characters" "$dir/err.txt" || fail "short key message: $(cat "$dir/err.txt")"
echo "probe verdicts as expected"
