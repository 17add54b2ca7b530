// Tests of src/image/frame.cpp: EXR/PNG I/O, sRGB transfer, atomic writes, errors.
#include "src/image/frame.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "src/util/error.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using testing::readBytes;
using testing::writeBytes;

struct FrameTempDir : testing::TempDir {
    FrameTempDir() : TempDir("frame-test") {}
};

constexpr float kInf = std::numeric_limits<float>::infinity();

// The bits of a float, for exact comparison (NaN, -0, denormals).
std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

// Expects `f` to throw Error(BadInput) whose message is `expected`, or
// starts with `prefix` when `expected` is empty. Returns the message.
template <typename F>
std::string expectBadInput(F&& f, const std::string& prefix, const std::string& expected = "") {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        if (expected.empty())
            EXPECT_EQ(e.message().rfind(prefix, 0), 0u) << e.message();
        else
            EXPECT_EQ(e.message(), expected);
        return e.message();
    }
    ADD_FAILURE() << "no Error thrown (expected \"" << prefix << expected << "...\")";
    return "";
}

// A frame with every AOV and awkward values in every plane.
Frame awkwardFrame() {
    const float denormal = std::numeric_limits<float>::denorm_min();
    const float values[] = {0.0f,     -0.0f,   1.0f,          -1.5f, 0.18f,   1e-40f,
                            denormal, 1e30f,   3.4e38f,       kInf,  -kInf,   65504.0f,
                            70000.0f, -1e-30f, std::nanf(""), 0.1f,  1.0e-8f, 123.456f};
    const int count = int(std::size(values));
    Frame f(5, 3);
    f.allocateAovs();
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        auto v = [&](int k) { return values[(i * 7 + k) % count]; };
        f.rgba[i] = glm::vec4(v(0), v(1), v(2), v(3));
        f.depth[i] = i % 4 == 0 ? kInf : v(4);
        f.normal[i] = glm::vec3(v(5), -v(6), v(7));
        f.objectId[i] = i % 3 == 0 ? kNoHit : std::uint32_t(i);
        // > 2^24: would not survive a trip through float.
        f.primitiveId[i] = i % 5 == 0 ? kNoHit : 16777217u + std::uint32_t(i) * 1000003u;
    }
    f.primitiveId[1] = 0xFFFFFFFEu;
    f.objectId[2] = 0;
    return f;
}

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The raw channels of an image file as OIIO stores them (alpha untouched).
struct RawImage {
    OIIO::ImageSpec spec;
    std::vector<std::uint8_t> bytes;  // UINT8, interleaved
};

RawImage readRawBytes(const std::string& path) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    RawImage raw;
    if (!in) {
        ADD_FAILURE() << OIIO::geterror();
        return raw;
    }
    raw.spec = in->spec();
    raw.bytes.resize(raw.spec.image_pixels() * raw.spec.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, raw.spec.nchannels, OIIO::TypeUInt8, raw.bytes.data()))
        << in->geterror();
    return raw;
}

// Writes `values` (width*height*nch, in `type`) with OIIO directly.
void writeWithOiio(const std::string& path, int w, int h, int nch, OIIO::TypeDesc type,
                   const void* values, const std::vector<std::string>& names = {}) {
    OIIO::ImageSpec spec(w, h, nch, type);
    if (!names.empty()) spec.channelnames = names;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // else OIIO divides by alpha
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out) << OIIO::geterror();
    ASSERT_TRUE(out->open(path, spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(type, values)) << out->geterror();
    ASSERT_TRUE(out->close()) << out->geterror();
}

TEST(FrameIo, AllocateAovsFillsNoHitValues) {
    Frame f(4, 3);
    EXPECT_FALSE(f.hasDepth() || f.hasNormal() || f.hasIds());
    f.allocateAovs();
    ASSERT_EQ(f.depth.size(), 12u);
    ASSERT_EQ(f.normal.size(), 12u);
    ASSERT_EQ(f.objectId.size(), 12u);
    ASSERT_EQ(f.primitiveId.size(), 12u);
    for (std::size_t i = 0; i < 12; ++i) {
        EXPECT_EQ(f.depth[i], kInf);
        EXPECT_EQ(f.normal[i], glm::vec3(0.0f));
        EXPECT_EQ(f.objectId[i], kNoHit);
        EXPECT_EQ(f.primitiveId[i], kNoHit);
    }
    EXPECT_TRUE(f.hasDepth() && f.hasNormal() && f.hasIds());
}

