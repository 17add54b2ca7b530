#include "raster/rasterizer.h"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "raster/gl_check.h"
#include "raster/gl_context.h"
#include "raster/program.h"
#include "src/camera.h"
#include "src/error.h"
#include "src/shading/model.h"

namespace shadediff::raster {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// Colour attachments of the single-sample pass (program.h's fragment outputs).
enum Attachment { kColour = 0, kObject, kPrimitive, kDepth, kNormal, kAttachmentCount };

struct GpuMesh {
    GLuint vao = 0, vertexBuffer = 0, indexBuffer = 0;
    GLsizei indexCount = 0;
    GLuint triangleBase = 0;  // this object's first entry in the triangle-material buffer
};

// A framebuffer with its attachments, deleted with it.
struct Target {
    GLuint fbo = 0;
    std::vector<GLuint> textures;
    void release() {
        if (!textures.empty()) glDeleteTextures(GLsizei(textures.size()), textures.data());
        if (fbo) glDeleteFramebuffers(1, &fbo);
        textures.clear();
        fbo = 0;
    }
};

GLuint makeTexture(GLenum format, int width, int height, int samples) {
    GLuint t = 0;
    glCreateTextures(samples > 1 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D, 1, &t);
    if (samples > 1)
        glTextureStorage2DMultisample(t, samples, format, width, height, GL_TRUE);
    else
        glTextureStorage2D(t, 1, format, width, height);
    glCheck("glTextureStorage2D");
    return t;
}

void checkComplete(GLuint fbo, const char* what) {
    GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw Error(
            ExitCode::RenderFailure, std::string("raster: the ") + what +
                                         " framebuffer is incomplete (status 0x" +
                                         [&] {
                                             char b[16];
                                             std::snprintf(b, sizeof b, "%x", status);
                                             return std::string(b);
                                         }() +
                                         ")");
}

}  // namespace

struct Rasterizer::Impl {
    const Scene& scene;
    Options options;
    int width, height;
    std::shared_ptr<GlContext> context;  // this thread's kept one when free (acquireContext)
    ProgramSource source;
    std::vector<std::string> sources;
    LinkedProgram program;
    std::vector<GpuMesh> meshes;
    std::vector<GLuint> textures;                  // one per Scene::textures entry, unit i
    std::vector<GLuint> userTextures;              // user programs: makeUserTextures
    std::vector<std::size_t> opaque, transparent;  // object indices by kind
    glm::vec3 eye{0.0f};
    GLuint materialBuffer = 0, triangleMaterialBuffer = 0;
    Target aovTarget;      // single sample: colour + every AOV (the only pass when msaa == 1)
    Target msaaTarget;     // msaa > 1: colour + depth, multisampled
    Target resolveTarget;  // msaa > 1: the resolved colour
    int samples = 1;

    Impl(const Scene& s, const Options& o) : scene(s), options(o) {
        width = o.width > 0 ? o.width : s.image.width;
        height = o.height > 0 ? o.height : s.image.height;
    }

    ~Impl() {
        if (!context) return;
        // The names below are this context's: another Rasterizer on the
        // thread may have made its own current since.
        try {
            context->makeCurrent();
        } catch (const Error&) {
            return;  // the context's objects go with it
        }
        for (GpuMesh& m : meshes) {
            glDeleteVertexArrays(1, &m.vao);
            glDeleteBuffers(1, &m.vertexBuffer);
            glDeleteBuffers(1, &m.indexBuffer);
        }
        if (!textures.empty()) glDeleteTextures(GLsizei(textures.size()), textures.data());
        if (!userTextures.empty())
            glDeleteTextures(GLsizei(userTextures.size()), userTextures.data());
        glDeleteBuffers(1, &materialBuffer);
        glDeleteBuffers(1, &triangleMaterialBuffer);
        aovTarget.release();
        msaaTarget.release();
        resolveTarget.release();
        if (program.id) glDeleteProgram(program.id);
    }

