#!/bin/sh
# Regenerates the key tables of docs/fgo.md from the run-file schema (fgo::fuse_schema), the
# experiment key table of docs/run.md from the experiment schema (src/exp/experiment_schema.cpp),
# the LS options table of docs/ls.md from the LS schema (ls_schema, plnav/gnss/ls_schema.hpp) and
# the PLAN.yaml key table of docs/plan.md from the planner schema (src/plan/config_schema.cpp):
# the text between the `<!-- BEGIN GENERATED ... -->` / `<!-- END GENERATED ... -->` markers.
# Usage: scripts/update-docs-keys.sh [BUILD_DIR]   (default: build)
set -e
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target test_fgo test_exp test_plan -j2
PLNAV_UPDATE_DOCS=1 "$build/tests/test_fgo" --gtest_filter='FuseSchema.DocsTablesAreTheGeneratedOnes'
PLNAV_UPDATE_DOCS=1 "$build/tests/test_exp" --gtest_filter='ExperimentSchema.DocsTableIsTheGeneratedOne:LsSchema.DocsTableIsTheGeneratedOne'
PLNAV_UPDATE_DOCS=1 "$build/tests/test_plan" --gtest_filter='PlanSchema.DocsTableIsTheGeneratedOne'
git diff --stat -- docs/fgo.md docs/run.md docs/ls.md docs/plan.md