TEST(FrameIo, SrgbTransferFunctionMatchesIec61966) {
    EXPECT_EQ(srgbEncode(0.0f), 0.0f);
    EXPECT_NEAR(srgbEncode(1.0f), 1.0f, 1e-6);
    EXPECT_NEAR(srgbEncode(0.0031308f), 0.0404499f, 1e-6);  // end of the linear segment
    EXPECT_NEAR(srgbEncode(0.001f), 0.01292f, 1e-7);
    EXPECT_NEAR(srgbEncode(0.5f), 0.7353570f, 1e-6);
    EXPECT_NEAR(srgbEncode(0.18f), 0.4613561f, 1e-6);
    EXPECT_NEAR(srgbDecode(0.04045f), 0.0031308f, 1e-7);
    EXPECT_NEAR(srgbDecode(0.5f), 0.2140411f, 1e-6);
    EXPECT_NEAR(srgbDecode(1.0f), 1.0f, 1e-6);
    for (int i = 0; i <= 1000; ++i) {
        const float v = i / 1000.0f;
        EXPECT_NEAR(srgbDecode(srgbEncode(v)), v, 2e-6f) << v;
        if (i > 0) {
            EXPECT_GT(srgbEncode(v), srgbEncode((i - 1) / 1000.0f)) << v;
        }
    }
}

TEST(FrameIo, ExrRoundTripIsBitExactWithAllAovs) {
    FrameTempDir dir;
    const Frame f = awkwardFrame();
    const std::string path = dir.file("all.exr");
    writeFrame(f, path);
    const Frame g = readFrame(path);
    ASSERT_EQ(g.width, f.width);
    ASSERT_EQ(g.height, f.height);
    ASSERT_EQ(g.rgba.size(), f.rgba.size());
    ASSERT_EQ(g.depth.size(), f.depth.size());
    ASSERT_EQ(g.normal.size(), f.normal.size());
    ASSERT_EQ(g.objectId.size(), f.objectId.size());
    ASSERT_EQ(g.primitiveId.size(), f.primitiveId.size());
    EXPECT_TRUE(sameBytes(g.rgba, f.rgba));
    EXPECT_TRUE(sameBytes(g.depth, f.depth));
    EXPECT_TRUE(sameBytes(g.normal, f.normal));
    EXPECT_TRUE(sameBytes(g.objectId, f.objectId));
    EXPECT_TRUE(sameBytes(g.primitiveId, f.primitiveId));
    // Spot checks with readable failure messages.
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        for (int c = 0; c < 4; ++c) EXPECT_EQ(bits(g.rgba[i][c]), bits(f.rgba[i][c])) << i;
        EXPECT_EQ(bits(g.depth[i]), bits(f.depth[i])) << i;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(bits(g.normal[i][c]), bits(f.normal[i][c])) << i;
        EXPECT_EQ(g.objectId[i], f.objectId[i]) << i;
        EXPECT_EQ(g.primitiveId[i], f.primitiveId[i]) << i;
    }

    // The file itself: channel names, float32 (not half), uint ids, lossless.
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    const std::vector<std::string> names = {"R",   "G",   "B",   "A",         "Z",
                                            "N.X", "N.Y", "N.Z", "id.object", "id.primitive"};
    ASSERT_EQ(spec.nchannels, int(names.size()));
    for (int c = 0; c < spec.nchannels; ++c) {
        EXPECT_EQ(spec.channelnames[c], names[c]);
        EXPECT_EQ(spec.channelformat(c), c < 8 ? OIIO::TypeFloat : OIIO::TypeUInt32) << c;
    }
    const std::string compression = spec.get_string_attribute("compression");
    EXPECT_TRUE(compression == "zip" || compression == "none") << compression;
}

