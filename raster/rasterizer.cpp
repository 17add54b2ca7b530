#include "raster/rasterizer.h"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "raster/gl_check.h"
#include "raster/gl_context.h"
#include "raster/program.h"
#include "src/scene/camera.h"
#include "src/shading/model.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace shadediff::raster {
namespace {

// Colour attachments of the single-sample pass (program.h's fragment
// outputs): kDepth only without the normal, which carries the depth in w.
enum Attachment { kColour = 0, kId, kDepth, kNormal, kAttachmentCount };

// GL_MESA_pack_invert (glext.h; glad loads core GL only): glReadPixels
// writes the rows top first, so no flip is needed after it.
constexpr GLenum kPackInvertMesa = 0x8758;

bool hasExtension(const char* name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
        const GLubyte* e = glGetStringi(GL_EXTENSIONS, GLuint(i));
        if (e && std::strcmp(reinterpret_cast<const char*>(e), name) == 0) return true;
    }
    return false;
}

struct GpuMesh {
    GLuint vao = 0, vertexBuffer = 0, indexBuffer = 0;
    GLsizei indexCount = 0;
    GLuint triangleBase = 0;  // this object's first entry in the triangle-material buffer
};

// Bytes per sample of the render-target formats used here.
std::size_t bytesPerSample(GLenum format) { return format == GL_RGBA32F ? 16 : 4; }

// A framebuffer with its attachments; release() hands the textures back to
// the context's pool (gl_context.h) for the next Rasterizer.
struct Target {
    struct Texture {
        GLuint id;
        GLenum format;
        int samples;
    };
    GLuint fbo = 0;
    std::vector<Texture> textures;
    int width = 0, height = 0;

