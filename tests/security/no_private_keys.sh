#!/usr/bin/env bash
# Fails when private key material is in the repository: tracked files, and untracked files that
# are not ignored (what `git add -A` would commit next), except under the one folder for
# clearly marked test keys, tests/security/test-keys/ (there is none today: the DDS Security
# test PKI is generated at test time by deploy/security/make-test-pki, into the build folder).
# Looks for PEM/OpenSSH/PGP private key blocks in any file, and for key-store file names.
#
# Usage: no_private_keys.sh [REPO_ROOT]     check (default: this checkout)
#        no_private_keys.sh --self-test     plant keys in a scratch repository, expect refusals
set -euo pipefail

allowed="tests/security/test-keys/"
# Split so this script does not match itself.
begin='-----BEGIN'
pem_pattern="${begin}"' ([A-Z0-9]+ )*PRIVATE KEY( BLOCK)?-----'
name_pattern='(^|/)(id_(rsa|dsa|ecdsa|ed25519)|[^/]*\.(p12|pfx|jks|keystore|ppk))$'

check() {
  local root="$1" found=0 f
  cd "$root"
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    # Tracked files, then with --untracked also files not yet added (but not ignored ones:
    # build folders, test-pki/). Two runs: --untracked skips tracked files that match .gitignore.
    while IFS= read -r f; do
      [[ "$f" == "$allowed"* ]] && continue
      echo "no_private_keys: private key block in $f"
      found=1
    done < <({ git grep -l -E -e "$pem_pattern" -- . || true
               git grep --untracked -l -E -e "$pem_pattern" -- . || true; } | sort -u)
    while IFS= read -r f; do
      [[ "$f" == "$allowed"* ]] && continue
      echo "no_private_keys: key store file $f"
      found=1
    done < <(git ls-files --cached --others --exclude-standard | grep -E "$name_pattern" || true)
  else  # a source tarball: every file outside build folders
    while IFS= read -r f; do
      f="${f#./}"
      [[ "$f" == "$allowed"* ]] && continue
      if [[ "$f" =~ $name_pattern ]] || grep -qaE -e "$pem_pattern" "$f"; then
        echo "no_private_keys: private key material in $f"
        found=1
      fi
    done < <(find . -path './build*' -prune -o -path ./.git -prune -o -type f -print)
  fi
  if [[ $found -ne 0 ]]; then
    echo "no_private_keys: FAILED: remove the key(s), or move test-only keys to $allowed, with a README saying what they are for"
    return 1
  fi
  echo "no_private_keys: ok (no private keys outside $allowed)"
}

self_test() {
  local scratch
  scratch="$(mktemp -d)"
  trap 'rm -rf "$scratch"' RETURN
  git -C "$scratch" init -q
  printf 'build*/\n' > "$scratch/.gitignore"
  printf 'harmless\n' > "$scratch/README.md"
  check "$scratch" >/dev/null || { echo "self-test: a clean repository was refused"; return 1; }
  mkdir -p "$scratch/deploy" "$scratch/build-x" "$scratch/$allowed"
  printf '%s RSA PRIVATE KEY-----\nMIIB\n' "$begin" > "$scratch/build-x/ignored.pem"
  printf '%s PRIVATE KEY-----\nMIIE\n' "$begin" > "$scratch/$allowed/ca.key.pem"
  check "$scratch" >/dev/null || { echo "self-test: ignored or allowed test keys were refused"; return 1; }
  printf 'x\n%s OPENSSH PRIVATE KEY-----\nb3Bl\n' "$begin" > "$scratch/deploy/notes.txt"
  if out="$(check "$scratch")"; then echo "self-test: an untracked key was not found"; return 1; fi
  [[ "$out" == *"deploy/notes.txt"* ]] || { echo "self-test: the message does not name the file: $out"; return 1; }
  rm "$scratch/deploy/notes.txt"
  printf '%s ENCRYPTED PRIVATE KEY-----\n' "$begin" > "$scratch/build-x/forced.pem"
  git -C "$scratch" add -f build-x/forced.pem   # force-added despite .gitignore: tracked now
  if check "$scratch" >/dev/null; then echo "self-test: a force-added key was not found"; return 1; fi
  git -C "$scratch" rm -q --cached build-x/forced.pem
  touch "$scratch/deploy/id_ed25519"
  if check "$scratch" >/dev/null; then echo "self-test: a key file name was not found"; return 1; fi
  echo "no_private_keys: self-test ok"
}

if [[ "${1:-}" == "--self-test" ]]; then
  self_test
else
  check "${1:-$(cd "$(dirname "$0")/../.." && pwd)}"
fi
