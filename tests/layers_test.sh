#!/usr/bin/env bash
# The layer rule holds on the source tree, and the check catches a breach:
# a copy of the tree whose core/ includes a renderer header must fail it, and
# so must one whose app/scene/ room includes a header of the app/jobs/ room
# or whose breach lies in a sub-folder of a layer.
set -euo pipefail
source "$(dirname "$0")/check_breach.sh" check_layers "$1"
breach core/mesh.h '#include "renderer/ray_scene.h"' 'core/mesh.h:[0-9]*: core/ includes renderer/'
breach app/scene/csv_table.h '#include "app/jobs/render_job.h"' 'app/scene/csv_table.h:[0-9]*: app/scene/ includes app/jobs/'
breach fish/deeper/part.h '#include "swim/rig.h"' 'fish/deeper/part.h:1: fish/ includes swim/'