    // A texture from the pool, else a new one; attached by the caller.
    GLuint add(ContextPool& pool, GLenum format, int samples) {
        GLuint t = pool.takeTexture(format, width, height, samples);
        if (!t) {
            glCreateTextures(samples > 1 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D, 1, &t);
            if (samples > 1)
                glTextureStorage2DMultisample(t, samples, format, width, height, GL_TRUE);
            else
                glTextureStorage2D(t, 1, format, width, height);
            glCheck("glTextureStorage2D");
        }
        textures.push_back({t, format, samples});
        return t;
    }
    void release(ContextPool& pool) {
        for (const Texture& t : textures)
            pool.giveTexture(t.id, t.format, width, height, t.samples,
                             std::size_t(width) * height * t.samples * bytesPerSample(t.format));
        if (fbo) glDeleteFramebuffers(1, &fbo);
        textures.clear();
        fbo = 0;
    }
};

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
    GLuint lightBuffer = 0;  // past kInlineLights lights (program.h): their records
    // Scene-wide triangle ids (the id AOV): object i's triangles are
    // idBase[i] .. idBase[i + 1] - 1; kNoHit is never one.
    std::vector<std::uint32_t> idBase;
    bool programPooled = false;  // a generated program: handed back to the pool, not deleted
    bool packInvert = false;     // GL_MESA_pack_invert: readback writes rows top first
    // The id AOV in the colour's alpha (ProgramOutputs::idInAlpha): no id
    // target. Generated programs, one sample, opaque scenes under 2^24
    // triangles; the background's alpha is cleared to -1 (no hit).
    bool idInAlpha = false;
    Target aovTarget;      // single sample: colour + every AOV (the only pass when msaa == 1)
    Target msaaTarget;     // msaa > 1: colour + depth, multisampled
    Target resolveTarget;  // msaa > 1: the resolved colour
    int samples = 1;
    std::vector<std::string> aovTargets;  // Timings::aovTargets
    bool warmingUp = false;               // Rasterizer::warmUp: the passes clipped to one pixel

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
        glDeleteBuffers(1, &lightBuffer);
        aovTarget.release(context->pool);
        msaaTarget.release(context->pool);
        resolveTarget.release(context->pool);
        if (program.id) {
            if (programPooled)
                context->pool.giveProgram(program.id, source.key);
            else
                glDeleteProgram(program.id);
        }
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
        if (lightsInBuffer(scene, options.liveValues) && !options.user) {  // generated only
            const std::vector<float> lights = lightRecords(scene);
            glCreateBuffers(1, &lightBuffer);
            glNamedBufferStorage(lightBuffer, GLsizeiptr(lights.size() * sizeof(float)),
                                 lights.data(), 0);
        }
        std::vector<std::uint32_t> triangleMaterials;
        // 2^32 - 1 triangles would take more memory than any scene the loader
        // accepts (src/limits); checked all the same, as kNoHit must stay free.
        idBase.assign(1, 0);
        for (const Object& o : scene.objects) {
            const std::uint64_t next = std::uint64_t(idBase.back()) + o.mesh.triangles.size();
            if (next >= kNoHit)
                throw Error(ExitCode::RenderFailure,
                            "raster: more than 2^32 - 2 triangles in one scene");
            idBase.push_back(std::uint32_t(next));
        }
        for (const Object& o : scene.objects) {
            const Mesh& mesh = o.mesh;
            GpuMesh g;
            g.triangleBase = GLuint(triangleMaterials.size());
            triangleMaterials.insert(triangleMaterials.end(), mesh.materials.begin(),
                                     mesh.materials.end());
            // Interleaved: position (3 floats), normal (3 floats), material
            // (uint), texture coordinates (2 floats; 0 where the mesh has none),
            // and the triangle the vertex provokes (program.cpp, a_triangle).
            constexpr std::size_t kWords = 10;
            const std::vector<std::uint32_t> vertexMaterial = vertexMaterials(mesh);
            // Kept on the thread across Rasterizers (as its context is): a fresh
            // buffer of the bunny's size page-faults in for longer than it takes
            // to fill.
            thread_local std::vector<std::uint32_t> vertices;
            vertices.assign(mesh.positions.size() * kWords, 0u);
            const bool uv = mesh.texcoords.size() == mesh.positions.size();
            for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
                std::memcpy(&vertices[kWords * i], &mesh.positions[i], 12);
                std::memcpy(&vertices[kWords * i + 3], &mesh.normals[i], 12);
                vertices[kWords * i + 6] = vertexMaterial[i];
                if (uv) std::memcpy(&vertices[kWords * i + 7], &mesh.texcoords[i], 8);
                vertices[kWords * i + 9] = kNoHit;
            }
            // Where the program reads it (ProgramSource::triangleInput), every
            // triangle gets a last (provoking) vertex of its own, which carries
            // its index: a copy of its last vertex where an earlier triangle
            // has that one. The triangle's vertices keep their values
            // and their order, so what is drawn is the same to the bit.
            thread_local std::vector<std::uint32_t> indices;  // as `vertices`
            indices.resize(mesh.triangles.size() * 3);
            static_assert(sizeof(glm::uvec3) == 12, "triangles are read as packed indices");
            if (!indices.empty())
                std::memcpy(indices.data(), mesh.triangles.data(), indices.size() * 4);
            // At most one copy per triangle: one allocation, not a growth per doubling.
            if (source.triangleInput)
                vertices.reserve(vertices.size() + mesh.triangles.size() * kWords);
            for (std::size_t t = 0; t < mesh.triangles.size() && source.triangleInput; ++t) {
                const glm::uvec3& tri = mesh.triangles[t];
                std::uint32_t last = tri.z;
                if (vertices[kWords * last + 9] != kNoHit) {
                    std::uint32_t copy[kWords];
                    std::memcpy(copy, &vertices[kWords * last], sizeof copy);
                    last = std::uint32_t(vertices.size() / kWords);
                    vertices.insert(vertices.end(), copy, copy + kWords);
                }
                vertices[kWords * last + 9] = std::uint32_t(t);
                indices[3 * t] = tri.x;
                indices[3 * t + 1] = tri.y;
                indices[3 * t + 2] = last;
            }
            g.indexCount = GLsizei(mesh.triangles.size() * 3);
            glCreateBuffers(1, &g.vertexBuffer);
            glNamedBufferStorage(g.vertexBuffer,
                                 GLsizeiptr(std::max<std::size_t>(vertices.size(), 1) * 4),
                                 vertices.empty() ? nullptr : vertices.data(), 0);
            glCreateBuffers(1, &g.indexBuffer);
            glNamedBufferStorage(g.indexBuffer,
                                 GLsizeiptr(std::max<std::size_t>(g.indexCount, 1) * 4),
                                 indices.empty() ? nullptr : indices.data(), 0);
            glCreateVertexArrays(1, &g.vao);
            glVertexArrayVertexBuffer(g.vao, 0, g.vertexBuffer, 0, kWords * 4);
            glVertexArrayElementBuffer(g.vao, g.indexBuffer);
            for (GLuint a = 0; a < 5; ++a) {
                glEnableVertexArrayAttrib(g.vao, a);
                glVertexArrayAttribBinding(g.vao, a, 0);
            }
            glVertexArrayAttribFormat(g.vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
            glVertexArrayAttribFormat(g.vao, 1, 3, GL_FLOAT, GL_FALSE, 12);
            glVertexArrayAttribIFormat(g.vao, 2, 1, GL_UNSIGNED_INT, 24);
            glVertexArrayAttribFormat(g.vao, 3, 2, GL_FLOAT, GL_FALSE, 28);
            glVertexArrayAttribIFormat(g.vao, 4, 1, GL_UNSIGNED_INT, 36);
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
        const GLenum formats[kAttachmentCount] = {GL_RGBA32F, GL_R32UI, GL_R32F, GL_RGBA32F};
        ContextPool& pool = context->pool;
        for (Target* t : {&aovTarget, &msaaTarget, &resolveTarget}) {
            t->width = width;
            t->height = height;
        }
        // The single-sample pass: the only one without MSAA; with MSAA, the
        // AOVs' pass, so none where they are not wanted.
        if (requested == 1 || options.aovs) {
            glCreateFramebuffers(1, &aovTarget.fbo);
            GLenum drawBuffers[kAttachmentCount];
            for (int a = 0; a < kAttachmentCount; ++a) {
                drawBuffers[a] = GL_NONE;
                if (a != kColour && !options.aovs) continue;
                if (a == kId && idInAlpha) continue;
                if (a == (options.normals ? kDepth : kNormal)) continue;
                glNamedFramebufferTexture(aovTarget.fbo, GL_COLOR_ATTACHMENT0 + a,
                                          aovTarget.add(pool, formats[a], 1), 0);
                drawBuffers[a] = GL_COLOR_ATTACHMENT0 + a;
                if (a != kColour)
                    aovTargets.push_back(a == kId ? "id" : a == kDepth ? "depth" : "normal");
            }
            if (options.aovs && idInAlpha) aovTargets.insert(aovTargets.begin(), "id in alpha");
            glNamedFramebufferTexture(aovTarget.fbo, GL_DEPTH_ATTACHMENT,
                                      aovTarget.add(pool, GL_DEPTH_COMPONENT32F, 1), 0);
            glNamedFramebufferDrawBuffers(aovTarget.fbo, options.aovs ? kAttachmentCount : 1,
                                          drawBuffers);
            checkComplete(aovTarget.fbo, "AOV");
        }
        if (requested > 1) {
            glCreateFramebuffers(1, &msaaTarget.fbo);
            glNamedFramebufferTexture(msaaTarget.fbo, GL_COLOR_ATTACHMENT0,
                                      msaaTarget.add(pool, GL_RGBA32F, requested), 0);
            glNamedFramebufferTexture(msaaTarget.fbo, GL_DEPTH_ATTACHMENT,
                                      msaaTarget.add(pool, GL_DEPTH_COMPONENT32F, requested), 0);
            // Only colour: the program's other outputs go nowhere in this pass.
            glNamedFramebufferDrawBuffer(msaaTarget.fbo, GL_COLOR_ATTACHMENT0);
            checkComplete(msaaTarget.fbo, "multisample");
            glGetNamedFramebufferParameteriv(msaaTarget.fbo, GL_SAMPLES, &samples);
            glCreateFramebuffers(1, &resolveTarget.fbo);
            glNamedFramebufferTexture(resolveTarget.fbo, GL_COLOR_ATTACHMENT0,
                                      resolveTarget.add(pool, GL_RGBA32F, 1), 0);
            checkComplete(resolveTarget.fbo, "resolve");
        }
        glCheck("creating framebuffers");
    }

    void drawScene(GLuint fbo, bool clearAovs) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, width, height);
        const glm::vec4 background(scene.image.background, 1.0f);
        if (!(idInAlpha && clearAovs))
            glClearNamedFramebufferfv(fbo, GL_COLOR, kColour, &background.x);
        // The depth and normal targets are not cleared: where nothing is
        // drawn the id says so, and the readback writes the frame's "no hit"
        // values there (depth +inf, normal 0) in place of what the target
        // held. Only the ids' own target is; with the id in the colour's
        // alpha not even the colour (coverage is the depth buffer's, and the
        // readback writes the background where nothing was drawn).
        if (clearAovs && !idInAlpha) {
            const GLuint noHit[4] = {kNoHit, kNoHit, kNoHit, kNoHit};
            glClearNamedFramebufferuiv(fbo, GL_COLOR, kId, noHit);
        }
        const float one = 1.0f;
        glClearNamedFramebufferfv(fbo, GL_DEPTH, 0, &one);
        glUseProgram(program.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, materialBuffer);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, triangleMaterialBuffer);
        if (lightBuffer) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, lightBuffer);
        const GLint idLoc = glGetUniformLocation(program.id, "u_idBase");
        const GLint baseLoc = glGetUniformLocation(program.id, "u_triangleBase");
        const GLint materialLoc = glGetUniformLocation(program.id, "u_objectMaterial");
        // A user program's object-space view (validate's diagnosis shader).
        const GLint modelLoc = glGetUniformLocation(program.id, "sdx_world_from_object");
        for (std::size_t i = 0; i < textures.size(); ++i) glBindTextureUnit(GLuint(i), textures[i]);
        auto drawObject = [&](std::size_t i) {
            if (meshes[i].indexCount == 0) return;
            glProgramUniform1ui(program.id, idLoc, idBase[i]);
            glProgramUniform1ui(program.id, baseLoc, meshes[i].triangleBase);
            const std::vector<std::uint32_t>& mats = scene.objects[i].mesh.materials;
            glProgramUniform1ui(program.id, materialLoc, mats.empty() ? 0u : mats.front());
            if (modelLoc >= 0) {
                const glm::mat4 model = worldFromObject(scene.objects[i].transform);
                glProgramUniformMatrix4fv(program.id, modelLoc, 1, GL_FALSE, &model[0][0]);
            }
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

    // Reads rows [y0, y1) (shadediff's: top first) of one attachment (-1:
    // the depth buffer) straight into `out` (width*height*components
    // elements, already sized; the rows land at their place in it). GL's row
    // 0 is the bottom: with GL_MESA_pack_invert the GL writes them top
    // first; else they are flipped in place. No per-frame allocation: on
    // this kind of machine first-touching 16 MB costs more than the readback.
    template <typename T>
    void readRows(GLuint fbo, int attachment, GLenum format, GLenum type, int components, T* out,
                  int y0, int y1) {
        if (attachment >= 0) glNamedFramebufferReadBuffer(fbo, GL_COLOR_ATTACHMENT0 + attachment);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        if (packInvert) glPixelStorei(kPackInvertMesa, GL_TRUE);
        const std::size_t stride = std::size_t(width) * components;
        T* first = out + std::size_t(y0) * stride;
        glReadPixels(0, height - y1, width, y1 - y0, format, type, first);
        if (packInvert) glPixelStorei(kPackInvertMesa, GL_FALSE);
        glCheck("glReadPixels");
        if (packInvert) return;
        rowScratch.resize(stride * sizeof(T));
        for (int a = 0, b = y1 - y0 - 1; a < b; ++a, --b) {
            T* top = first + std::size_t(a) * stride;
            T* bottom = first + std::size_t(b) * stride;
            std::memcpy(rowScratch.data(), top, stride * sizeof(T));
            std::memcpy(top, bottom, stride * sizeof(T));
            std::memcpy(bottom, rowScratch.data(), stride * sizeof(T));
        }
    }

    // The AOVs of pixels [begin, end) as read, made the frame's in one pass:
    // the scene-wide triangle id (the colour's alpha as a float where
    // `depthBuffer` says a fragment was drawn, alpha then 1; or
    // frame.primitiveId as read, kNoHit where nothing was) split into object
    // and primitive within it; `normalDepth` (the normal target: xyz, depth)
    // into normal and depth, or null where frame.depth was read by itself.
    // Where nothing was hit: ids kNoHit, depth +inf, normal 0, and with the
    // id in the alpha the background colour (the targets other than the
    // ids' and the depth buffer are not cleared: what they hold there is
    // stale).
    void unpackAovs(Frame& frame, const float* normalDepth, const float* depthBuffer,
                    std::size_t begin, std::size_t end) const {
        const glm::vec4 background(scene.image.background, 1.0f);
        const float far = std::numeric_limits<float>::infinity();
        std::uint32_t o = 0;  // the object of the last pixel: neighbours mostly share it
        for (std::size_t i = begin; i < end; ++i) {
            std::uint32_t id = frame.primitiveId[i];
            if (idInAlpha) {
                if (depthBuffer[i] < 1.0f) {
                    id = std::uint32_t(frame.rgba[i].w);
                    frame.rgba[i].w = 1.0f;
                } else {
                    id = kNoHit;
                    frame.rgba[i] = background;
                }
            }
            if (id == kNoHit) {
                frame.objectId[i] = frame.primitiveId[i] = kNoHit;
                frame.depth[i] = far;
                if (normalDepth) frame.normal[i] = glm::vec3(0.0f);
                continue;
            }
            if (id < idBase[o] || id >= idBase[o + 1])
                o = std::uint32_t(std::upper_bound(idBase.begin(), idBase.end(), id) -
                                  idBase.begin() - 1);
            frame.objectId[i] = o;
            frame.primitiveId[i] = id - idBase[o];
            if (normalDepth) {
                const float* n4 = normalDepth + 4 * i;
                frame.normal[i] = glm::vec3(n4[0], n4[1], n4[2]);
                frame.depth[i] = n4[3];
            }
        }
    }
    std::vector<unsigned char> rowScratch;
};

