// Keyword options as the CLI's flags: each read once, checked as the flag
// is (a bad value is Error(Usage) naming the option), and any left over is
// an unknown option.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>

#include "python/binding/binding.h"

namespace shadediff::python {

class Options {
public:
    Options(std::string command, py::dict kwargs)
        : command_(std::move(command)), kwargs_(std::move(kwargs)) {}

    bool has(const std::string& name) {
        known_.insert(name);
        return kwargs_.contains(name) && !kwargs_[name.c_str()].is_none();
    }
    py::object object(const std::string& name) {
        return has(name) ? py::object(kwargs_[name.c_str()]) : py::none();
    }
    // A number in [lo, hi] (lo excluded when `openLow`); infinity only when `allowInfinity`.
    double number(const std::string& name, double fallback, double lo, double hi,
                  bool openLow = false, bool allowInfinity = false) {
        if (!has(name)) return fallback;
        double x = 0;
        try {
            x = kwargs_[name.c_str()].cast<double>();
        } catch (const py::cast_error&) {
            fail(name, "expected a number, got " + std::string(py::repr(kwargs_[name.c_str()])));
        }
        if (std::isnan(x) || (std::isinf(x) && !allowInfinity) || x < lo || x > hi ||
            (openLow && x == lo))
            fail(name, "must be " + range(lo, hi, openLow) + ", got " + std::to_string(x));
        return x;
    }
    int integer(const std::string& name, int fallback, int lo, int hi) {
        if (!has(name)) return fallback;
        long long x = 0;
        try {
            if (py::isinstance<py::bool_>(kwargs_[name.c_str()])) throw py::cast_error();
            x = kwargs_[name.c_str()].cast<long long>();
        } catch (const py::cast_error&) {
            fail(name,
                 "expected a whole number, got " + std::string(py::repr(kwargs_[name.c_str()])));
        }
        if (x < lo || x > hi)
            fail(name, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                           std::to_string(x));
        return int(x);
    }
    bool flag(const std::string& name, bool fallback = false) {
        if (!has(name)) return fallback;
        if (!py::isinstance<py::bool_>(kwargs_[name.c_str()]))
            fail(name,
                 "expected True or False, got " + std::string(py::repr(kwargs_[name.c_str()])));
        return kwargs_[name.c_str()].cast<bool>();
    }
    std::string text(const std::string& name, const std::string& fallback) {
        if (!has(name)) return fallback;
        if (!py::isinstance<py::str>(kwargs_[name.c_str()]))
            fail(name, "expected a string, got " + std::string(py::repr(kwargs_[name.c_str()])));
        return kwargs_[name.c_str()].cast<std::string>();
    }
    template <typename E, std::size_t N>
    E choice(const std::string& name, E fallback, const E (&values)[N]) {
        if (!has(name)) return fallback;
        return enumArgument(command_ + ": " + name, text(name, ""), values);
    }
    // Error(Usage) for an option no read asked for.
    void finish() const {
        for (const auto& [key, value] : kwargs_) {
            const std::string k = py::str(key);
            if (!known_.count(k)) {
                std::string names;
                for (const std::string& n : known_) names += (names.empty() ? "" : ", ") + n;
                usage(command_ + ": unknown option \"" + k + "\" (options: " + names + ")");
            }
        }
    }
    [[noreturn]] void fail(const std::string& name, const std::string& what) const {
        usage(command_ + ": " + name + ": " + what);
    }

private:
    static std::string range(double lo, double hi, bool openLow) {
        const double big = std::numeric_limits<double>::max();
        auto num = [](double v) {
            char b[32];
            std::snprintf(b, sizeof b, "%g", v);
            return std::string(b);
        };
        if (hi >= big) return (openLow ? "> " : ">= ") + num(lo);
        return (openLow ? "in (" : "in [") + num(lo) + ", " + num(hi) + "]";
    }
    std::string command_;
    py::dict kwargs_;
    std::set<std::string> known_;
};

inline constexpr double kBig = std::numeric_limits<double>::max();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace shadediff::python
