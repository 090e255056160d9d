#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz, makes
# their seed corpora from the good files, and runs each target for SECONDS
# (default 30), one after another, in one process each.
#   usage: fuzz/run.sh [SECONDS [TARGET...]]   e.g. fuzz/run.sh 600 empivot
# A finding stops the script with libFuzzer's report and a reproducer in
# build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
((${#targets[@]})) ||
  targets=(calbody calreadings empivot optpivot output1 auxiliary
           ctfiducials emfiducials emnav output2 auxiliary2 pipeline)

CISCAL_FUZZ=1 CISCAL_BUILD_DIR=build-fuzz scripts/setup.sh \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCISCAL_BUILD_FUZZ=ON \
  -DCISCAL_BUILD_TESTS=OFF -DCISCAL_BUILD_BENCH=OFF

# Seeds: the project's synthetic set and, when present, the course data.
# Generated here, never committed: the course files stay in shared/.
data_dir=${CISCAL_DATA_DIR:-../shared/data/pa1}
pa2_dir=${CISCAL_PA2_DATA_DIR:-$data_dir/../pa2}
declare -A suffix=([calbody]=calbody [calreadings]=calreadings
                   [empivot]=empivot [optpivot]=optpivot [output1]=output1
                   [auxiliary]=auxilliary1 [ctfiducials]=ct-fiducials
                   [emfiducials]=em-fiducialss [emnav]=EM-nav
                   [output2]=output2 [auxiliary2]=auxilliary2)
mkdir -p build-fuzz/artifacts
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t
  mkdir -p "$corpus"
  if [ "$t" = pipeline ]; then
    # The first byte picks the file of data/synth-a that the rest replaces.
    i=0
    for kind in calbody calreadings empivot optpivot; do
      { printf "\\x0$i"; cat data/synth-a-$kind.txt; } >"$corpus/seed-$kind"
      i=$((i + 1))
    done
  else
    for f in data/*-"${suffix[$t]}".txt "$data_dir"/*-"${suffix[$t]}".txt \
      "$pa2_dir"/*-"${suffix[$t]}".txt; do
      if [ -f "$f" ]; then cp -f "$f" "$corpus/seed-$(basename "$f")"; fi
    done
  fi
  echo "fuzz: $t for ${seconds}s ($(ls "$corpus" | wc -l) inputs in $corpus)"
  build-fuzz/fuzz/fuzz_"$t" "$corpus" -dict=fuzz/pa1.dict \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix=build-fuzz/artifacts/"$t"- -print_final_stats=1
done
