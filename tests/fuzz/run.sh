#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz/ and runs every target
# for SECONDS each, up to JOBS targets at a time (default: nproc), then prints a Markdown
# summary (also written to --summary FILE). Exits non-zero on any finding: a crash, a
# sanitizer report, a leak, a timeout, an out-of-memory, or an exception other than
# strandlab::Error naming the file (tests/fuzz/fuzz_common.h).
#
#   tests/fuzz/run.sh SECONDS [JOBS] [--summary FILE] [--targets "hair obj ..."] [--runs N]
#                    [--workers K] [--no-build]
#
# --runs N stops a target after N executions if that comes before SECONDS.
# --workers K runs K fuzzing processes per target (seeds SEED, SEED+1, ...; one shared work
# corpus, as libFuzzer's -jobs does), JOBS processes at a time in all; the summary sums
# their executions. K may also be a list, "ply=6,obj=3" (targets not named get 1), to give
# slow targets more processes. --no-build runs the targets already in build-fuzz/bin (a machine with no
# clang, e.g. the GPU machine: experiments/device/fuzz.sh).
# Seeds: tests/fuzz/corpus/<target>/ (read only; regenerate with make_corpus.py).
# Work corpus (grows run to run): build-fuzz/work/corpus/<target>/ ($STRANDLAB_FUZZ_WORK instead of build-fuzz/work).
# Findings (crashing inputs): build-fuzz/work/findings/<target>/; logs: build-fuzz/work/logs/.
# Reproduce one: build-fuzz/bin/fuzz_<target> FILE
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD

usage() { echo "usage: tests/fuzz/run.sh SECONDS [JOBS] [--summary FILE] [--targets \"a b\"] [--runs N] [--workers K] [--no-build]" >&2; exit 2; }
[ $# -ge 1 ] || usage
SECONDS_EACH=$1; shift
[[ $SECONDS_EACH =~ ^[0-9]+$ ]] || usage
JOBS=$(nproc)
if [ $# -ge 1 ] && [[ $1 =~ ^[0-9]+$ ]]; then JOBS=$1; shift; fi
SUMMARY=""
RUNS=-1
WORKERS=1
BUILD=1
# libFuzzer's seed (STRANDLAB_FUZZ_SEED; unset: random). With a seed the mutation sequence is
# fixed and a time limit runs a prefix of it: CI's smoke run sets 1, so it is repeatable.
SEED=${STRANDLAB_FUZZ_SEED:-}
TARGETS="hair tfx4 tfx2 hairsalon obj ply scene baked_sh"
while [ $# -gt 0 ]; do
  case $1 in
    --summary) SUMMARY=$(realpath -m "$2"); shift 2 ;;
    --targets) TARGETS=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2; [[ $RUNS =~ ^[0-9]+$ ]] || usage ;;
    --workers) WORKERS=$2; shift 2; [[ $WORKERS =~ ^([1-9][0-9]*|[a-z_0-9]+=[1-9][0-9]*(,[a-z_0-9]+=[1-9][0-9]*)*)$ ]] || usage ;;
    --no-build) BUILD=0; shift ;;
    *) usage ;;
  esac
done

# Per-input limits: inputs up to max_len bytes (the seeds are all far smaller; binary
# formats need a few hundred bytes per strand), 10 s per input (every loader is linear in
# its input: a slow input is a finding), 2 GiB of memory (a loader must check counts
# against the file size before allocating).
TIMEOUT=10
RSS_MB=2048
max_len() {
  case $1 in
    scene) echo 16384 ;;
    obj|ply|tfx2) echo 8192 ;;
    *) echo 8192 ;;
  esac
}

if [ $BUILD = 1 ]; then
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/strandlab-ccache}"
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTRANDLAB_FUZZ=ON >/dev/null
  ninja -C build-fuzz -j"$JOBS" >/dev/null
fi

WORK=${STRANDLAB_FUZZ_WORK:-$ROOT/build-fuzz/work}  # a long run elsewhere keeps the smoke run's apart
# The targets write each input to a file: on tmpfs when there is one.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
mkdir -p "$WORK/logs"
# Leaks are findings; UBSan reports abort (the build also uses -fno-sanitize-recover=all).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:symbolize=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"

