// A user's complete GLSL program, as written (its own #version, attributes,
// output, uniforms and main), drawn by the rasterizer through a table that
// maps the program's names to shadediff's quantities (the bindings file of
// docs/shader-interface.md, read by pipeline/bindings.h). Meshes are drawn
// in object space, each object with its model matrix; lights, eye and
// camera are set through the uniforms the table names. Colour only: the
// program's output is the frame's RGB (linear), coverage is the caller's.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "raster/rasterizer.h"
#include "src/image/frame.h"
#include "src/scene/scene.h"
#include "src/util/error.h"

namespace shadediff::raster {

// What a uniform can be bound to. Matrices: model = world from object,
// view = view from world (gluLookAt), projection = clip from view;
// normal matrices are the inverse transpose of the 3x3 of model (or of
// model_view). Light quantities are per light (UniformBinding::lights).
enum class Quantity {
    Zero,
    One,  // constants: 0 or 1 in every component (identity for matrices)
    Model,
    View,
    Projection,
    ModelView,
    ModelViewProjection,
    NormalMatrix,
    NormalMatrixView,
    Eye,      // world space
    Ambient,  // Ia, linear RGB
    LightCount,
    PointLightCount,
    SpotLightCount,
    DirectionalLightCount,
    // per light
    LightType,  // 0 point, 1 directional, 2 spot (the sd_* interface's SD_POINT, ...)
    LightPosition,
    LightPositionView,
    LightDirection,
    LightDirectionView,
    LightDiffuse,
    LightSpecular,
    LightAttenuation,
    LightKc,
    LightKl,
    LightKq,
    LightCosCutoff,
    LightCosInner,
    LightCutoffDegrees,
    LightInnerDegrees,
    LightExponent,
    LightFalloff,  // 0 hard, 1 smoothstep, 2 exponent
    // per material (the material of the triangles drawn)
    MaterialKa,
    MaterialKd,
    MaterialKs,
    MaterialNs,
    MaterialRoughness,
    MaterialD,
    Texture,
    HasTexture,
};

// The quantity's name in a bindings file ("model", "normal_matrix", "kc",
// "ka", "texture"); per-light names without their list ("position").
const char* toString(Quantity q);
bool isLightQuantity(Quantity q);
bool isMaterialQuantity(Quantity q);  // "material.ka" in a bindings file (and texture, has_texture)

// Which list of the scene's lights a per-light quantity indexes.
enum class LightList { All, Point, Spot, Directional };
const char* toString(LightList l);  // "lights", "point_lights", "spot_lights", "directional_lights"

struct UniformBinding {
    // The program's uniform: "viewPos", "material.shininess", "pointLights[].constant"
    // ("[]" stands for each element, its index the light's).
    std::string name;
    Quantity quantity = Quantity::Zero;
    std::string quantityText;  // as the bindings file wrote it, for messages
    LightList lights = LightList::All;
    int lightIndex = -1;   // a fixed light ("lights[0].position"); -1: the name's [] index
    SourceLocation where;  // the binding in the bindings file
};

// Object space. normal: the object-space direction of the mesh's normal, of
// the length the normal matrix maps to 1 (so that normal_matrix * normal,
// interpolated, is the reference's interpolated world normal); uv: 0 where
// the mesh has none.
enum class Attribute { Position, Normal, Uv };
const char* toString(Attribute a);  // "position", "normal", "uv"

struct BoundProgram {
    std::string vertex, vertexFile;      // GLSL as written (#version 330 core or later)
    std::string fragment, fragmentFile;  // idem
    std::string bindingsFile;            // for messages
    struct AttributeBinding {
        std::string name;
        Attribute attribute;
        SourceLocation where;
    };
    std::vector<AttributeBinding> attributes;
    std::string output;  // the fragment output that is the colour (linear RGB)
    SourceLocation outputWhere;
    std::vector<UniformBinding> uniforms;
};

// What went wrong with a program: the verdicts of `validate --submissions`.
enum class ProgramFault { Compile, Link, Binding };
class ProgramError : public Error {
public:
    ProgramError(ProgramFault fault, SourceLocation where, const std::string& message)
        : Error(ExitCode::BadInput, std::move(where), message), fault_(fault) {}
    ProgramFault fault() const { return fault_; }

private:
    ProgramFault fault_;
};

// A per-light quantity's value for an entry past the scene's lights of its
// list (fixed-size arrays such as pointLights[4]): black, kc = 1, kl = kq =
// 0, direction (0, -1, 0), a 45 degree cone with a 30 degree inner edge,
// exponent 1, hard falloff: finite everywhere, and no light.
Light missingLight();

// Compiles and links the program, checks the bindings against what it
// declares, draws `scene` at width x height. Throws ProgramError (exit 4)
// at the user's file:line:col for a compile error, at the program for a
// link error, and for a binding: at the bindings file for a name the
// program does not declare or a quantity of the wrong type, at the shader
// for a declared attribute or uniform the bindings leave unbound; both
// names in the message. Error(RenderFailure) when no GL context can be made.
Frame renderBoundProgram(const Scene& scene, const BoundProgram& program, int width, int height,
                         Backend backend = Backend::OSMesa);

}  // namespace shadediff::raster
