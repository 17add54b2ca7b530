// shadediff::report — a command's progress bar on stderr (label, bar, percentage,
// time left), drawn only when stderr is a terminal.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace shadediff::report {

class ProgressBar {
public:
    explicit ProgressBar(std::string label);
    ~ProgressBar();
    // fraction in [0, 1]; redraws at most once per percent. `detail` is
    // shown after the percentage ("12/72 frames").
    void update(double fraction, const std::string& detail = "");
    bool enabled() const { return enabled_; }

private:
    std::string label_;
    bool enabled_;
    int lastPercent_ = -1;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace shadediff::report
