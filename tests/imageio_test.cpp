// The image I/O module (src/image/imageio.h): OpenImageIO is loaded only by what
// needs it, found where it is built, and a missing module is a clear error.
// What the shadediff processes load is read from glibc's loader trace
// (LD_DEBUG=files), one file per process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/shell.h"
#include "tests/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using shadediff::testing::TempDir;
using shadediff::testing_support::Process;
using shadediff::testing_support::shell;

// Runs the CLI with `args` and returns what it printed, with the names of
// the shared objects it opened (every process's trace) in `loaded`.
Process traced(const TempDir& dir, const std::string& args, std::string& loaded) {
    const std::string trace = dir.file("trace");
    const Process p =
        shell("LD_DEBUG=files LD_DEBUG_OUTPUT=" + trace + " " + SHADEDIFF_CLI + " " + args);
    loaded.clear();
    for (const auto& e : fs::directory_iterator(dir.file("")))
        if (e.path().filename().string().rfind("trace", 0) == 0) {
            std::ifstream in(e.path());
            std::stringstream s;
            s << in.rdbuf();
            loaded += s.str();
            fs::remove(e.path());
        }
    return p;
}

bool opens(const std::string& trace, const std::string& library) {
    return trace.find("file=" + library) != std::string::npos;
}

TEST(ImageIo, WritingExrAndPngLoadsNoOpenImageIO) {
    TempDir dir("imageio");
    std::string loaded;
    for (const char* name : {"t.exr", "t.png"}) {
        std::string one;
        const Process p =
            traced(dir, "render builtin:teapot.json --size 48x36 -o " + dir.file(name), one);
        ASSERT_EQ(p.code, 0) << p.out;
        ASSERT_TRUE(fs::exists(dir.file(name)));
        loaded += one;
    }
    ASSERT_TRUE(opens(loaded, "libembree3")) << "no loader trace: " << loaded.substr(0, 200);
    EXPECT_FALSE(opens(loaded, "libOpenImageIO"));
    EXPECT_FALSE(opens(loaded, "libshadediff_imageio"));
}

TEST(ImageIo, ReadingAnImageLoadsTheModuleAndOpenImageIO) {
    TempDir dir("imageio");
    ASSERT_EQ(shell(std::string(SHADEDIFF_CLI) + " render builtin:teapot.json --size 48x36 -o " +
                    dir.file("t.png"))
                  .code,
              0);
    std::string loaded;
    const Process p = traced(dir, "compare " + dir.file("t.png") + " " + dir.file("t.png"), loaded);
    EXPECT_EQ(p.code, 0) << p.out;
    EXPECT_TRUE(opens(loaded, "libOpenImageIO")) << p.out;
    EXPECT_TRUE(opens(loaded, SHADEDIFF_IMAGEIO_BUILT)) << "not the build tree's module";
}

TEST(ImageIo, AModuleThatIsNotThereIsARenderFailureSayingWhereItLooked) {
    TempDir dir("imageio");
    ASSERT_EQ(shell(std::string(SHADEDIFF_CLI) + " render builtin:teapot.json --size 16x12 -o " +
                    dir.file("t.png"))
                  .code,
              0);
    const std::string missing = dir.file("none/libshadediff_imageio.so");
    const Process p = shell("SHADEDIFF_IMAGEIO=" + missing + " " + SHADEDIFF_CLI + " compare " +
                            dir.file("t.png") + " " + dir.file("t.png"));
    EXPECT_EQ(p.code, 5) << p.out;
    EXPECT_NE(
        p.out.find("cannot load the image I/O module (OpenImageIO): " + missing + ": not found"),
        std::string::npos)
        << p.out;
    // Not a shared object: dlopen's reason.
    const std::string bogus = dir.write("libshadediff_imageio.so", "not an ELF file");
    const Process q = shell("SHADEDIFF_IMAGEIO=" + bogus + " " + SHADEDIFF_CLI + " compare " +
                            dir.file("t.png") + " " + dir.file("t.png"));
    EXPECT_EQ(q.code, 5) << q.out;
    EXPECT_NE(q.out.find("cannot load the image I/O module"), std::string::npos) << q.out;
    EXPECT_NE(q.out.find(bogus), std::string::npos) << q.out;
}

}  // namespace
