#!/usr/bin/env bash
# The repository stands alone: a user's clone has no notes beside it, so no
# file may point at one. Fails (exit 1) listing every line that names a path
# outside the tree or the notes that lived there; docs/numerics.md and
# docs/paper_notes.md hold what the code relies on from them.
set -euo pipefail
root="$1"
cd "$root"
pattern='\.\./shared|NUMERICS\.md|NOTES\.md|ARCHITECTURE\.md|STYLE\.md'
if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  # Tracked and untracked-but-not-ignored files, as a clone would have them.
  hits=$(git grep -nIE "$pattern" -- . ':!tests/repo/no_outside_references.sh' || true)
  hits+=$(git ls-files -o --exclude-standard -z | xargs -0r grep -nIHE "$pattern" 2>/dev/null || true)
else
  hits=$(grep -rnIE "$pattern" --exclude-dir=build --exclude-dir=.git --exclude=no_outside_references.sh . || true)
fi
if [[ -n "$hits" ]]; then
  echo "files point outside the repository:" >&2
  echo "$hits" >&2
  exit 1
fi
echo "no reference outside the repository"
