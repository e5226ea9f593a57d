#!/bin/sh
# Regenerates the key tables of docs/fgo.md (the run-file schema, fgo::fuse_schema) and of
# docs/plan.md (the PLAN.yaml schema, plan::plan_schema): the text between the
# `<!-- BEGIN GENERATED ... -->` / `<!-- END GENERATED ... -->` markers.
# Usage: scripts/update-docs-keys.sh [BUILD_DIR]   (default: build)
set -e
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target test_fgo test_plan -j2
PLNAV_UPDATE_DOCS=1 "$build/tests/test_fgo" --gtest_filter='FuseSchema.DocsTablesAreTheGeneratedOnes'
PLNAV_UPDATE_DOCS=1 "$build/tests/test_plan" --gtest_filter='PlanSchema.DocsTableIsTheGeneratedOne'
git diff --stat -- docs/fgo.md docs/plan.md
