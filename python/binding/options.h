// Keyword options as the CLI's flags: each read once, checked as the flag
// is (a bad value is Error(Usage) naming the option), and any left over is
// an unknown option.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>

#include "pipeline/command_options.h"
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
    // The keyword of a table entry (pipeline/command_options.h).
    static std::string keyword(const pipeline::OptionSpec& spec) {
        if (spec.keyword) return spec.keyword;
        std::string k = spec.name;
        for (char& c : k)
            if (c == '-') c = '_';
        return k;
    }
    bool has(const pipeline::OptionSpec& spec) { return has(keyword(spec)); }
    // A number in the entry's range, checked as the command line checks it.
    double number(const pipeline::OptionSpec& spec, double fallback) {
        const std::string name = keyword(spec);
        if (!has(name)) return fallback;
        double x = 0;
        try {
            x = kwargs_[name.c_str()].cast<double>();
        } catch (const py::cast_error&) {
            fail(name, "expected a number, got " + std::string(py::repr(kwargs_[name.c_str()])));
        }
        if (std::isnan(x)) fail(name, "expected a number, got nan");
        check(spec, name, x, std::string(py::str(kwargs_[name.c_str()])));
        return x;
    }
    // A whole number in the entry's range.
    int integer(const pipeline::OptionSpec& spec, int fallback) {
        const std::string name = keyword(spec);
        if (!has(name)) return fallback;
        long long x = 0;
        try {
            if (py::isinstance<py::bool_>(kwargs_[name.c_str()])) throw py::cast_error();
            x = kwargs_[name.c_str()].cast<long long>();
        } catch (const py::cast_error&) {
            fail(name,
                 "expected a whole number, got " + std::string(py::repr(kwargs_[name.c_str()])));
        }
        check(spec, name, double(x), std::to_string(x));
        return int(x);
    }
    bool flag(const pipeline::OptionSpec& spec, bool fallback = false) {
        return flag(keyword(spec), fallback);
    }
    std::string text(const pipeline::OptionSpec& spec, const std::string& fallback) {
        return text(keyword(spec), fallback);
    }
    py::object object(const pipeline::OptionSpec& spec) { return object(keyword(spec)); }
    template <typename E, std::size_t N>
    E choice(const pipeline::OptionSpec& spec, E fallback, const E (&values)[N]) {
        return choice(keyword(spec), fallback, values);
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
    void check(const pipeline::OptionSpec& spec, const std::string& name, double x,
               const std::string& text) const {
        const std::string problem = pipeline::rangeProblem(spec, x, text);
        if (!problem.empty()) fail(name, problem);
    }
    std::string command_;
    py::dict kwargs_;
    std::set<std::string> known_;
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
namespace opt = pipeline::options;

}  // namespace shadediff::python
