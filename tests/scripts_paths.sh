#!/usr/bin/env bash
# ctest scripts_find_the_binary: scripts/paths.sh (what scripts/demo and
# scripts/gallery run) names the shadediff binary this build made.
# Usage: scripts_paths.sh SOURCE_DIR BUILD_DIR BINARY
set -euo pipefail
cd "$1"
BUILD_DIR=$2
. scripts/paths.sh
if [ ! "$SHADEDIFF_BIN" -ef "$3" ]; then
    echo "scripts/paths.sh: SHADEDIFF_BIN=$SHADEDIFF_BIN is not the built binary $3" >&2
    exit 1
fi
"$SHADEDIFF_BIN" --version
