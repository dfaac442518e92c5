#!/usr/bin/env bash
# check_skips.py on hand-made JUnit reports: an allowed skip passes, an unexpected skip or a
# required test that was never registered fails, and so does an unreadable report.
set -euo pipefail
check="$(dirname "$0")/check_skips.py"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
junit() {  # NAME:STATUS ...
  { echo '<testsuite>'
    for t in "$@"; do
      name="${t%%:*}" status="${t##*:}"
      if [ "$status" = notrun ]; then
        echo "<testcase name=\"$name\" status=\"notrun\"><skipped message=\"x\"/><system-out>SKIP: why</system-out></testcase>"
      else
        echo "<testcase name=\"$name\" status=\"run\"/>"
      fi
    done
    echo '</testsuite>'; } > "$tmp/j.xml"
}
printf 'Net\\.NeedsRoot  no root in this container\nrequire ^Must$ must be there\n' > "$tmp/allow.txt"
expect() {  # EXIT_CODE
  local rc=0
  "$check" "$tmp/j.xml" "$tmp/allow.txt" > "$tmp/out" 2>&1 || rc=$?
  if [ "$rc" -ne "$1" ]; then echo "FAIL: expected exit $1, got $rc"; cat "$tmp/out"; exit 1; fi
}
junit Must:run Net.NeedsRoot:notrun Other:run;   expect 0
grep -q "allowed: no root" "$tmp/out"
junit Must:run Other:notrun;                     expect 1
grep -q "skipped Other: SKIP: why  UNEXPECTED" "$tmp/out"
junit Other:run;                                 expect 1
grep -qF "never registered: ^Must\$ (must be there)" "$tmp/out"
echo 'not xml' > "$tmp/j.xml";                   expect 1
echo "PASS: check_skips.py"
