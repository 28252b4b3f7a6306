# Sourced by the device scripts: logs the GPU's SM clock, power and utilisation every 100 ms
# while they run, and marks each render's start and end, so that a timing can be read
# against the clock it ran at (experiments/device/clock_report.py). Light frames (a few
# tenths of a millisecond between CPU work) can let the clock governor settle at a lower
# clock than heavy ones: results/perf/h200-2026-12-24d/.
#   clock_log_start DIR   starts nvidia-smi's sampler into DIR/clocks.csv, marks into DIR/marks.txt
#   clock_mark NAME start|end
#   clock_log_stop
clock_log_start() {
  CLOCK_DIR=$1
  mkdir -p "$CLOCK_DIR"
  : > "$CLOCK_DIR/marks.txt"
  nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw,utilization.gpu --format=csv,nounits -lms 100 \
    > "$CLOCK_DIR/clocks.csv" 2>/dev/null &
  CLOCK_PID=$!
}
clock_mark() { [ -n "${CLOCK_DIR:-}" ] && echo "$(date '+%Y/%m/%d %H:%M:%S.%3N') $1 $2" >> "$CLOCK_DIR/marks.txt"; }
clock_log_stop() { [ -n "${CLOCK_PID:-}" ] && kill "$CLOCK_PID" 2>/dev/null; wait "$CLOCK_PID" 2>/dev/null; CLOCK_PID=; }
