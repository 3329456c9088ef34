#!/usr/bin/env bash
# Checks of the tree that CI runs before the tests (.ci/run):
# 1. the repository stands on its own: no file refers to a folder beside the
#    clone, to the team's design notes, or to a path of some machine, and no
#    document speaks of sessions (history lives in CHANGELOG.md and git);
# 2. every C++ file is formatted with the repository's .clang-format.
# Exit status 1 with the offending lines or files.
set -euo pipefail
cd "$(dirname "$0")/.."
status=0

# Patterns are assembled so that this file does not match itself.
dotdot='\.\.'
patterns=(
  "${dotdot}/shared"
  'DESIGN[.]md'
  '/(work|home|root|tmp)/'
  '\b[Ss]ession(s)?\b'
  'scratch (driver|build)'
)
for p in "${patterns[@]}"; do
  if hits=$(git grep -n -I -E "$p" -- . ':!scripts/check_tree.sh'); then
    echo "check_tree: '$p' found (the repository must stand on its own):" >&2
    echo "$hits" >&2
    status=1
  fi
done

if ! command -v clang-format >/dev/null; then
  echo "check_tree: installing clang-format"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends clang-format
fi
mapfile -t sources < <(git ls-files '*.cc' '*.h')
log=$(mktemp)
if ! clang-format --dry-run --Werror "${sources[@]}" 2> "$log"; then
  echo "check_tree: not formatted (clang-format -i FILE fixes it):" >&2
  grep -oE '^[^ :]+:[0-9]+:[0-9]+: (warning|error)' "$log" | cut -d: -f1 | sort -u >&2
  status=1
fi
rm -f "$log"
if [ "$status" -eq 0 ]; then
  echo "check_tree: self-contained, formatted (${#sources[@]} C++ files)"
fi
exit "$status"
