#include "cli/progress.h"

#include <unistd.h>

namespace shadediff::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      enabled_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
    if (enabled_ && lastPercent_ >= 0) std::fprintf(stderr, "\r\033[K");
}

void ProgressBar::update(double fraction) {
    if (!enabled_) return;
    int percent = int(fraction * 100.0);
    if (percent == lastPercent_) return;
    lastPercent_ = percent;
    constexpr int kWidth = 30;
    int filled = int(fraction * kWidth);
    double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::string bar(std::size_t(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3d%%  eta %.1f s\033[K", label_.c_str(), bar.c_str(), percent,
                 eta);
    std::fflush(stderr);
}

}  // namespace shadediff::cli
