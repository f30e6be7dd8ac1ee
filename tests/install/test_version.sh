#!/usr/bin/env bash
# crisp --version prints "crisp VERSION (COMMIT)": the project version and the git commit
# of the sources it was built from (12 hex digits, "-dirty" with uncommitted changes).
# Usage: test_version.sh CRISP_BINARY SOURCE_DIR PROJECT_VERSION
set -euo pipefail
crisp=$1 source=$2 version=$3
line=$("$crisp" --version)
if git -C "$source" rev-parse --git-dir > /dev/null 2>&1; then
  commit=$(git -C "$source" rev-parse --short=12 HEAD)
  [[ $line == "crisp $version ($commit)" || $line == "crisp $version ($commit-dirty)" ]] \
    || { echo "FAIL: '$line', expected 'crisp $version ($commit)'" >&2; exit 1; }
else
  [[ $line == "crisp $version (unknown)" ]] || { echo "FAIL: '$line' outside a git checkout" >&2; exit 1; }
fi
echo "PASS: $line"
