#!/usr/bin/env bash
# Fails (and lists the files) when a tracked C++ file does not follow .clang-format.
# One clang-format per core, 32 files per call: its diagnostics name each file that differs
# ("<file>:<line>:<col>: error: code should be clang-formatted").
set -euo pipefail
cd "$(dirname "$0")/.."
files() { git ls-files '*.cpp' '*.hpp' 2>/dev/null || find src include apps tests bench fuzz -name '*.[ch]pp'; }
if ! out="$(files | xargs -P "$(nproc)" -n 32 clang-format --dry-run --Werror 2>&1)"; then
  printf 'not clang-formatted (run clang-format -i on them):\n' >&2
  list="$(printf '%s\n' "$out" | grep -E '^[^ ]+:[0-9]+:[0-9]+: error' | cut -d: -f1 | sort -u)"
  # No file named: clang-format failed otherwise (an unreadable file, say); show what it said.
  if [ -z "$list" ]; then list="$(printf '%s\n' "$out" | head -5)"; fi
  printf '%s\n' "$list" | sed 's/^/  /' >&2
  exit 1
fi
echo "clang-format: all files follow .clang-format"