TEST(FrameIo, ExrWithoutAovsGivesOnlyRgba) {
    FrameTempDir dir;
    Frame f(3, 2);
    for (std::size_t i = 0; i < f.pixelCount(); ++i)
        f.rgba[i] = glm::vec4(0.1f * i, -2.0f, 1e20f, 0.25f * i);
    const std::string path = dir.file("plain.exr");
    writeFrame(f, path);
    const Frame g = readFrame(path);
    EXPECT_TRUE(sameBytes(g.rgba, f.rgba));
    EXPECT_FALSE(g.hasDepth());
    EXPECT_FALSE(g.hasNormal());
    EXPECT_TRUE(g.objectId.empty());
    EXPECT_TRUE(g.primitiveId.empty());
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    ASSERT_EQ(in->spec().nchannels, 4);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(in->spec().channelformat(c), OIIO::TypeFloat);
}

// Linear inputs and the bytes IEC 61966-2-1 gives them (worked out by hand:
// round(255 * encode(v))).
struct SrgbCase {
    float linear;
    int byte;
};
constexpr SrgbCase kSrgbCases[] = {
    {0.0f, 0},  {0.0031308f, 10}, {0.5f, 188}, {1.0f, 255}, {2.0f, 255},
    {-1.0f, 0}, {0.18f, 118},     {0.001f, 3}, {0.04f, 56}, {0.9f, 243},
};

Frame srgbTestFrame() {
    const int n = int(std::size(kSrgbCases));
    Frame f(n, 2);
    for (int x = 0; x < n; ++x) {
        const float v = kSrgbCases[x].linear;
        // Distinct channels catch swaps; alpha 0.5 catches (un)premultiplying
        // and alpha being encoded.
        f.at(x, 0) = glm::vec4(v, 0.0f, 1.0f, 0.5f);
        f.at(x, 1) = glm::vec4(0.25f, v, 0.0f, 1.0f);
    }
    return f;
}

TEST(FrameIo, PngIsSrgbEncoded) {
    FrameTempDir dir;
    const Frame f = srgbTestFrame();
    const std::string path = dir.file("out.png");
    writeFrame(f, path);
    const RawImage raw = readRawBytes(path);
    ASSERT_EQ(raw.spec.width, f.width);
    ASSERT_EQ(raw.spec.height, f.height);
    ASSERT_EQ(raw.spec.nchannels, 4);
    EXPECT_EQ(raw.spec.format, OIIO::TypeUInt8);
    ASSERT_EQ(raw.bytes.size(), f.pixelCount() * 4);
    auto formula = [](float v) {
        return int(std::lround(255.0f * srgbEncode(std::clamp(v, 0.0f, 1.0f))));
    };
    const int quarter = formula(0.25f);
    EXPECT_EQ(quarter, 137);
    for (int x = 0; x < f.width; ++x) {
        const SrgbCase& c = kSrgbCases[x];
        EXPECT_EQ(formula(c.linear), c.byte) << c.linear;
        const std::uint8_t* top = &raw.bytes[f.index(x, 0) * 4];
        const std::uint8_t* bottom = &raw.bytes[f.index(x, 1) * 4];
        EXPECT_EQ(top[0], c.byte) << c.linear;
        EXPECT_EQ(top[1], 0);
        EXPECT_EQ(top[2], 255);
        EXPECT_EQ(top[3], 128) << "alpha is stored linearly, unpremultiplied";
        EXPECT_EQ(bottom[0], quarter);
        EXPECT_EQ(bottom[1], c.byte) << c.linear;
        EXPECT_EQ(bottom[2], 0);
        EXPECT_EQ(bottom[3], 255);
    }
}

