// A progress bar with ETA for long offline jobs (references, bakes). On a terminal it
// redraws one stderr line at most ~5 times a second; otherwise (logs, CI) it writes a log
// line at every 10% so that logs stay short. advance() is thread-safe and cheap (one
// atomic add; drawing is skipped by threads that find it busy or too recent).
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace strandlab {

class Progress {
public:
    // `total` units of work (e.g. samples x pixels). `enabled` false: silent.
    Progress(std::string label, uint64_t total, bool enabled = true);
    ~Progress();  // finishes if not yet finished
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void advance(uint64_t n = 1);
    // Draws the final state (100% or where it stopped) and the elapsed time, once.
    void finish();

    uint64_t done() const { return done_.load(std::memory_order_relaxed); }
    double elapsed_s() const;

    // "1h02m", "3m05s", "12.3s": for ETAs and reports.
    static std::string format_duration(double seconds);

private:
    void draw(uint64_t done, bool final);

    std::string label_;
    uint64_t total_;
    bool enabled_, tty_;
    std::atomic<uint64_t> done_{0};
    std::atomic<bool> finished_{false};
    std::mutex draw_mutex_;
    std::chrono::steady_clock::time_point start_, last_draw_;
    int last_decile_ = 0;
};

}  // namespace strandlab
