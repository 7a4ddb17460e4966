#!/usr/bin/env bash
# Checks that every C++ file of the project is formatted by clang-format-14 with .clang-format
# (lists the files that are not; exit status 1 if any). Build directories are not searched.
# usage: scripts/check-format.sh          (to format instead: add -i, see CONTRIBUTING.md)
set -euo pipefail
cd "$(dirname "$0")/.."
format=${CLANG_FORMAT:-clang-format-14}
command -v "$format" >/dev/null || { echo "check-format.sh: $format not found (apt-get install clang-format)" >&2; exit 2; }
# The tracked C++ sources and headers (git ls-files skips build trees and untracked files);
# outside a git checkout, every such file not under a build*/ directory.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc')
else
  mapfile -t files < <(find . -path './build*' -prune -o -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \) -print)
fi
bad=()
for f in "${files[@]}"; do
  "$format" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not formatted: %s\n' "${bad[@]}" >&2
  echo "check-format.sh: ${#bad[@]} of ${#files[@]} files need $format -i (see CONTRIBUTING.md)" >&2
  exit 1
fi
echo "check-format.sh: ${#files[@]} files formatted"