    void upload() {
        // Material records (program.cpp, sdMaterial): the model's fields in
        // field-list order, then the texture index and the opacity d.
        std::vector<float> records;
        for (const Material& m : scene.materials) {
            shading::packFloats(shading::toShadingMaterial<shading::f32::ShadingMaterial>(m),
                                records);
            records.insert(records.end(), {float(m.texture), m.d});
        }
        glCreateBuffers(1, &materialBuffer);
        glNamedBufferStorage(materialBuffer, GLsizeiptr(records.size() * sizeof(float)),
                             records.data(), 0);
        std::vector<std::uint32_t> triangleMaterials;
        for (const Object& o : scene.objects) {
            const Mesh& mesh = o.mesh;
            GpuMesh g;
            g.triangleBase = GLuint(triangleMaterials.size());
            triangleMaterials.insert(triangleMaterials.end(), mesh.materials.begin(),
                                     mesh.materials.end());
            // Interleaved: position (3 floats), normal (3 floats), material
            // (uint), texture coordinates (2 floats; 0 where the mesh has none).
            constexpr std::size_t kWords = 9;
            const std::vector<std::uint32_t> vertexMaterial = vertexMaterials(mesh);
            std::vector<std::uint32_t> vertices(mesh.positions.size() * kWords, 0u);
            const bool uv = mesh.texcoords.size() == mesh.positions.size();
            for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
                std::memcpy(&vertices[kWords * i], &mesh.positions[i], 12);
                std::memcpy(&vertices[kWords * i + 3], &mesh.normals[i], 12);
                vertices[kWords * i + 6] = vertexMaterial[i];
                if (uv) std::memcpy(&vertices[kWords * i + 7], &mesh.texcoords[i], 8);
            }
            g.indexCount = GLsizei(mesh.triangles.size() * 3);
            glCreateBuffers(1, &g.vertexBuffer);
            glNamedBufferStorage(g.vertexBuffer,
                                 GLsizeiptr(std::max<std::size_t>(vertices.size(), 1) * 4),
                                 vertices.empty() ? nullptr : vertices.data(), 0);
            glCreateBuffers(1, &g.indexBuffer);
            glNamedBufferStorage(g.indexBuffer,
                                 GLsizeiptr(std::max<std::size_t>(g.indexCount, 1) * 4),
                                 mesh.triangles.empty() ? nullptr : mesh.triangles.data(), 0);
            glCreateVertexArrays(1, &g.vao);
            glVertexArrayVertexBuffer(g.vao, 0, g.vertexBuffer, 0, kWords * 4);
            glVertexArrayElementBuffer(g.vao, g.indexBuffer);
            for (GLuint a = 0; a < 4; ++a) {
                glEnableVertexArrayAttrib(g.vao, a);
                glVertexArrayAttribBinding(g.vao, a, 0);
            }
            glVertexArrayAttribFormat(g.vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
            glVertexArrayAttribFormat(g.vao, 1, 3, GL_FLOAT, GL_FALSE, 12);
            glVertexArrayAttribIFormat(g.vao, 2, 1, GL_UNSIGNED_INT, 24);
            glVertexArrayAttribFormat(g.vao, 3, 2, GL_FLOAT, GL_FALSE, 28);
            meshes.push_back(g);
        }
        // Textures: RGBA32F, the image's top row first (texture row 0), read
        // with texelFetch only (program.cpp), so no filtering state matters.
        for (const Texture& t : scene.textures) {
            GLuint id = 0;
            glCreateTextures(GL_TEXTURE_2D, 1, &id);
            glTextureStorage2D(id, 1, GL_RGBA32F, t.width, t.height);
            glTextureSubImage2D(id, 0, 0, 0, t.width, t.height, GL_RGBA, GL_FLOAT, t.texels.data());
            textures.push_back(id);
        }
        if (options.user) userTextures = makeUserTextures(scene);
        // Draw order: opaque objects in scene order, then the transparent ones.
        for (std::size_t i = 0; i < scene.objects.size(); ++i)
            (transparentObject(scene, scene.objects[i]) ? transparent : opaque).push_back(i);
        if (triangleMaterials.empty()) triangleMaterials.push_back(0);
        glCreateBuffers(1, &triangleMaterialBuffer);
        glNamedBufferStorage(triangleMaterialBuffer, GLsizeiptr(triangleMaterials.size() * 4),
                             triangleMaterials.data(), 0);
        glCheck("uploading meshes and materials");
    }

