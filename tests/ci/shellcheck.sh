#!/usr/bin/env bash
# Runs shellcheck (warnings and errors) over every shell script of deploy/, tests/ and .ci/ (found
# by their #! line, so new scripts are covered without a list). Exit 77 without shellcheck.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
command -v shellcheck >/dev/null || { echo "SKIP: shellcheck not installed (deploy/install-deps installs it)"; exit 77; }
scripts=()
while IFS= read -r -d '' f; do
  if head -n1 "$f" | grep -qE '^#!.*\b(ba)?sh\b'; then scripts+=("$f"); fi
done < <(find "$root/deploy" "$root/tests" "$root/.ci" -type f ! -name '*.py' ! -name '*.cpp' ! -name '*.hpp' -print0)
[ ${#scripts[@]} -gt 10 ] || { echo "FAIL: found only ${#scripts[@]} scripts: the search is broken"; exit 1; }
shellcheck -S warning "${scripts[@]}"
echo "PASS: shellcheck, ${#scripts[@]} scripts"
