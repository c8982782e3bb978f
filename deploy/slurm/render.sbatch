#!/bin/bash
# A Slurm job array that renders one shot: each array task renders every
# N-th frame (finray reads SLURM_ARRAY_TASK_ID, _MIN and _COUNT), all into
# one shared folder. Submit from the repository root after `make build`:
#
#   sbatch deploy/slurm/render.sbatch                       # scenes/tuna_swim.json, 8 tasks
#   SCENE=scenes/shot.json OUT=/shared/frames/shot sbatch --array=0-31 deploy/slurm/render.sbatch
#
# FINRAY names the binary when it is not build/app/finray. tests/deploy/
# submits this script to a real one-node Slurm and checks its frames.
#
# A task that fails or is preempted can simply be resubmitted: --skip-existing
# keeps the frames already complete, and the claim of a task that died is
# taken over (after --claim-timeout when it ran on another node).
#SBATCH --job-name=finray
#SBATCH --array=0-7
#SBATCH --cpus-per-task=8
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=finray_%A_%a.log
set -euo pipefail
scene=${SCENE:-scenes/tuna_swim.json}
out=${OUT:-out/$(basename "$scene" .json)}
finray=${FINRAY:-build/app/finray}
exec "$finray" render "$scene" --out "$out" --skip-existing --threads "${SLURM_CPUS_PER_TASK:-0}"