    void setUniforms(const CameraModel& camera) {
        const GLuint p = program.id;
        auto loc = [&](const std::string& name) { return glGetUniformLocation(p, name.c_str()); };
        glProgramUniformMatrix4fv(p, loc("u_clipFromWorld"), 1, GL_FALSE,
                                  &camera.clipFromWorld[0][0]);
        glProgramUniformMatrix4fv(p, loc("u_viewFromWorld"), 1, GL_FALSE,
                                  &camera.viewFromWorld[0][0]);
        glProgramUniform3fv(p, loc("u_eye"), 1, &camera.eye.x);
        for (std::size_t i = 0; i < textures.size(); ++i)
            glProgramUniform1i(p, loc("sd_texture" + std::to_string(i)), GLint(i));
        eye = camera.eye;
        if (options.user)
            setUserUniforms(p, scene, camera.clipFromWorld, camera.viewFromWorld, camera.eye);
        glCheck("setting uniforms");
    }

    void makeTargets() {
        // The render targets are textures: each side is bounded by the GL
        // (16384 on llvmpipe), whatever the scene loader's pixel limit allows.
        GLint maxSize = 0, maxWidth = 0, maxHeight = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
        glGetIntegerv(GL_MAX_FRAMEBUFFER_WIDTH, &maxWidth);
        glGetIntegerv(GL_MAX_FRAMEBUFFER_HEIGHT, &maxHeight);
        const int maxSide = std::min({maxSize, maxWidth, maxHeight});
        if (maxSide > 0 && (width > maxSide || height > maxSide))
            throw Error(ExitCode::RenderFailure,
                        "raster: image " + std::to_string(width) + "x" + std::to_string(height) +
                            " exceeds this GL's largest render target side (" +
                            std::to_string(maxSide) +
                            ": GL_MAX_TEXTURE_SIZE, GL_MAX_FRAMEBUFFER_WIDTH/HEIGHT); "
                            "the ray tracer has no such limit");
        GLint maxSamples = 1;
        glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
        const int requested = std::max(1, options.render.msaa);
        if (requested > maxSamples)
            throw Error(ExitCode::RenderFailure, "raster: msaa " + std::to_string(requested) +
                                                     " exceeds this GL's "
                                                     "GL_MAX_SAMPLES (" +
                                                     std::to_string(maxSamples) + ")");
        const GLenum formats[kAttachmentCount] = {GL_RGBA32F, GL_R32UI, GL_R32UI, GL_R32F,
                                                  GL_RGBA32F};
        glCreateFramebuffers(1, &aovTarget.fbo);
        GLenum drawBuffers[kAttachmentCount];
        const int attachments = options.aovs ? kAttachmentCount : 1;
        for (int a = 0; a < attachments; ++a) {
            aovTarget.textures.push_back(makeTexture(formats[a], width, height, 1));
            glNamedFramebufferTexture(aovTarget.fbo, GL_COLOR_ATTACHMENT0 + a,
                                      aovTarget.textures[a], 0);
            drawBuffers[a] = GL_COLOR_ATTACHMENT0 + a;
        }
        aovTarget.textures.push_back(makeTexture(GL_DEPTH_COMPONENT32F, width, height, 1));
        glNamedFramebufferTexture(aovTarget.fbo, GL_DEPTH_ATTACHMENT, aovTarget.textures.back(), 0);
        glNamedFramebufferDrawBuffers(aovTarget.fbo, attachments, drawBuffers);
        checkComplete(aovTarget.fbo, "AOV");
        if (requested > 1) {
            glCreateFramebuffers(1, &msaaTarget.fbo);
            msaaTarget.textures.push_back(makeTexture(GL_RGBA32F, width, height, requested));
            msaaTarget.textures.push_back(
                makeTexture(GL_DEPTH_COMPONENT32F, width, height, requested));
            glNamedFramebufferTexture(msaaTarget.fbo, GL_COLOR_ATTACHMENT0, msaaTarget.textures[0],
                                      0);
            glNamedFramebufferTexture(msaaTarget.fbo, GL_DEPTH_ATTACHMENT, msaaTarget.textures[1],
                                      0);
            // Only colour: the program's other outputs go nowhere in this pass.
            glNamedFramebufferDrawBuffer(msaaTarget.fbo, GL_COLOR_ATTACHMENT0);
            checkComplete(msaaTarget.fbo, "multisample");
            glGetNamedFramebufferParameteriv(msaaTarget.fbo, GL_SAMPLES, &samples);
            glCreateFramebuffers(1, &resolveTarget.fbo);
            resolveTarget.textures.push_back(makeTexture(GL_RGBA32F, width, height, 1));
            glNamedFramebufferTexture(resolveTarget.fbo, GL_COLOR_ATTACHMENT0,
                                      resolveTarget.textures[0], 0);
            checkComplete(resolveTarget.fbo, "resolve");
        }
        glCheck("creating framebuffers");
    }

