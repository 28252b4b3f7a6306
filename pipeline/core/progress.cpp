#include "pipeline/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace strandlab {

namespace {
constexpr auto kRedrawInterval = std::chrono::milliseconds(200);  // ~5 redraws a second
constexpr int kBarWidth = 30;
}  // namespace

Progress::Progress(std::string label, uint64_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - kRedrawInterval) {}

Progress::~Progress() { finish(); }

double Progress::elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::format_duration(double s) {
    if (!(s >= 0.0) || s > 1e8) return "--";
    if (s < 60.0) return fmt::format("{:.1f}s", s);
    auto total = uint64_t(s + 0.5);
    if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
    return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

void Progress::advance(uint64_t n) {
    uint64_t done = done_.fetch_add(n, std::memory_order_relaxed) + n;
    if (!enabled_ || finished_.load(std::memory_order_relaxed)) return;
    std::unique_lock lock(draw_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is drawing; never wait for it
    draw(done, false);
}

void Progress::finish() {
    if (finished_.exchange(true)) return;
    if (!enabled_) return;
    std::lock_guard lock(draw_mutex_);
    draw(done_.load(), true);
}

// Called with draw_mutex_ held.
void Progress::draw(uint64_t done, bool final) {
    double frac = total_ ? std::min(1.0, double(done) / double(total_)) : 1.0;
    auto now = std::chrono::steady_clock::now();
    double elapsed = std::chrono::duration<double>(now - start_).count();
    if (!tty_) {
        int decile = int(frac * 10.0);
        if (final) {
            spdlog::info("{}: {:.0f}% done in {}", label_, frac * 100.0, format_duration(elapsed));
        } else if (decile > last_decile_ && decile < 10) {
            last_decile_ = decile;
            double eta = elapsed * (1.0 - frac) / std::max(frac, 1e-9);
            spdlog::info("{}: {}0% ({} elapsed, ETA {})", label_, decile, format_duration(elapsed),
                         format_duration(eta));
        }
        return;
    }
    if (!final && now - last_draw_ < kRedrawInterval) return;
    last_draw_ = now;
    int filled = int(frac * kBarWidth);
    std::string bar(size_t(filled), '#');
    bar.resize(kBarWidth, '.');
    std::string tail = final ? fmt::format("done in {}", format_duration(elapsed))
                             : fmt::format("ETA {}", format_duration(frac > 0 ? elapsed * (1.0 - frac) / frac : -1.0));
    fmt::print(stderr, "\r{} [{}] {:5.1f}% {}\x1b[K{}", label_, bar, frac * 100.0, tail, final ? "\n" : "");
    std::fflush(stderr);
}

}  // namespace strandlab
