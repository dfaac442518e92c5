#!/usr/bin/env bash
# systemd-analyze verify on deploy/systemd's units: syntax, known keys, hardening options this
# systemd understands. The gaitcast binaries are not installed here, so ExecStart paths under
# /usr/local/bin are pointed at /bin/true in a temporary copy. Exit 77 (skipped) without systemd.
set -euo pipefail
src="$(cd "$(dirname "$0")/../../deploy/systemd" && pwd)"
command -v systemd-analyze >/dev/null || { echo "SKIP: systemd-analyze not found"; exit 77; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for f in "$src"/*.service "$src"/*.target "$src"/*.path; do
  sed 's|/usr/local/bin/gaitcast-[a-z-]*|/bin/true|' "$f" >"$tmp/$(basename "$f")"
done
out="$(cd "$tmp" && SYSTEMD_LOG_LEVEL=notice systemd-analyze verify ./*.service ./*.target ./*.path 2>&1 || true)"
# Only complaints about our files count (not about the host's own units).
bad="$(grep -F "$tmp" <<<"$out" || true)"
bad="$bad$(grep -E '^gaitcast' <<<"$out" || true)"
if [ -n "$bad" ]; then echo "FAIL:"; echo "$bad"; exit 1; fi
echo "PASS: $(ls "$tmp" | wc -l) units verified"
