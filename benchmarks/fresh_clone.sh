#!/usr/bin/env bash
# benchmarks/fresh_clone.sh LOG COMMAND...: time COMMAND in a fresh clone of this checkout's HEAD
# (nothing installed: the README's commands set up .venv from nothing), its output to LOG (each
# line after the seconds since the start), then delete the clone whatever happened. A clone with
# its two environments is ~3 GB: kept clones filled this machine's disk once, and the next CI run
# failed installing.
#   benchmarks/fresh_clone.sh ci.log env CI=true bash .ci/run
#   benchmarks/fresh_clone.sh demo.log make demo
set -uo pipefail
[ $# -ge 2 ] || { echo "usage: $0 LOG COMMAND..." >&2; exit 2; }
log=$(realpath -m "$1"); shift
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
clone=$(mktemp -d)
trap 'rm -rf "$clone"' EXIT
git clone -q "$repo" "$clone"
cd "$clone"
export MUJOCO_GL=${MUJOCO_GL:-egl}
echo "$(git rev-parse --short HEAD) in $clone: $*" > "$log"
start=$(date +%s)
# each output line after the seconds since the start, so the log shows where the time went
"$@" 2>&1 | while IFS= read -r line; do
  printf '%4d %s\n' "$(( $(date +%s) - start ))" "$line"
done >> "$log"
status=${PIPESTATUS[0]}
echo "exit $status after $(( $(date +%s) - start )) s" | tee -a "$log"
exit $status