TEST(FrameIo, PngIsExactAgainstFormulaForManyValues) {
    FrameTempDir dir;
    Frame f(256, 16);
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        const float v = float(i) / float(f.pixelCount() - 1);
        f.rgba[i] = glm::vec4(v, v * v, std::sqrt(v), v);
    }
    const std::string path = dir.file("ramp.png");
    writeFrame(f, path);
    const RawImage raw = readRawBytes(path);
    ASSERT_EQ(raw.bytes.size(), f.pixelCount() * 4);
    int mismatches = 0;
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        for (int c = 0; c < 3; ++c)
            mismatches += raw.bytes[i * 4 + c] != std::lround(255.0f * srgbEncode(f.rgba[i][c]));
        mismatches += raw.bytes[i * 4 + 3] != std::lround(255.0f * f.rgba[i].a);
    }
    EXPECT_EQ(mismatches, 0);
}

TEST(FrameIo, PngReadsBackAsLinear) {
    FrameTempDir dir;
    const Frame f = srgbTestFrame();
    const std::string path = dir.file("back.png");
    writeFrame(f, path);
    const Frame g = readFrame(path);
    ASSERT_EQ(g.width, f.width);
    ASSERT_EQ(g.height, f.height);
    EXPECT_FALSE(g.hasDepth() || g.hasNormal() || g.hasIds());
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const float want = std::clamp(f.rgba[i][c], 0.0f, 1.0f);
            const int byte = int(std::lround(255.0f * srgbEncode(want)));
            // Exactly the decoded byte, and so within half a step of the input.
            EXPECT_FLOAT_EQ(g.rgba[i][c], srgbDecode(byte / 255.0f)) << i << " " << c;
            EXPECT_NEAR(srgbEncode(g.rgba[i][c]), srgbEncode(want), 0.5f / 255.0f + 1e-6f);
        }
        EXPECT_NEAR(g.rgba[i].a, f.rgba[i].a, 0.5f / 255.0f + 1e-6f) << "alpha is not decoded";
    }
    // 0.5 linear comes back as 0.5 linear, not as the encoded 0.735.
    EXPECT_NEAR(g.at(2, 0).r, 0.5f, 0.003f);
}

TEST(FrameIo, ReadGreyscaleReplicatesAndDefaultsAlpha) {
    FrameTempDir dir;
    // 8-bit grey PNG: sRGB-decoded, replicated, alpha 1.
    const std::uint8_t grey[2] = {188, 10};
    const std::string png = dir.file("grey.png");
    writeWithOiio(png, 2, 1, 1, OIIO::TypeUInt8, grey);
    Frame g = readFrame(png);
    ASSERT_EQ(g.pixelCount(), 2u);
    for (int x = 0; x < 2; ++x) {
        const float want = srgbDecode(grey[x] / 255.0f);
        EXPECT_EQ(g.at(x, 0), glm::vec4(want, want, want, 1.0f)) << x;
    }
    EXPECT_NEAR(g.at(0, 0).r, 0.5f, 0.003f);

    // 16-bit grey + alpha PNG: decoded too, alpha kept linear.
    const std::uint16_t greyAlpha[2] = {32768, 16384};
    const std::string png16 = dir.file("grey16.png");
    writeWithOiio(png16, 1, 1, 2, OIIO::TypeUInt16, greyAlpha);
    g = readFrame(png16);
    ASSERT_EQ(g.pixelCount(), 1u);
    const float want16 = srgbDecode(32768 / 65535.0f);
    EXPECT_NEAR(g.rgba[0].r, want16, 1e-6);
    EXPECT_EQ(g.rgba[0].g, g.rgba[0].r);
    EXPECT_EQ(g.rgba[0].b, g.rgba[0].r);
    EXPECT_NEAR(g.rgba[0].a, 16384 / 65535.0f, 1e-6);

    // Float single-channel EXR: taken as linear, not decoded.
    const float y[2] = {0.5f, -3.0f};
    const std::string exr = dir.file("grey.exr");
    writeWithOiio(exr, 2, 1, 1, OIIO::TypeFloat, y, {"Y"});
    g = readFrame(exr);
    ASSERT_EQ(g.pixelCount(), 2u);
    EXPECT_EQ(g.at(0, 0), glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
    EXPECT_EQ(g.at(1, 0), glm::vec4(-3.0f, -3.0f, -3.0f, 1.0f));
}

TEST(FrameIo, OtherFormatsRoundTrip) {
    FrameTempDir dir;
    Frame f(16, 8);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) f.at(x, y) = glm::vec4(0.5f, 0.25f, 0.75f, 1.0f);
    struct Case {
        const char* name;
        float tolerance;  // in linear units, after the round trip
        bool alpha;
    };
    const Case cases[] = {{"a.tif", 0.0f, true},   {"a.tiff", 0.0f, true},
                          {"a.hdr", 0.01f, false}, {"a.bmp", 0.003f, true},
                          {"a.jpg", 0.02f, false}, {"a.jpeg", 0.02f, false},
                          {"A.PNG", 0.003f, true}, {"A.EXR", 0.0f, true}};
    for (const Case& c : cases) {
        const std::string path = dir.file(c.name);
        writeFrame(f, path);
        const Frame g = readFrame(path);
        ASSERT_EQ(g.width, f.width) << c.name;
        ASSERT_EQ(g.height, f.height) << c.name;
        for (std::size_t i = 0; i < g.pixelCount(); ++i)
            for (int k = 0; k < 4; ++k)
                ASSERT_NEAR(g.rgba[i][k], f.rgba[i][k], c.tolerance) << c.name << " " << k;
    }
    EXPECT_EQ(dir.entries().size(), std::size(cases));
}

