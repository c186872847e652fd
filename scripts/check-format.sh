#!/usr/bin/env bash
# Fails when a C++ file of the repository differs from what clang-format (.clang-format) makes of
# it; `git ls-files '*.cpp' '*.h' | xargs clang-format -i` fixes them. Installs clang-format if
# it is missing (Debian 12: clang-format 14).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || bash scripts/install-deps.sh clang-format
git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror
echo "check-format: all C++ files formatted"
