#!/bin/sh
# The full-length POV-Ray measurements of docs/other-renderer.md: the 30 s `manual` flight for the
# omni camera (issue 4) and the 60 s `stereo-survey` flight for the stereo pair (issue 5), each
# recorded by the simulator, re-rendered by POV-Ray, replayed by the agent and scored.
#
#   tests/povray/full_run.sh [BUILD_DIR [OUT_DIR]]
#   JOBS=2 STEREO_SUPERSAMPLE=1 tests/povray/full_run.sh build/release /tmp/pov-full
#
# About 3 min of POV-Ray for the omni flight and 6 min for the stereo one (x4 with
# STEREO_SUPERSAMPLE=2) on two cores.
set -eu
BUILD=${1:-build/release}
OUT=${2:-/tmp/vireo-povray-full}
JOBS=${JOBS:-2}
SS=${STEREO_SUPERSAMPLE:-1}
AGENT="$BUILD/agent/vireo-agent"
SCORE="$BUILD/agent/score/vireo-score"
POVDATA="$BUILD/tests/povray/vireo-povray-dataset"
mkdir -p "$OUT"

measure() {  # name scenario seconds cameras
  rm -rf "$OUT/$1-sim" "$OUT/$1-pov" "$OUT/$1-est"
  "$AGENT" --no-link --source sim --scenario "$2" --duration "$3" --speed max \
           --record-dataset "$OUT/$1-sim" 2> "$OUT/$1-record.log"
  "$POVDATA" --in "$OUT/$1-sim" --out "$OUT/$1-pov" --cameras "$4" --jobs "$JOBS" \
             --stereo-supersample "$SS"
  "$AGENT" --no-link --source "dataset:$OUT/$1-pov" --speed max --estimates "$OUT/$1-est" \
           2> "$OUT/$1-replay.log"
  echo "== $1: $2, $3 s, POV-Ray $4"
  "$SCORE" --dataset "$OUT/$1-pov" --estimates "$OUT/$1-est"
}

measure manual30 manual 30 omni
measure survey60 stereo-survey 60 stereo