Rasterizer::Rasterizer(const Scene& scene, const Options& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
    Impl& r = *impl_;
    Clock::time_point start = Clock::now();
    r.context = acquireContext(options.backend);
    timings_.contextSeconds = secondsSince(start);
    timings_.renderer = r.context->describe();

    start = Clock::now();
    ProgramOutputs outputs;
    outputs.ids = outputs.depth = options.aovs;
    bool opaque = true;
    for (const Object& o : scene.objects) opaque = opaque && !transparentObject(scene, o);
    outputs.idInAlpha = r.idInAlpha = options.aovs && !options.user && options.render.msaa <= 1 &&
                                      opaque && scene.triangleCount() < (std::size_t(1) << 24);
    outputs.normal = options.aovs && options.normals;
    r.source = options.user ? generateUserProgram(scene, options.render, *options.user)
                            : generateProgram(scene, options.render, outputs, options.liveValues);
    r.sources = {r.source.vertex, r.source.geometry, r.source.fragment};
    if (options.user) {
        r.program = buildUserProgram(r.source, *options.user);
    } else {
        // A generated program's uniforms are all set below and at each
        // draw, so one an earlier Rasterizer left with the context serves.
        r.programPooled = true;
        r.program.id = r.context->pool.takeProgram(r.source.key);
        timings_.programReused = r.program.id != 0;
        if (!r.program.id)
            r.program = buildProgram(r.source, programCacheDir(options.programCache));
    }
    timings_.compileSeconds = r.program.seconds;
    timings_.programFromCache = r.program.fromCache;
    r.packInvert = hasExtension("GL_MESA_pack_invert");
    r.upload();
    r.setUniforms(makeCameraModel(scene.camera, r.width, r.height));
    r.makeTargets();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    glProvokingVertex(GL_LAST_VERTEX_CONVENTION);  // a_triangle's vertex (upload)
    glFinish();
    glCheck("setup");
    timings_.samples = r.samples;
    timings_.aovTargets = r.aovTargets;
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
    if (r.warmingUp) {
        glEnable(GL_SCISSOR_TEST);  // clears, draws and the MSAA blit alike
        glScissor(0, 0, 1, 1);
    }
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
    if (r.aovTarget.fbo) r.drawScene(r.aovTarget.fbo, r.options.aovs);
    if (r.warmingUp) glDisable(GL_SCISSOR_TEST);
    glFinish();
    timings_.drawSeconds = secondsSince(start);

    start = Clock::now();
    const bool aovs = r.options.aovs, normals = aovs && r.options.normals;
    if (frame.width != r.width || frame.height != r.height || frame.hasIds() != aovs ||
        frame.hasDepth() != aovs || frame.hasNormal() != normals) {
        frame = Frame(r.width, r.height);
        if (aovs) frame.allocateAovs();
        if (!normals) frame.normal = {};
    }
    if (r.warmingUp) return;  // no readback: what it needs is made in the first frame's
    const GLuint colourFbo = r.resolveTarget.fbo ? r.resolveTarget.fbo : r.aovTarget.fbo;
    static_assert(sizeof(glm::vec4) == 4 * sizeof(float), "rgba is read as packed floats");
    // The normal target as read (normal xyz, depth w) and the depth buffer
    // (coverage, with the id in the alpha), kept on the thread across
    // Rasterizers as its context is: fresh, they page-fault in.
    thread_local std::vector<float> normalDepth, depthBuffer;
    if (normals) normalDepth.resize(frame.pixelCount() * 4);
    if (aovs && r.idInAlpha) depthBuffer.resize(frame.pixelCount());
    // In bands of rows: while the GL copies out one band, a worker thread
    // unpacks the one before (both passes are bound by memory traffic).
    const std::size_t w = std::size_t(r.width);
    const int bands = aovs ? std::min(8, r.height) : 1;
    // Isolated: while it waits, this thread runs only the unpacking, never a
    // task of the caller's (run's comparisons), which would land in this
    // frame's readback time.
    tbb::this_task_arena::isolate([&] {
        tbb::task_group unpacking;
        try {
            for (int b = 0; b < bands; ++b) {
                const int y0 = r.height * b / bands, y1 = r.height * (b + 1) / bands;
                r.readRows(colourFbo, kColour, GL_RGBA, GL_FLOAT, 4, &frame.rgba[0].x, y0, y1);
                if (!aovs) break;
                if (r.idInAlpha)
                    r.readRows(r.aovTarget.fbo, -1, GL_DEPTH_COMPONENT, GL_FLOAT, 1,
                               depthBuffer.data(), y0, y1);
                else
                    r.readRows(r.aovTarget.fbo, kId, GL_RED_INTEGER, GL_UNSIGNED_INT, 1,
                               frame.primitiveId.data(), y0, y1);
                if (normals)
                    r.readRows(r.aovTarget.fbo, kNormal, GL_RGBA, GL_FLOAT, 4, normalDepth.data(),
                               y0, y1);
                else
                    r.readRows(r.aovTarget.fbo, kDepth, GL_RED, GL_FLOAT, 1, frame.depth.data(), y0,
                               y1);
                // Pointers, not the thread_local vectors: the task runs on another thread.
                const float* nd = normals ? normalDepth.data() : nullptr;
                const float* db = depthBuffer.data();
                unpacking.run([&r, &frame, nd, db, y0, y1, w] {
                    r.unpackAovs(frame, nd, db, y0 * w, y1 * w);
                });
            }
        } catch (...) {
            unpacking.wait();
            throw;
        }
        unpacking.wait();
    });
    timings_.aovValuesRead = aovs ? frame.pixelCount() * (normals ? 3 : 2) : 0;
    timings_.readbackSeconds = secondsSince(start);
}

void Rasterizer::warmUp(Frame& frame) {
    const Timings kept = timings_;
    impl_->warmingUp = true;
    try {
        draw(frame);
    } catch (...) {
        impl_->warmingUp = false;
        glDisable(GL_SCISSOR_TEST);
        throw;
    }
    impl_->warmingUp = false;
    timings_ = kept;  // a warm-up is not a frame
}

Frame render(const Scene& scene, const Options& options, Timings* timings) {
    Rasterizer r(scene, options);
    Frame f = r.draw();
    if (timings) *timings = r.timings();
    return f;
}

}  // namespace shadediff::raster
