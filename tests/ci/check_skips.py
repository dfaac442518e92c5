#!/usr/bin/env python3
"""Fails when the test suite skipped a test that should run on this machine (issue 15 item 7).

Reads ctest's JUnit report (deploy/test writes BUILD/ctest-junit.xml) and an allow-list of
`<regex> <reason>` lines (tests/ci/allowed-skips.txt): every skipped test is printed with its
reason; one not matched by the allow-list fails the check. Also fails when a test the machine
can run was never registered (the `require` lines: `require <regex> <why>`), e.g. the Cyclone
interop tests of a build configured before Cyclone was installed.

Usage: check_skips.py JUNIT_XML ALLOWLIST
"""
import re
import sys
import xml.etree.ElementTree as ET


def load_rules(path):
    allowed, required = [], []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split(None, 2)
            target = required if parts[0] == "require" else allowed
            if parts[0] == "require":
                parts = parts[1:]
            if len(parts) < 2:
                sys.exit(f"{path}:{n}: expected '<regex> <reason>' (or 'require <regex> <why>'), got {line!r}")
            try:
                target.append((re.compile(parts[0]), " ".join(parts[1:])))
            except re.error as e:
                sys.exit(f"{path}:{n}: bad regex {parts[0]!r}: {e}")
    return allowed, required


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    try:
        cases = ET.parse(argv[1]).getroot().iter("testcase")
    except (OSError, ET.ParseError) as e:
        sys.exit(f"[skips] cannot read the ctest JUnit report {argv[1]}: {e}")
    allowed, required = load_rules(argv[2])
    names, skipped = [], []
    for case in cases:
        name = case.get("name", "")
        names.append(name)
        if case.get("status") == "notrun" or case.find("skipped") is not None:
            out = (case.findtext("system-out") or "").strip().splitlines()
            why = next((l for l in out if "SKIP" in l.upper()), out[-1] if out else "")
            skipped.append((name, why.strip()[:160]))
    if not names:
        sys.exit(f"[skips] {argv[1]} lists no tests")
    unexpected = []
    for name, why in skipped:
        rule = next((r for r in allowed if r[0].search(name)), None)
        print(f"[skips] skipped {name}: {why}" + (f"  (allowed: {rule[1]})" if rule else "  UNEXPECTED"))
        if rule is None:
            unexpected.append(name)
    missing = [(rx.pattern, why) for rx, why in required if not any(rx.search(n) for n in names)]
    for pattern, why in missing:
        print(f"[skips] never registered: {pattern} ({why})")
    print(f"[skips] {len(names)} tests, {len(skipped)} skipped, {len(unexpected)} unexpected, "
          f"{len(missing)} required but missing")
    return 1 if unexpected or missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
