#!/usr/bin/env bash
# On the GPU machine's CPU cores (no clang there): the fuzz targets built here by
# tests/fuzz/run.sh, carried as .device/fuzz.tar.xz (experiments/device/pack_fuzz.sh), run by
# tests/fuzz/run.sh --no-build against the libraries of .device/debs (pack_full.sh).
#   FUZZ_SECONDS (default 500) per target, FUZZ_JOBS processes at a time (default: all
#   cores), FUZZ_WORKERS workers per target (default 1), FUZZ_TARGETS (default all),
#   FUZZ_NICE (default 0; 19 when sharing the machine with a sweep).
# Writes $OUT/fuzz-summary.md and $OUT/fuzz-logs.tar (each worker's final stats and any
# finding's report; crashing inputs under findings/).
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT"
[ -f .device/fuzz.tar.xz ] || { echo "fuzz.sh: .device/fuzz.tar.xz missing (run experiments/device/pack_fuzz.sh)" >&2; exit 2; }
mkdir -p build-fuzz && tar xJf .device/fuzz.tar.xz -C build-fuzz
root=/tmp/strandlab-root
source experiments/device/unpack.sh
unpack_debs .device/debs/*.deb
export LD_LIBRARY_PATH="$root/usr/lib/x86_64-linux-gnu:$root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
if ldd build-fuzz/bin/fuzz_ply | grep -q "not found"; then
  echo "fuzz.sh: unresolved libraries:" >&2; ldd build-fuzz/bin/fuzz_ply | grep "not found" >&2; exit 1
fi
work=/tmp/strandlab-fuzz-work
args=("${FUZZ_SECONDS:-500}" "${FUZZ_JOBS:-$(nproc)}" --no-build --workers "${FUZZ_WORKERS:-1}" --summary "$OUT/fuzz-summary.md")
[ -n "${FUZZ_TARGETS:-}" ] && args+=(--targets "$FUZZ_TARGETS")
STRANDLAB_FUZZ_WORK=$work nice -n "${FUZZ_NICE:-0}" bash tests/fuzz/run.sh "${args[@]}" > "$OUT/fuzz-run.txt" 2>&1
rc=$?
# Final stats and reports only: a log's progress lines run to megabytes.
mkdir -p /tmp/fuzz-pack/logs
for f in "$work"/logs/*.log; do
  grep -v -E '^#[0-9]+' "$f" | tail -200 > "/tmp/fuzz-pack/logs/$(basename "$f")"
done
cp -r "$work/findings" /tmp/fuzz-pack/ 2>/dev/null
tar cf "$OUT/fuzz-logs.tar" -C /tmp/fuzz-pack .
echo "fuzz exit $rc" >> "$OUT/fuzz-run.txt"
exit $rc
