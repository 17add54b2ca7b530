// The one error type of shadediff. Library code throws it and never prints or
// exits; the CLI's main() has the only catch and maps kind() to the exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace shadediff {

// Process exit codes, as docs/design.md fixes them.
enum class ExitCode : int {
    Success = 0,
    Warn = 1,           // compare: over the warn threshold
    Fail = 2,           // compare: over the fail threshold
    SizeMismatch = 3,   // compare: image sizes differ
    BadInput = 4,       // unreadable or invalid scene, mesh or image
    RenderFailure = 5,  // no GL context, Embree error
    Usage = 64,         // bad command line
};

// Where an error was found. line/column are 1-based; 0 means unknown.
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;
};

// "FILE:LINE:COL: message" (the parts that are known), like a compiler.
std::string formatDiagnostic(const SourceLocation& where, const std::string& message);

class Error : public std::runtime_error {
public:
    Error(ExitCode code, SourceLocation where, const std::string& message)
        : std::runtime_error(formatDiagnostic(where, message)),
          code_(code),
          where_(std::move(where)),
          message_(message) {}
    Error(ExitCode code, const std::string& message) : Error(code, SourceLocation{}, message) {}

    ExitCode code() const { return code_; }
    const SourceLocation& where() const { return where_; }
    // The message without the location prefix.
    const std::string& message() const { return message_; }

private:
    ExitCode code_;
    SourceLocation where_;
    std::string message_;
};

// Shorthand for the most common kind: bad input at a known place.
[[noreturn]] inline void throwBadInput(SourceLocation where, const std::string& message) {
    throw Error(ExitCode::BadInput, std::move(where), message);
}

}  // namespace shadediff
