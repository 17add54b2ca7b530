// The rasterizer keeps one GL context per thread (raster/gl_context.h,
// acquireContext): a render on a reused context must be the render a fresh
// context gives, whatever ran on it before (another scene, MSAA,
// transparency), and two Rasterizers alive at once on one thread must not
// draw into each other.
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "raster/rasterizer.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "tests/raster_or_skip.h"

namespace shadediff {
namespace {

Scene builtin(const char* name) { return loadScene(*resolveSceneArgument(name)); }

bool sameFrame(const Frame& a, const Frame& b) {
    return a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size() &&
           std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(a.rgba[0])) == 0 &&
           a.objectId == b.objectId && a.depth == b.depth;
}

raster::Options options(Shading shading, int msaa) {
    raster::Options o;
    o.width = 48;
    o.height = 36;
    o.render.shading = shading;
    o.render.msaa = msaa;
    return o;
}

TEST(ContextReuse, AReusedContextRendersWhatAFreshOneDoes) {
    const Scene teapot = builtin("teapot"), earth = builtin("earth");
    // On a thread of its own, the first render makes the thread's context.
    Frame fresh;
    std::thread([&] { fresh = raster::render(teapot, options(Shading::Gouraud, 1)); }).join();
    // Here: transparency (earth) with MSAA first, then the same teapot.
    RASTER_OR_SKIP(before, earth, options(Shading::Phong, 4));
    ASSERT_GT(before.width, 0);
    const Frame reused = raster::render(teapot, options(Shading::Gouraud, 1));
    EXPECT_TRUE(sameFrame(fresh, reused));
    // A different image would not compare equal (the check can fail).
    const Frame flat = raster::render(teapot, options(Shading::Flat, 1));
    EXPECT_FALSE(sameFrame(fresh, flat));
}

TEST(ContextReuse, TwoRasterizersAliveAtOnceKeepTheirOwnObjects) {
    const Scene teapot = builtin("teapot"), sphere = builtin("sphere-point");
    RASTER_OR_SKIP(teapotAlone, teapot, options(Shading::Phong, 1));
    const Frame sphereAlone = raster::render(sphere, options(Shading::Phong, 1));
    raster::Rasterizer a(teapot, options(Shading::Phong, 1));  // the kept context
    {
        raster::Rasterizer b(sphere, options(Shading::Phong, 1));  // a context of its own
        EXPECT_TRUE(sameFrame(a.draw(), teapotAlone));
        EXPECT_TRUE(sameFrame(b.draw(), sphereAlone));
    }
    // b's objects went with b; a still draws its own.
    EXPECT_TRUE(sameFrame(a.draw(), teapotAlone));
}

// What a Rasterizer leaves with the thread's context (gl_context.h,
// ContextPool): the next one of the same program takes the program without
// compiling and the framebuffers without allocating, and draws what a first
// one does; one of another size or program does not take them.
TEST(ContextReuse, ASecondRasterizerTakesWhatTheFirstLeftAndDrawsTheSame) {
    const Scene teapot = builtin("teapot");
    Frame first;
    bool firstReused = true, secondReused = false, otherSizeReused = false, flatReused = true;
    Frame second, otherSize;
    std::thread([&] {
        // A thread of its own: its context starts with nothing to reuse.
        try {
            raster::Rasterizer a(teapot, options(Shading::Phong, 1));
            firstReused = a.timings().programReused;
            first = a.draw();
        } catch (const Error&) {
            return;  // no GL here: the test below skips
        }
        {
            raster::Rasterizer b(teapot, options(Shading::Phong, 1));
            secondReused = b.timings().programReused;
            second = b.draw();
        }
        raster::Options bigger = options(Shading::Phong, 1);
        bigger.width = 64;
        raster::Rasterizer c(teapot, bigger);
        otherSizeReused = c.timings().programReused;  // the program fits any size
        otherSize = c.draw();
        raster::Rasterizer d(teapot, options(Shading::Flat, 1));
        flatReused = d.timings().programReused;
    }).join();
    if (first.width == 0) GTEST_SKIP() << "no GL context";
    EXPECT_FALSE(firstReused);
    EXPECT_TRUE(secondReused);
    EXPECT_TRUE(sameFrame(first, second));
    EXPECT_TRUE(otherSizeReused);
    EXPECT_EQ(otherSize.width, 64);
    EXPECT_FALSE(flatReused);  // another program
}

// Rasterizer::warmUp draws clipped to one pixel and reads nothing back (what
// sweep runs before its timed frames): the frame after it, and every render
// after it on the thread's context, must be a plain draw's, every AOV alike.
TEST(ContextReuse, AWarmUpLeavesTheFramesAfterItAsAPlainDrawMakesThem) {
    auto everyAov = [](const Frame& a, const Frame& b) {
        return sameFrame(a, b) && a.primitiveId == b.primitiveId &&
               a.normal.size() == b.normal.size() &&
               std::memcmp(a.normal.data(), b.normal.data(),
                           a.normal.size() * sizeof(a.normal[0])) == 0;
    };
    const Scene teapot = builtin("teapot"), earth = builtin("earth");
    for (const auto& [scene, msaa] : {std::pair{&teapot, 1}, std::pair{&earth, 4}}) {
        SCOPED_TRACE(scene->name + ", msaa " + std::to_string(msaa));
        RASTER_OR_SKIP(plain, *scene, options(Shading::Phong, msaa));
        Frame frame;
        {
            raster::Rasterizer r(*scene, options(Shading::Phong, msaa));
            r.warmUp(frame);
            EXPECT_EQ(frame.width, plain.width);
            EXPECT_EQ(frame.height, plain.height);
            EXPECT_TRUE(frame.hasIds() && frame.hasDepth() && frame.hasNormal());
            EXPECT_FALSE(everyAov(frame, plain));  // no readback: not the image
            r.draw(frame);
            EXPECT_TRUE(everyAov(frame, plain));
            r.warmUp(frame);  // a frame of the right shape is left as it is
            EXPECT_TRUE(everyAov(frame, plain));
        }
        // The next Rasterizer takes the same context: no scissor left behind.
        EXPECT_TRUE(everyAov(raster::render(*scene, options(Shading::Phong, msaa)), plain));
    }
}

}  // namespace
}  // namespace shadediff
