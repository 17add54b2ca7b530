// A progress bar on stderr, drawn only when stderr is a terminal.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace shadediff::cli {

class ProgressBar {
public:
    explicit ProgressBar(std::string label);
    ~ProgressBar();
    // fraction in [0, 1]; redraws at most once per percent.
    void update(double fraction);
    bool enabled() const { return enabled_; }

private:
    std::string label_;
    bool enabled_;
    int lastPercent_ = -1;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace shadediff::cli
