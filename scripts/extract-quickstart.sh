#!/usr/bin/env bash
# Prints the C++ snippet of the README's quick start: the first ```cpp fenced block after the
# "## Quick start" heading (and before the next "## " heading). Fails if there is none.
# usage: scripts/extract-quickstart.sh [README.md] > quickstart.cpp
set -euo pipefail
readme=${1:-README.md}
awk '
  /^## / { section = ($0 == "## Quick start") }
  section && !inside && /^```cpp[[:space:]]*$/ { inside = 1; found = 1; next }
  inside && /^```[[:space:]]*$/ { exit }
  inside { print }
  END { if (!found) { print "extract-quickstart.sh: no ```cpp block under ## Quick start" > "/dev/stderr"; exit 2 } }
' "$readme"
