#include "report/progress.h"
#include "src/util/clock.h"

#include <unistd.h>

namespace shadediff::report {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      enabled_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
    if (enabled_ && lastPercent_ >= 0) std::fprintf(stderr, "\r\033[K");
}

void ProgressBar::update(double fraction, const std::string& detail) {
    if (!enabled_) return;
    int percent = int(fraction * 100.0);
    if (percent == lastPercent_) return;
    lastPercent_ = percent;
    constexpr int kWidth = 30;
    int filled = int(fraction * kWidth);
    double elapsed = secondsSince(start_);
    double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::string bar(std::size_t(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3d%%%s%s  eta %.1f s\033[K", label_.c_str(), bar.c_str(),
                 percent, detail.empty() ? "" : "  ", detail.c_str(), eta);
    std::fflush(stderr);
}

}  // namespace shadediff::report