TEST(FrameIo, UnknownExtensionIsRejected) {
    FrameTempDir dir;
    const Frame f(2, 2);
    const std::string path = dir.file("out.xyz");
    // A usage error (64): the format asked for does not exist.
    for (const std::string& p : {path, dir.file("noext")}) {
        try {
            writeFrame(f, p);
            ADD_FAILURE() << p << ": no Error thrown";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::Usage) << p;
            EXPECT_EQ(e.message().rfind("cannot write " + p + ": ", 0), 0u) << e.message();
        }
    }
    try {
        writeFrame(f, path);
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "cannot write " + path +
                      ": unknown image format \".xyz\" (use .exr, .png, .tif, .tiff, .hdr, .bmp, "
                      ".jpg, .jpeg; .exr keeps the AOVs)");
    }
    EXPECT_TRUE(dir.entries().empty());
}

TEST(FrameIo, InvalidFrameIsRejectedWithoutWriting) {
    FrameTempDir dir;
    Frame f(2, 2);
    f.depth.resize(3);
    expectBadInput([&] { writeFrame(f, dir.file("bad.exr")); },
                   "cannot write " + dir.file("bad.exr"));
    expectBadInput([&] { writeFrame(Frame(), dir.file("empty.png")); },
                   "cannot write " + dir.file("empty.png"));
    EXPECT_TRUE(dir.entries().empty());
}

TEST(FrameIo, WriteToMissingDirectoryFails) {
    FrameTempDir dir;
    const std::string path = dir.file("missing/out.exr");
    const std::string message =
        expectBadInput([&] { writeFrame(Frame(2, 2), path); }, "cannot write " + path + ": ");
    EXPECT_GT(message.size(), ("cannot write " + path + ": ").size()) << "a reason is given";
    EXPECT_TRUE(dir.entries().empty());
}

// The temporary is written, then renaming it onto a directory fails.
TEST(FrameIo, WriteOntoDirectoryFailsAndLeavesNothing) {
    FrameTempDir dir;
    for (const char* name : {"empty.exr", "full.png"}) {
        const std::string path = dir.file(name);
        fs::create_directory(path);
        if (std::string(name) == "full.png") writeBytes(path + "/keep.txt", "keep");
        expectBadInput([&] { writeFrame(awkwardFrame(), path); }, "cannot write " + path + ": ");
        EXPECT_TRUE(fs::is_directory(path));
    }
    EXPECT_EQ(readBytes(dir.file("full.png/keep.txt")), "keep");
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"empty.exr", "full.png"}))
        << "no temporaries left behind";
}