    void drawScene(GLuint fbo, bool clearAovs) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, width, height);
        const glm::vec4 background(scene.image.background, 1.0f);
        glClearNamedFramebufferfv(fbo, GL_COLOR, kColour, &background.x);
        if (clearAovs) {
            const GLuint noHit[4] = {kNoHit, kNoHit, kNoHit, kNoHit};
            const float far[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
            const float zero[4] = {0, 0, 0, 0};
            glClearNamedFramebufferuiv(fbo, GL_COLOR, kObject, noHit);
            glClearNamedFramebufferuiv(fbo, GL_COLOR, kPrimitive, noHit);
            glClearNamedFramebufferfv(fbo, GL_COLOR, kDepth, far);
            glClearNamedFramebufferfv(fbo, GL_COLOR, kNormal, zero);
        }
        const float one = 1.0f;
        glClearNamedFramebufferfv(fbo, GL_DEPTH, 0, &one);
        glUseProgram(program.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, materialBuffer);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, triangleMaterialBuffer);
        const GLint objectLoc = glGetUniformLocation(program.id, "u_objectId");
        const GLint baseLoc = glGetUniformLocation(program.id, "u_triangleBase");
        const GLint materialLoc = glGetUniformLocation(program.id, "u_objectMaterial");
        for (std::size_t i = 0; i < textures.size(); ++i) glBindTextureUnit(GLuint(i), textures[i]);
        auto drawObject = [&](std::size_t i) {
            if (meshes[i].indexCount == 0) return;
            glProgramUniform1ui(program.id, objectLoc, GLuint(i));
            glProgramUniform1ui(program.id, baseLoc, meshes[i].triangleBase);
            const std::vector<std::uint32_t>& mats = scene.objects[i].mesh.materials;
            glProgramUniform1ui(program.id, materialLoc, mats.empty() ? 0u : mats.front());
            if (!userTextures.empty())
                glBindTextureUnit(GLuint(userTextureUnit(scene)),
                                  userTextures[userTextureOf(scene, scene.objects[i])]);
            glBindVertexArray(meshes[i].vao);
            glDrawElements(GL_TRIANGLES, meshes[i].indexCount, GL_UNSIGNED_INT, nullptr);
        };
        for (std::size_t i : opaque) drawObject(i);
        if (!transparent.empty()) {
            // Transparent objects: after every opaque one, farthest first (by
            // the distance from the eye to the centre of the object's bounds),
            // depth-tested against the opaque depth but not writing it, and
            // blended "over" into the colour (alpha = d; the frame's alpha stays
            // 1). The AOV targets are not blended: the last surface drawn wins.
            // Each object twice: its back faces (as the eye sees them), then its
            // front faces, which orders a convex object exactly. What this gets
            // wrong, and the ray tracer (front-to-back compositing of every
            // hit) does not: objects that intersect or interleave in depth, and
            // concave or self-overlapping meshes, whose triangles of one facing
            // blend in index order.
            std::vector<std::pair<float, std::size_t>> order;
            for (std::size_t i : transparent) {
                const Bounds b = bounds(scene.objects[i].mesh);
                const float d = b.empty() ? 0.0f : glm::length(0.5f * (b.min + b.max) - eye);
                order.push_back({-d, i});
            }
            std::stable_sort(order.begin(), order.end(),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
            glEnablei(GL_BLEND, kColour);
            glBlendFuncSeparatei(kColour, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
            glDepthMask(GL_FALSE);
            glEnable(GL_CULL_FACE);
            for (const auto& [negativeDistance, i] : order) {
                glCullFace(GL_FRONT);  // back faces first
                drawObject(i);
                glCullFace(GL_BACK);
                drawObject(i);
            }
            glDisable(GL_CULL_FACE);
            glDepthMask(GL_TRUE);
            glDisablei(GL_BLEND, kColour);
        }
        glCheck("glDrawElements");
    }

    // Reads one attachment straight into `out` (width*height*components
    // elements, already sized) and flips it in place: GL's row 0 is the
    // bottom, shadediff's the top. No per-frame allocation: on this kind of
    // machine first-touching 16 MB costs more than the readback itself.
    template <typename T>
    void readFlipped(GLuint fbo, int attachment, GLenum format, GLenum type, int components,
                     T* out) {
        glNamedFramebufferReadBuffer(fbo, GL_COLOR_ATTACHMENT0 + attachment);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadPixels(0, 0, width, height, format, type, out);
        glCheck("glReadPixels");
        const std::size_t stride = std::size_t(width) * components;
        rowScratch.resize(stride * sizeof(T));
        for (int y = 0; y < height / 2; ++y) {
            T* top = out + std::size_t(y) * stride;
            T* bottom = out + std::size_t(height - 1 - y) * stride;
            std::memcpy(rowScratch.data(), top, stride * sizeof(T));
            std::memcpy(top, bottom, stride * sizeof(T));
            std::memcpy(bottom, rowScratch.data(), stride * sizeof(T));
        }
    }
    std::vector<unsigned char> rowScratch;
    std::vector<float> normalScratch;  // RGBA normals as read, before dropping w
};

