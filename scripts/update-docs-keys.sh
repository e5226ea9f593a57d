#!/bin/sh
# Regenerates the key tables of docs/fgo.md from the run-file schema (fgo::fuse_schema) and of
# docs/imu.md from the IMU error model's keys (src/imu/imu_error_yaml.cpp) and of docs/models.md
# from pl.yaml's entry keys (src/gnss/pl_config.cpp):
# the text between the `<!-- BEGIN GENERATED ... -->` / `<!-- END GENERATED ... -->` markers.
# Usage: scripts/update-docs-keys.sh [BUILD_DIR]   (default: build)
set -e
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target test_fgo test_imu test_gnss -j2
PLNAV_UPDATE_DOCS=1 "$build/tests/test_fgo" --gtest_filter='FuseSchema.DocsTablesAreTheGeneratedOnes'
PLNAV_UPDATE_DOCS=1 "$build/tests/test_imu" --gtest_filter='ImuErrorSchema.DocsTableIsTheGeneratedOne'
PLNAV_UPDATE_DOCS=1 "$build/tests/test_gnss" --gtest_filter='PlConfigSchema.DocsTableIsTheGeneratedOne'
git diff --stat -- docs/fgo.md docs/imu.md docs/models.md
