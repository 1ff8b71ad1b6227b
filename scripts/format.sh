#!/usr/bin/env bash
# One format for the whole tree: every C++ file git knows, by the repository's .clang-format.
# Usage: scripts/format.sh          rewrites the files that differ
#        scripts/format.sh --check  changes nothing; names each file that differs, exit 1 if any
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang-format > /dev/null || { echo "format: clang-format is missing (scripts/setup.sh --format installs it)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp' '*.cc')
if [[ "${1:-}" == "--check" ]]; then
  bad=0
  for f in "${files[@]}"; do
    if ! clang-format --dry-run -Werror "$f" > /dev/null 2>&1; then
      echo "format: $f differs from .clang-format (scripts/format.sh rewrites it)"
      bad=$((bad + 1))
    fi
  done
  echo "format: ${#files[@]} files, $bad differ ($(clang-format --version | sed 's/.*version //'))"
  ((bad == 0))
else
  clang-format -i "${files[@]}"
  echo "format: ${#files[@]} files formatted"
fi