run_one() {
  local t=$1 k=$2
  local corpus=$WORK/corpus/$t findings=$WORK/findings/$t log=$WORK/logs/$t.$k.log
  local dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  set +e
  "build-fuzz/bin/fuzz_$t" "$corpus" "tests/fuzz/corpus/$t" "${dict[@]}" \
    ${SEED:+-seed=$((SEED + k))} -max_total_time="$SECONDS_EACH" -runs="$RUNS" -max_len="$(max_len "$t")" -timeout=$TIMEOUT -rss_limit_mb=$RSS_MB \
    -malloc_limit_mb=$RSS_MB -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1
  echo $? >"$WORK/logs/$t.$k.rc"
  set -e
}

# Workers of one target: WORKERS, or its entry in a "t=K,..." list (1 if not named).
workers_of() {
  if [[ $WORKERS =~ ^[0-9]+$ ]]; then echo "$WORKERS"; return; fi
  local e
  for e in ${WORKERS//,/ }; do [ "${e%%=*}" = "$1" ] && { echo "${e#*=}"; return; }; done
  echo 1
}

rm -f "$WORK"/logs/*.rc "$WORK"/logs/*.log
for t in $TARGETS; do
  [ -x "build-fuzz/bin/fuzz_$t" ] || { echo "no fuzz target '$t'" >&2; exit 2; }
  rm -rf "$WORK/findings/$t"  # this run's findings only (crashing inputs of earlier runs are in git or fixed)
  mkdir -p "$WORK/corpus/$t" "$WORK/findings/$t"
done
running=0
for t in $TARGETS; do
  for k in $(seq 0 $(($(workers_of "$t") - 1))); do
    run_one "$t" "$k" &
    running=$((running + 1))
    if [ $running -ge "$JOBS" ]; then wait -n; running=$((running - 1)); fi
  done
done
wait

# Summed over a target's workers.
stat() { cat "$WORK"/logs/"$1".*.log | awk -v k="stat::$2:" '$1 == k {s += $2; n++} END {if (n) print s}'; }
count() { find "$WORK/findings/$1" -maxdepth 1 -name "$2-*" | wc -l; }
worst_rc() { cat "$WORK"/logs/"$1".*.rc | sort -n | tail -1; }
# Findings decide the exit status here, outside the pipe into tee below (a variable set in a
# piped block lives in a subshell and would never reach `exit`).
fail=0
for t in $TARGETS; do
  rc=$(worst_rc "$t")
  n=$(find "$WORK/findings/$t" -maxdepth 1 -type f | wc -l)
  if [ "$rc" != 0 ] || [ "$n" != 0 ]; then fail=1; fi
done
{
  echo "| target | executions | exec/s | crashes | timeouts | leaks | OOMs | corpus | exit |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  for t in $TARGETS; do
    rc=$(worst_rc "$t")
    execs=$(stat "$t" number_of_executed_units); rate=$(stat "$t" average_exec_per_sec)
    crashes=$(count "$t" crash); timeouts=$(count "$t" timeout); leaks=$(count "$t" leak); ooms=$(count "$t" oom)
    corpus="$(find "$WORK/corpus/$t" -maxdepth 1 -type f | wc -l) inputs, $(find "$WORK/corpus/$t" -maxdepth 1 -type f -printf '%s\n' | awk '{s += $1} END {print s + 0}') bytes"
    echo "| $t | ${execs:-?} | ${rate:-?} | $crashes | $timeouts | $leaks | $ooms | $corpus | $rc |"
  done
  echo
  echo "$SECONDS_EACH s per target$([ "$RUNS" -ge 0 ] && echo " or $RUNS executions per worker"), $WORKERS worker(s) per target, $JOBS processes at a time${SEED:+, seed $SEED (worker k: $SEED+k)}; -max_len 8192 (scene: 16384), -timeout $TIMEOUT, -rss_limit_mb $RSS_MB; $(nproc) cores, $(uname -n)."
  echo "Corpus: the work corpus (build-fuzz/work/corpus/). Findings: build-fuzz/work/findings/<target>/, logs: build-fuzz/work/logs/<target>.<worker>.log."
} | tee ${SUMMARY:+"$SUMMARY"}
exit $fail
