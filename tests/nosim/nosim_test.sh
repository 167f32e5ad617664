#!/bin/sh
# Checks of the agent built with VIREO_WITH_SIM=OFF (tests/nosim/CMakeLists.txt).
#   nosim_test.sh refuses AGENT   `--source sim` exits 2 naming the build option
#   nosim_test.sh symbols AGENT   no symbol of vireo::sim or vireo::render in the binary
set -eu
check=$1 agent=$2
case $check in
  refuses)
    rc=0
    out=$("$agent" --source sim --no-link --duration 1 2>&1) || rc=$?
    if [ "$rc" -ne 2 ]; then echo "expected exit code 2, got $rc: $out"; exit 1; fi
    case $out in
      *"built without the simulator (VIREO_WITH_SIM=OFF)"*) echo "ok: $out" ;;
      *) echo "the refusal does not name the build option: $out"; exit 1 ;;
    esac
    ;;
  symbols)
    # The simulator's and the renderer's namespaces; a sanity check that the tool sees symbols:
    # the runtime's own must be there.
    syms=$(nm -C "$agent")
    if ! printf '%s\n' "$syms" | grep -q 'vireo::runtime::'; then
      echo "nm shows no vireo::runtime symbol in $agent: cannot check"; exit 1
    fi
    found=$(printf '%s\n' "$syms" | grep -E 'vireo::(sim|render)::' | head -n 5 || true)
    if [ -n "$found" ]; then echo "simulator code in the agent:"; echo "$found"; exit 1; fi
    echo "ok: no vireo::sim or vireo::render symbol"
    ;;
  *) echo "unknown check $check"; exit 2 ;;
esac
