#!/bin/sh
# The README's contact sheets: another project's .fap (Xface's joy.fap, from ../shared)
# played on the built-in head and on Candide-3.
#   scripts/head-contact-sheets.sh [build/dev/cli/fapkit]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
fapkit=${1:-$root/build/dev/cli/fapkit}
shared=$root/../shared
fap=$shared/samples/fap/xface/joy.fap
if [ ! -f "$fap" ] || [ ! -f "$shared/models/candide3.wfm" ]; then
  echo "head-contact-sheets: skipped: needs $fap and $shared/models/candide3.wfm" >&2
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$fapkit" play --fap "$fap" --size 192x192 -o "$tmp/builtin" --every 18 \
  --contact-sheet "$root/samples/head_builtin.png"
"$fapkit" play --fap "$fap" --size 192x192 -o "$tmp/candide" --every 18 \
  --model "$shared/models/candide3.wfm" --contact-sheet "$root/samples/head_candide3.png"