// Makes writes beyond `bytes` fail (EFBIG) while alive; SIGXFSZ is ignored so
// the write returns an error instead of killing the process.
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        oldHandler_ = std::signal(SIGXFSZ, SIG_IGN);
        ok_ = ::getrlimit(RLIMIT_FSIZE, &old_) == 0;
        rlimit limit = old_;
        limit.rlim_cur = bytes;
        ok_ = ok_ && ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, oldHandler_);
    }
    bool ok() const { return ok_; }

private:
    rlimit old_{};
    bool ok_ = false;
    void (*oldHandler_)(int) = nullptr;
};

// The temporary exists and OIIO fails while writing it: the temporary goes,
// the existing target stays as it was.
TEST(FrameIo, FailedWriteKeepsExistingFileAndLeavesNothing) {
    FrameTempDir dir;
    Frame noise(256, 256);
    noise.allocateAovs();
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (auto& p : noise.rgba) p = glm::vec4(u(rng), u(rng), u(rng), u(rng));
    for (auto& d : noise.depth) d = u(rng);

    for (const char* name : {"big.exr", "big.png"}) {
        const std::string path = dir.file(name);
        writeBytes(path, "previous contents");
        {
            FileSizeLimit limit(4096);  // the file would be over a megabyte
            ASSERT_TRUE(limit.ok());
            expectBadInput([&] { writeFrame(noise, path); }, "cannot write " + path + ": ");
        }
        EXPECT_EQ(readBytes(path), "previous contents") << name;
    }
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"big.exr", "big.png"}));
    // And with the limit gone the same write works and replaces the file.
    writeFrame(noise, dir.file("big.exr"));
    EXPECT_TRUE(sameBytes(readFrame(dir.file("big.exr")).rgba, noise.rgba));
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"big.exr", "big.png"}));
}

TEST(FrameIo, SuccessfulWriteReplacesAndLeavesNoTemporary) {
    FrameTempDir dir;
    const std::string path = dir.file("out.exr");
    writeBytes(path, "old");
    Frame f(2, 1);
    f.rgba[1] = glm::vec4(1, 2, 3, 4);
    writeFrame(f, path);
    writeFrame(f, path);
    EXPECT_EQ(dir.entries(), std::set<std::string>{"out.exr"});
    EXPECT_EQ(readFrame(path).rgba[1], glm::vec4(1, 2, 3, 4));
}

TEST(FrameIo, UnreadableFilesGiveErrorsNamingThePath) {
    FrameTempDir dir;
    const std::string garbage = dir.file("garbage.exr");
    writeBytes(garbage, "this is not an OpenEXR file, just some garbage bytes\n");
    const std::string missing = dir.file("missing.png");

    // A PNG cut short: in its header, and in its pixel data.
    Frame noise(64, 64);
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (auto& p : noise.rgba) p = glm::vec4(u(rng), u(rng), u(rng), 1.0f);
    const std::string full = dir.file("full.png");
    writeFrame(noise, full);
    const std::string bytes = readBytes(full);
    ASSERT_GT(bytes.size(), 1000u);
    const std::string cutHeader = dir.file("cut-header.png");
    writeBytes(cutHeader, bytes.substr(0, 40));
    const std::string cutPixels = dir.file("cut-pixels.png");
    writeBytes(cutPixels, bytes.substr(0, bytes.size() / 2));
    // An EXR cut short.
    const std::string exr = dir.file("full.exr");
    writeFrame(awkwardFrame(), exr);
    const std::string cutExr = dir.file("cut.exr");
    writeBytes(cutExr, readBytes(exr).substr(0, readBytes(exr).size() / 2));
    const std::string empty = dir.file("empty.png");
    writeBytes(empty, "");

    for (const std::string& path :
         {garbage, missing, cutHeader, cutPixels, cutExr, empty, dir.file("")}) {
        const std::string prefix = "cannot read " + path + ": ";
        const std::string message = expectBadInput([&] { readFrame(path); }, prefix);
        EXPECT_GT(message.size(), prefix.size()) << "a reason is given for " << path;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace shadediff
