#!/usr/bin/env bash
# Checks that every tracked C++ source (git ls-files '*.cpp' '*.hpp') is formatted as the
# repository's .clang-format asks (written for clang-format 14). Changes no file.
# Prints the files that are not formatted and exits 1 if there are any, 0 if all are;
# exits 2 when it cannot check (clang-format missing, not a git checkout, clang-format failing).
# Usage: tools/scripts/check_format.sh   (from any directory; CLANG_FORMAT=/path/to/clang-format-14 to pick the binary)
set -euo pipefail
cd "$(dirname "$0")/../.."

clang_format=${CLANG_FORMAT:-clang-format}
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "check_format: error: '$clang_format' not found. Install clang-format 14 (Debian/Ubuntu: apt-get install clang-format)" >&2
  echo "check_format: or set CLANG_FORMAT to its path." >&2
  exit 2
fi
version=$("$clang_format" --version 2>/dev/null || true)
if [[ ! "$version" =~ version\ 14\. ]]; then
  echo "check_format: warning: .clang-format is written for clang-format 14; '$clang_format' is: ${version:-unknown version}" >&2
  echo "check_format: warning: other versions may format some lines differently." >&2
fi
if [[ ! -f .clang-format ]]; then
  echo "check_format: error: no .clang-format in the repository root ($PWD)" >&2
  exit 2
fi
if ! files_list=$(git ls-files -- '*.cpp' '*.hpp' 2>/dev/null); then
  echo "check_format: error: $PWD is not a git checkout (the sources to check come from git ls-files)" >&2
  exit 2
fi
mapfile -t files <<<"$files_list"

checked=0
unformatted=()
for f in "${files[@]}"; do
  [[ -n "$f" && -f "$f" ]] || continue  # tracked but deleted in the working tree
  checked=$((checked + 1))
  # --dry-run --Werror: exit status non-zero when formatting would change the file.
  if ! "$clang_format" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    # Either a formatting difference or clang-format failing (e.g. an unreadable .clang-format).
    if ! err=$("$clang_format" --style=file "$f" 2>&1 >/dev/null); then
      echo "check_format: error: clang-format failed on $f:" >&2
      echo "$err" >&2
      exit 2
    fi
    unformatted+=("$f")
  fi
done

if ((${#unformatted[@]} == 0)); then
  echo "check_format: all $checked C++ sources are formatted"
  exit 0
fi
echo "check_format: ${#unformatted[@]} of $checked C++ sources are not formatted:"
printf '  %s\n' "${unformatted[@]}"
printf 'fix with: clang-format -i'
printf ' %q' "${unformatted[@]}"
printf '\n'
exit 1
