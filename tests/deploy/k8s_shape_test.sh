#!/usr/bin/env bash
# The Kubernetes manifest's shape (no Kubernetes schema validator is packaged
# in Debian 12): an Indexed batch/v1 Job whose FINRAY_SHARD_COUNT equals its
# completions, running finray render with --skip-existing on a scene of the
# repository, its output on the shared volume it mounts.
# Usage: k8s_shape_test.sh SOURCE_DIR
set -euo pipefail
f=$1/deploy/k8s/render-job.yaml
fail() { echo "FAIL: $f: $*"; exit 1; }
field() { sed -n "s/^ *$1: *\"\{0,1\}\([^\" #]*\)\"\{0,1\}.*/\1/p" "$f" | head -1; }
[ "$(field apiVersion)" = batch/v1 ] || fail "apiVersion is not batch/v1"
[ "$(field kind)" = Job ] || fail "kind is not Job"
[ "$(field completionMode)" = Indexed ] || fail "completionMode is not Indexed"
completions=$(field completions)
shards=$(grep -A1 'name: FINRAY_SHARD_COUNT' "$f" | sed -n 's/.*value: *"\([0-9]*\)".*/\1/p')
[ -n "$completions" ] && [ "$completions" = "$shards" ] || fail "FINRAY_SHARD_COUNT ($shards) is not completions ($completions)"
[ "$(field parallelism)" -le "$completions" ] || fail "parallelism exceeds completions"
[ "$(field restartPolicy)" = Never ] || fail "restartPolicy is not Never"
command=$(sed -n '/command:/,/env:/p' "$f" | sed -n 's/^ *- *//p' | tr '\n' ' ')
case "$command" in *"finray render "*) ;; *) fail "the command is not finray render: $command" ;; esac
case "$command" in *--skip-existing*) ;; *) fail "the command lacks --skip-existing" ;; esac
scene=$(echo "$command" | awk '{print $3}')
[ -f "$1/$scene" ] || fail "the scene $scene is not in the repository"
out=$(echo "$command" | sed -n 's/.*--out \([^ ]*\).*/\1/p')
mount=$(field mountPath)
case "$out" in "$mount"/*) ;; *) fail "the output $out is not on the mounted volume $mount" ;; esac
echo "ok: an Indexed Job of $completions pods rendering $scene into $out"