Rasterizer::Rasterizer(const Scene& scene, const Options& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
    Impl& r = *impl_;
    Clock::time_point start = Clock::now();
    r.context = acquireContext(options.backend);
    timings_.contextSeconds = secondsSince(start);
    timings_.renderer = r.context->describe();

    start = Clock::now();
    r.source = options.user ? generateUserProgram(scene, options.render, *options.user)
                            : generateProgram(scene, options.render);
    r.sources = {r.source.vertex, r.source.geometry, r.source.fragment};
    r.program = options.user ? buildUserProgram(r.source, *options.user)
                             : buildProgram(r.source, programCacheDir(options.programCache));
    timings_.compileSeconds = r.program.seconds;
    timings_.programFromCache = r.program.fromCache;
    r.upload();
    r.setUniforms(makeCameraModel(scene.camera, r.width, r.height));
    r.makeTargets();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    glFinish();
    glCheck("setup");
    timings_.samples = r.samples;
    timings_.setupSeconds = secondsSince(start);
}

Rasterizer::~Rasterizer() = default;

const std::vector<std::string>& Rasterizer::sources() const { return impl_->sources; }

std::vector<glm::vec2> Rasterizer::samplePositions() const {
    Impl& r = *impl_;
    if (r.samples <= 1) return {glm::vec2(0.5f)};
    std::vector<glm::vec2> out;
    glBindFramebuffer(GL_FRAMEBUFFER, r.msaaTarget.fbo);
    for (int i = 0; i < r.samples; ++i) {
        float p[2];
        glGetMultisamplefv(GL_SAMPLE_POSITION, GLuint(i), p);
        out.emplace_back(p[0], 1.0f - p[1]);  // GL: origin bottom-left, y up
    }
    glCheck("glGetMultisamplefv");
    return out;
}

