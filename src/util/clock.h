// Wall-clock intervals for the timings commands report (run.json's
// "timings", sweep's per-frame seconds, the renderers' stage times).
#pragma once

#include <sys/resource.h>

#include <chrono>

namespace shadediff {

using Clock = std::chrono::steady_clock;

// Seconds from `start` to now.
inline double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Now as seconds since the Unix epoch (UTC): a time other machines' records
// can be set beside (the start and end of a shard run elsewhere).
inline double unixSeconds() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// CPU seconds (user + system, every thread) this process has used so far.
inline double processCpuSeconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace shadediff
