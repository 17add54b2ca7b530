# Sourced by scripts/demo and scripts/gallery (and checked by the ctest
# scripts_find_the_binary): where the build puts what they run.
# BUILD_DIR: the build folder (default build/).
BUILD_DIR=${BUILD_DIR:-build}
SHADEDIFF_BIN="$BUILD_DIR/cli/shadediff"