void Rasterizer::setUniform(const std::string& name, unsigned value) {
    const GLint loc = glGetUniformLocation(impl_->program.id, name.c_str());
    if (loc >= 0) glProgramUniform1ui(impl_->program.id, loc, value);
    glCheck("glProgramUniform1ui");
}

Frame Rasterizer::draw() {
    Frame frame;
    draw(frame);
    return frame;
}

void Rasterizer::draw(Frame& frame) {
    Impl& r = *impl_;
    r.context->makeCurrent();  // another Rasterizer on this thread may have made its own current
    Clock::time_point start = Clock::now();
    if (r.samples > 1 || r.options.render.msaa > 1) {
        // Per-sample shading: the fragment program runs at every sample
        // position, so MSAA is supersampling at the GL's own positions and the
        // ray tracer can be its exact twin (plain MSAA would replicate the
        // colour shaded at the pixel centre to every covered sample).
        glEnable(GL_SAMPLE_SHADING);
        glMinSampleShading(1.0f);
        r.drawScene(r.msaaTarget.fbo, false);
        glDisable(GL_SAMPLE_SHADING);
        // Resolve: the mean of the samples (a box filter, like the ray tracer's spp).
        glBlitNamedFramebuffer(r.msaaTarget.fbo, r.resolveTarget.fbo, 0, 0, r.width, r.height, 0, 0,
                               r.width, r.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glCheck("glBlitNamedFramebuffer (MSAA resolve)");
    }
    r.drawScene(r.aovTarget.fbo, r.options.aovs);
    glFinish();
    timings_.drawSeconds = secondsSince(start);

    start = Clock::now();
    const bool aovs = r.options.aovs;
    if (frame.width != r.width || frame.height != r.height || frame.hasIds() != aovs ||
        frame.hasDepth() != aovs || frame.hasNormal() != aovs) {
        frame = Frame(r.width, r.height);
        if (aovs) frame.allocateAovs();
    }
    const GLuint colourFbo = r.resolveTarget.fbo ? r.resolveTarget.fbo : r.aovTarget.fbo;
    static_assert(sizeof(glm::vec4) == 4 * sizeof(float), "rgba is read as packed floats");
    r.readFlipped(colourFbo, kColour, GL_RGBA, GL_FLOAT, 4, &frame.rgba[0].x);
    if (!aovs) {
        timings_.readbackSeconds = secondsSince(start);
        return;
    }
    r.readFlipped(r.aovTarget.fbo, kObject, GL_RED_INTEGER, GL_UNSIGNED_INT, 1,
                  frame.objectId.data());
    r.readFlipped(r.aovTarget.fbo, kPrimitive, GL_RED_INTEGER, GL_UNSIGNED_INT, 1,
                  frame.primitiveId.data());
    r.readFlipped(r.aovTarget.fbo, kDepth, GL_RED, GL_FLOAT, 1, frame.depth.data());
    r.normalScratch.resize(frame.pixelCount() * 4);
    r.readFlipped(r.aovTarget.fbo, kNormal, GL_RGBA, GL_FLOAT, 4, r.normalScratch.data());
    for (std::size_t i = 0; i < frame.pixelCount(); ++i)
        frame.normal[i] = glm::vec3(r.normalScratch[4 * i], r.normalScratch[4 * i + 1],
                                    r.normalScratch[4 * i + 2]);
    // The program writes alpha 1 everywhere and the background is cleared
    // with alpha 1, as in the ray tracer (coverage is in the ids).
    timings_.readbackSeconds = secondsSince(start);
}

Frame render(const Scene& scene, const Options& options, Timings* timings) {
    Rasterizer r(scene, options);
    Frame f = r.draw();
    if (timings) *timings = r.timings();
    return f;
}

}  // namespace shadediff::raster
