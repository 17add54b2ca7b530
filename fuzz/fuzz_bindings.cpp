// libFuzzer target: a bindings file's text (validate --bindings, schema
// shadediff-bindings/1) through its parser and checks (pipeline/bindings.h),
// as a file named "fuzz/lab.json": nothing is read from disk (the stages'
// files are only named, loadProgram would read them). Error is the
// expected answer to a bad file; any other exception, any crash and any
// sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/bindings.h"
#include "src/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const shadediff::pipeline::Bindings b =
            shadediff::pipeline::parseBindings("fuzz/lab.json", text);
        (void)b;
    } catch (const shadediff::Error&) {
        // A bad bindings file, answered with FILE:LINE:COL: the expected outcome.
    }
    return 0;
}
