# Sourced by the source-tree checks' tests (layers_test.sh, sizes_test.sh)
# as `source check_breach.sh CHECK SOURCE_DIR`: runs tools/CHECK on the
# source tree, then `breach FILE TEXT EXPECTED` copies the layers' folders to
# a fresh tree, adds TEXT to FILE there, and fails unless CHECK refuses that
# tree with a report matching EXPECTED.
check=$1
src=$2
"$src/tools/$check" "$src"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
breach() {
  local file=$1 text=$2 expected=$3 tree out
  tree=$(mktemp -d -p "$tmp")
  for layer in core deform renderer fish swim app; do cp -r "$src/$layer" "$tree/"; done
  mkdir -p "$(dirname "$tree/$file")"
  printf '%s\n' "$text" >> "$tree/$file"
  if out=$("$src/tools/$check" "$tree"); then
    echo "$check passed a tree where $file has: $text"; exit 1
  fi
  grep -q "$expected" <<<"$out" || { echo "unexpected report: $out"; exit 1; }
  echo "a breach is caught: $out"
}
