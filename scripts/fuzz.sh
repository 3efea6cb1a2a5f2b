#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz preset, clang) and runs every parser target for
# SECONDS each (default 600), two at a time, then prints executions, coverage and
# findings per target. Seeds: the real .fap samples and Candide-3 from ../shared/ (when
# present), the repository's own samples and regression inputs, and the files fapkit's
# verbs write (a `fapkit demo --quick` run). Corpora grow in fuzz/corpus/<target>/;
# crashing inputs land in fuzz/findings/<target>/ — keep each as a regression test.
#
#   scripts/fuzz.sh [SECONDS] [TARGET…]     (needs: apt-get install clang)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fap_reader wfm face_json head fitted track anim manifest clicks fap_csv image_header openface landmarks arkit boundary)
shared="$root/../shared"

command -v clang++ >/dev/null || { echo "fuzz: needs clang (apt-get install -y clang)" >&2; exit 2; }
cmake --preset fuzz >/dev/null && cmake --build --preset fuzz

# Seeds, once: files fapkit writes, plus the real data beside the checkout.
seeds=build/fuzz/seeds
if [ ! -d "$seeds" ]; then
  # A run of the dev build's fapkit: the binary and the libraries it opens, up to date.
  cmake --preset dev >/dev/null &&
    cmake --build --preset dev --target fapkit fapkit_pipeline_media fapkit_pipeline_play fapkit_video
  mkdir -p "$seeds"
  fapkit=build/dev/cli/fapkit
  $fapkit demo --quick -o "$seeds/demo" >/dev/null || { echo "fuzz: the seeds' demo run failed" >&2; exit 1; }
  $fapkit model export --model builtin "$seeds/builtin.json" >/dev/null
  $fapkit convert samples/fap/smile.fap "$seeds/smile.csv" >/dev/null
  $fapkit convert samples/fap/smile.fap "$seeds/smile.json" >/dev/null
  printf '{"2.1": [160, 200], "3.5": [190, 120], "3.6": [130, 120], "8.3": [185, 170]}\n' >"$seeds/clicks.json"
  mkdir -p "$seeds/boundary"
  i=0
  for v in 25 0.01 1e3 nan -5 joy ../../x "p 01" 1e-300; do printf '%s' "$v" >"$seeds/boundary/$i"; i=$((i + 1)); done
fi
# Candide-3 as a fapkit model (no regions: its eye openings are found, not listed), for the
# head target; built each run from ../shared, never kept in the repository.
if [ -f "$shared/models/candide3.wfm" ] && [ ! -f "$seeds/candide3.json" ] && [ -x build/dev/cli/fapkit ]; then
  build/dev/cli/fapkit model export --model "$shared/models/candide3.wfm" "$seeds/candide3.json" >/dev/null
fi
# dlib's landmarks of a demo sequence, as `fapkit landmarks` writes them, for the landmark
# readers (without a seed the target found 145 edges in 580 k runs), and OpenFace's
# action-unit columns, as `fapkit convert --to-au` writes them, for the OpenFace reader.
if [ ! -f "$seeds/landmarks.json" ] && [ -x build/dev/cli/fapkit ]; then
  build/dev/cli/fapkit landmarks --video "$seeds/demo/dataset/p00_anger/frames" \
    -o "$seeds/landmarks.json" >/dev/null 2>&1 || true
  build/dev/cli/fapkit convert --to-au samples/fap/smile.fap "$seeds/au.csv" >/dev/null 2>&1 || true
fi
seed_of() {
  case "$1" in
    fap_reader) echo samples/fap tests/fap/regressions "$shared/samples/fap" ;;
    wfm) echo "$shared/models" ;;
    face_json) echo "$seeds/builtin.json" ;;
    head) echo "$seeds/builtin.json" "$seeds/candide3.json" ;;
    fitted) echo "$seeds"/demo/target/fitted.json "$seeds"/demo/dataset/p00_anger/fitted.json ;;
    track) echo "$seeds"/demo/dataset/p00_anger/track.json "$seeds"/demo/analysis/joy/representative.json ;;
    anim) echo "$seeds"/demo/target/joy_anim.json ;;
    manifest) echo "$seeds"/demo/dataset/manifest.json ;;
    clicks) echo "$seeds/clicks.json" ;;
    fap_csv) echo "$seeds/smile.csv" "$seeds/smile.json" ;;
    image_header) echo "$seeds"/demo/dataset/p00_anger/frames "$seeds"/demo/tracking_error.png ;;
    arkit) echo "$shared/samples/arkit" ;;
    landmarks) echo "$seeds/landmarks.json" ;;
    openface) echo "$seeds/au.csv" ;;
    boundary) echo "$seeds/boundary" ;;
  esac
}

run() {
  local t=$1 corpus=fuzz/corpus/$1 findings=fuzz/findings/$1 seed_dir
  mkdir -p "$corpus" "$findings"
  seed_dir=$(mktemp -d)
  for s in $(seed_of "$t"); do
    [ -e "$s" ] || continue
    if [ -d "$s" ]; then find "$s" -type f -exec cp {} "$seed_dir/" \; ; else cp "$s" "$seed_dir/"; fi
  done
  build/fuzz/fuzz/${t}_fuzz -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" "$seed_dir" >"build/fuzz/$t.log" 2>&1 || true
  rm -rf "$seed_dir"
}

echo "fuzz: ${#targets[@]} targets × ${seconds} s, two at a time"
for ((i = 0; i < ${#targets[@]}; i += 2)); do
  run "${targets[i]}" &
  [ $((i + 1)) -lt ${#targets[@]} ] && run "${targets[i + 1]}" &
  wait
done

printf '%-14s %12s %8s %9s\n' target executions coverage findings
status=0
for t in "${targets[@]}"; do
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "build/fuzz/$t.log")
  cov=$(grep -oE 'cov: [0-9]+' "build/fuzz/$t.log" | tail -1 | cut -d' ' -f2)
  found=$(find "fuzz/findings/$t" -type f | wc -l)
  [ "$found" -eq 0 ] || status=1
  printf '%-14s %12s %8s %9s\n' "$t" "${execs:-?}" "${cov:-?}" "$found"
done
exit $status
