#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz, makes
# their seed corpora from the good files, and runs each target for SECONDS
# (default 30) in one process each, CISCAL_FUZZ_JOBS (default: the cores) at
# a time; each target's output is printed whole when it ends.
#   usage: fuzz/run.sh [SECONDS [TARGET...]]   e.g. fuzz/run.sh 600 empivot
# A finding fails the script (after the running targets end) with
# libFuzzer's report and a reproducer in <build>/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
((${#targets[@]})) ||
  targets=(calbody calreadings empivot optpivot output1 auxiliary
           ctfiducials emfiducials emnav output2 auxiliary2 pipeline
           pose_matrices pose_plus pose_csv pose_ndi
           points_csv points_fcsv points_markupsjson points_postsjson)

# CISCAL_FUZZ_BUILD_DIR names a build folder configured with
# -DCISCAL_BUILD_FUZZ=ON already (CI's sanitizer build): only the fuzzers are
# built there. Otherwise build-fuzz is configured for them alone.
build=${CISCAL_FUZZ_BUILD_DIR:-build-fuzz}
if grep -qs "^CISCAL_BUILD_FUZZ:BOOL=ON" "$build/CMakeCache.txt"; then
  cmake --build "$build" -j "$(nproc)" --target fuzzers
else
  CISCAL_FUZZ=1 CISCAL_BUILD_DIR=$build scripts/setup.sh \
    -DCMAKE_CXX_COMPILER=clang++-14 -DCISCAL_BUILD_FUZZ=ON \
    -DCISCAL_BUILD_TESTS=OFF -DCISCAL_BUILD_BENCH=OFF -DCISCAL_BUILD_APPS=OFF
fi

# Seeds: the project's synthetic set and, when present, the course data.
# Generated here, never committed: the course files stay in shared/.
data_dir=${CISCAL_DATA_DIR:-../shared/data/pa1}
shared=$data_dir/..
pa2_dir=${CISCAL_PA2_DATA_DIR:-$data_dir/../pa2}
declare -A suffix=([calbody]=calbody [calreadings]=calreadings
                   [empivot]=empivot [optpivot]=optpivot [output1]=output1
                   [auxiliary]=auxilliary1 [ctfiducials]=ct-fiducials
                   [emfiducials]=em-fiducialss [emnav]=EM-nav
                   [output2]=output2 [auxiliary2]=auxilliary2)
mkdir -p "$build"/artifacts "$build"/fuzz-logs
rm -f "$build"/fuzz-logs/*.rc
jobs_max=${CISCAL_FUZZ_JOBS:-$(nproc)}
failed=()
# Prints the log of every target that has ended, once.
print_ended() {
  local rc_file t
  for rc_file in "$build"/fuzz-logs/*.rc; do
    [ -e "$rc_file" ] || continue
    t=$(basename "$rc_file" .rc)
    cat "$build/fuzz-logs/$t.log"
    [ "$(cat "$rc_file")" = 0 ] || failed+=("$t")
    rm -f "$rc_file"
  done
}
for t in "${targets[@]}"; do
  corpus="$build"/corpus/$t
  mkdir -p "$corpus"
  dict=fuzz/pa1.dict
  if [ "${t#pose_}" != "$t" ]; then
    # Pose readers: data/poses and, when present, the shared exports (the
    # NDI sample cut to its first rows, to keep inputs small).
    dict=fuzz/pose.dict
    case $t in
      pose_matrices)
        seeds=(data/poses/pivot-matrices.txt data/poses/pivot-matrices/000*.txt)
        for f in "$shared"/real/sksurgery-pivot-1151/137847641*.txt; do
          seeds+=("$f")
        done ;;
      pose_plus)
        seeds=(data/poses/pivot.igs.mha
               "$shared"/real/plus/ReferenceToRASCalibration.igs.mha) ;;
      pose_csv) seeds=(data/poses/pivot.csv) ;;
      pose_ndi) seeds=() ;;
    esac
    for f in "${seeds[@]}"; do
      if [ -f "$f" ]; then cp -f "$f" "$corpus/seed-$(basename "$f")"; fi
    done
    ndi=$shared/formats/ndi-tooltracker-two-tools.csv
    if [ "$t" = pose_ndi ] && [ -f "$ndi" ]; then
      head -n 12 "$ndi" >"$corpus/seed-ndi-head"
    fi
  elif [ "${t#points_}" != "$t" ]; then
    # Landmark lists (register_app): data/landmarks, and small written seeds
    # for the formats it has no file of.
    dict=fuzz/pose.dict
    case $t in
      points_csv)
        cp -f data/landmarks/tracker.csv "$corpus/seed-tracker.csv"
        cp -f data/landmarks/targets.csv "$corpus/seed-targets.csv" ;;
      points_markupsjson)
        cp -f data/landmarks/model.mrk.json "$corpus/seed-model.mrk.json" ;;
      points_fcsv)
        printf '%s\n' '# Markups fiducial file version = 4.11' \
          '# CoordinateSystem = LPS' \
          '# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID' \
          'vtkMRMLMarkupsFiducialNode_0,1.5,2,3,0,0,0,1,1,1,0,F-1,,' \
          'vtkMRMLMarkupsFiducialNode_1,40,-2,7.25,0,0,0,1,1,1,0,F-2,,' \
          'vtkMRMLMarkupsFiducialNode_2,3,35,-9,0,0,0,1,1,1,0,F-3,,' \
          >"$corpus/seed.fcsv" ;;
      points_postsjson)
        printf '{"posts": [[1.5, 2, 3], [40, -2, 7.25], [3, 35, -9]]}\n' \
          >"$corpus/seed.json" ;;
    esac
  elif [ "$t" = pipeline ]; then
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
  while (($(jobs -rp | wc -l) >= jobs_max)); do wait -n || true; print_ended; done
  log=$build/fuzz-logs/$t.log
  {
    echo "fuzz: $t for ${seconds}s ($(ls "$corpus" | wc -l) inputs in $corpus)" >"$log"
    rc=0
    "$build"/fuzz/fuzz_"$t" "$corpus" -dict="$dict" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$build"/artifacts/"$t"- -print_final_stats=1 \
      >>"$log" 2>&1 || rc=$?
    echo "$rc" >"$log.rc.tmp" && mv "$log.rc.tmp" "$build/fuzz-logs/$t.rc"
  } &
done
wait
print_ended
if ((${#failed[@]})); then
  echo "fuzz: a finding in ${failed[*]} (reproducers in $build/artifacts/)" >&2
  exit 1
fi
