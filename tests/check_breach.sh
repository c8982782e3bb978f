# Sourced by the source-tree checks' tests (layers_test.sh, sizes_test.sh):
# `breach CHECK FILE TEXT EXPECTED` copies the layers' folders to a fresh
# tree, adds TEXT to FILE there, and fails unless CHECK refuses that tree
# with a report matching EXPECTED. Needs $src (the source tree) and $tmp.
breach() {
  local check=$1 file=$2 text=$3 expected=$4 tree out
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
