// The diagnosis shader of `shadediff validate` (pipeline/validate.h): a user
// shader in the sd_* interface (docs/shader-interface.md) that implements
// the lecture's model correctly, with every catalogued student bug behind a
// switch. Bit k of the uniform `sdx_bugs` turns variant k on (the table in
// pipeline/validate.cpp, kVariants, names each bit and its catalogue id);
// with sdx_bugs = 0 it renders what shadediff's own model renders, which a
// test checks on every probe. Test support only: the shipped model
// (src/shading/model.glsl) has no switch.
//
// One text, three stages: per-fragment shading (phong mode, a fragment stage
// alone); with SDX_GOURAUD defined, per-vertex shading in the vertex stage
// and a fragment stage that picks front or back and applies the texture.

uniform uint sdx_bugs;
// The object's model matrix (world from object), set per object by the
// rasterizer for the normal variants; the view matrix of the interface's
// camera (the fragment stage's prelude declares it already).
uniform mat4 sdx_world_from_object;
#ifdef SD_VERTEX_STAGE
uniform mat4 u_viewFromWorld;
#endif

#define SDX_UNNORMALISED_NORMAL 0
#define SDX_UNCLAMPED_DIFFUSE 1
#define SDX_SPECULAR_NOT_GATED 2
#define SDX_OTHER_MODEL 3
#define SDX_OTHER_MODEL_4N 4
#define SDX_OTHER_MODEL_QUARTER_N 5
#define SDX_SAME_MODEL_4N 6
#define SDX_SAME_MODEL_QUARTER_N 7
#define SDX_REFLECT_SIGN 8
#define SDX_VIEW_FROM_ORIGIN 9
#define SDX_VIEW_UNNORMALISED 10
#define SDX_VIEW_REVERSED 11
#define SDX_NO_ATTENUATION 12
#define SDX_ATTENUATION_LINEAR_Q 13
#define SDX_ATTENUATION_REVERSED 14
#define SDX_ATTENUATION_SQUARED_D 15
#define SDX_SPOT_INVERTED 16
#define SDX_SPOT_RADIANS_VS_COS 17
#define SDX_SPOT_DEGREES_VS_COS 18
#define SDX_DIRECTIONAL_SIGN 19
#define SDX_AMBIENT_MISSING 20
#define SDX_GAMMA_POW 21
#define SDX_GAMMA_SRGB 22
#define SDX_TEXTURE_NOT_APPLIED 23
#define SDX_NORMAL_BY_MODEL 24
#define SDX_NORMAL_OBJECT_AS_WORLD 25
#define SDX_NORMAL_OBJECT_AS_VIEW 26
#define SDX_LIGHTS_IN_VIEW 27
#define SDX_SURFACE_IN_VIEW 28
#define SDX_SURFACE_IN_VIEW_EYE_ORIGIN 29
#define SDX_EYE_WORLD_IN_VIEW 30

bool sdxBug(int k) { return (sdx_bugs & (1u << uint(k))) != 0u; }

// The world normal N (unit) as a program that transforms normals wrongly
// would have it: back to object space (the transpose of the model's 3x3 is
// the inverse of the normal matrix), then by the model's 3x3 (normal-matrix),
// or not at all, lit as a world normal or as a view-space one
// (normal-not-transformed).
vec3 sdxNormal(vec3 N) {
    mat3 m = mat3(sdx_world_from_object);
    vec3 object = transpose(m) * N;
    object = length(object) > 0.0 ? normalize(object) : N;
    if (sdxBug(SDX_NORMAL_BY_MODEL)) return normalize(m * object);
    if (sdxBug(SDX_NORMAL_OBJECT_AS_WORLD)) return object;
    if (sdxBug(SDX_NORMAL_OBJECT_AS_VIEW)) return transpose(mat3(u_viewFromWorld)) * object;
    return N;
}

float sdxPow(float x, float e) {
    if (e <= 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    return pow(min(x, 1.0), e);
}

// The specular lobe S of the model asked (SD_REFLECTION), or of the other one.
float sdxLobe(vec3 N, vec3 L, vec3 V, float ns) {
    bool phong = SD_REFLECTION == SD_PHONG;
    if (sdxBug(SDX_OTHER_MODEL) || sdxBug(SDX_OTHER_MODEL_4N) ||
        sdxBug(SDX_OTHER_MODEL_QUARTER_N)) {
        phong = !phong;
        // Blinn-Phong's lobe with 4 n is close to Phong's with n.
        bool up = sdxBug(SDX_OTHER_MODEL_4N) == !phong;
        if (sdxBug(SDX_OTHER_MODEL_4N) || sdxBug(SDX_OTHER_MODEL_QUARTER_N))
            ns = up ? ns * 4.0 : ns * 0.25;
    }
    if (sdxBug(SDX_SAME_MODEL_4N)) ns *= 4.0;
    if (sdxBug(SDX_SAME_MODEL_QUARTER_N)) ns *= 0.25;
    if (phong) {
        vec3 R = sdxBug(SDX_REFLECT_SIGN) ? reflect(L, N) : reflect(-L, N);
        return sdxPow(max(dot(R, V), 0.0), ns);
    }
    vec3 h = L + V;
    if (!(length(h) > 1e-20)) return 0.0;
    return sdxPow(max(dot(N, normalize(h)), 0.0), ns);
}

float sdxSpot(SdLight l, vec3 L) {
    float cosTheta = dot(-L, l.direction);
    bool inside = cosTheta >= l.cos_cutoff;
    if (sdxBug(SDX_SPOT_INVERTED)) inside = !inside;
    if (sdxBug(SDX_SPOT_RADIANS_VS_COS)) inside = acos(clamp(cosTheta, -1.0, 1.0)) < l.cos_cutoff;
    if (sdxBug(SDX_SPOT_DEGREES_VS_COS))
        inside = degrees(acos(clamp(cosTheta, -1.0, 1.0))) < l.cos_cutoff;
    if (!inside) return 0.0;
    if (l.falloff == SD_SMOOTH && l.cos_inner > l.cos_cutoff)
        return smoothstep(l.cos_cutoff, l.cos_inner, cosTheta);
    if (l.falloff == SD_EXPONENT) return sdxPow(cosTheta, l.exponent);
    return 1.0;
}

float sdxAttenuation(vec3 k, vec3 toLight) {
    if (sdxBug(SDX_NO_ATTENUATION)) return 1.0;
    float d = length(toLight);
    if (sdxBug(SDX_ATTENUATION_SQUARED_D)) d = dot(toLight, toLight);
    float q = sdxBug(SDX_ATTENUATION_LINEAR_Q) ? d : d * d;
    float denominator = k.x + k.y * d + k.z * q;
    if (sdxBug(SDX_ATTENUATION_REVERSED)) denominator = k.z + k.y * d + k.x * q;
    return 1.0 / max(denominator, 1e-12);
}

// The colour at P with the facing-corrected normal N and diffuse
// reflectance kd, every light summed.
vec3 sdxShade(vec3 P, vec3 N, vec3 kd) {
    // space-mismatch: the point and normal in view space with the lights
    // or the eye still in world coordinates, or the other way round.
    vec3 eye = sd_eye;
    bool surfaceView = sdxBug(SDX_SURFACE_IN_VIEW) || sdxBug(SDX_SURFACE_IN_VIEW_EYE_ORIGIN) ||
                       sdxBug(SDX_EYE_WORLD_IN_VIEW);
    bool lightsView = sdxBug(SDX_LIGHTS_IN_VIEW) || sdxBug(SDX_EYE_WORLD_IN_VIEW);
    if (surfaceView) {
        P = (u_viewFromWorld * vec4(P, 1.0)).xyz;
        N = mat3(u_viewFromWorld) * N;
    }
    if (sdxBug(SDX_SURFACE_IN_VIEW_EYE_ORIGIN)) eye = vec3(0.0);
    vec3 V = normalize(eye - P);
    if (sdxBug(SDX_VIEW_FROM_ORIGIN)) V = normalize(-P);
    if (sdxBug(SDX_VIEW_UNNORMALISED)) V = eye - P;
    if (sdxBug(SDX_VIEW_REVERSED)) V = normalize(P - eye);
    vec3 c = sdxBug(SDX_AMBIENT_MISSING) ? vec3(0.0) : sd_material.ka * sd_ambient;
    for (int i = 0; i < sd_light_count; ++i) {
        SdLight l = sd_lights[i];
        if (lightsView) {
            l.position = (u_viewFromWorld * vec4(l.position, 1.0)).xyz;
            l.direction = mat3(u_viewFromWorld) * l.direction;
        }
        vec3 L;
        float a = 1.0;
        if (l.type == SD_DIRECTIONAL) {
            L = sdxBug(SDX_DIRECTIONAL_SIGN) ? l.direction : -l.direction;
        } else {
            vec3 toLight = l.position - P;
            L = length(toLight) > 1e-20 ? normalize(toLight) : N;
            a = sdxAttenuation(l.attenuation, toLight);
            if (l.type == SD_SPOT) a *= sdxSpot(l, L);
        }
        float nl = dot(N, L);
        bool lit = nl > 0.0;
        float diffuse = sdxBug(SDX_UNCLAMPED_DIFFUSE) ? nl : max(nl, 0.0);
        vec3 term = kd * l.diffuse * diffuse;
        if (lit || sdxBug(SDX_SPECULAR_NOT_GATED))
            term += sd_material.ks * l.specular * sdxLobe(N, L, V, sd_material.ns);
        c += a * term;
    }
    return c;
}

vec3 sdxEncode(vec3 c) {
    if (sdxBug(SDX_GAMMA_POW)) return pow(max(c, vec3(0.0)), vec3(1.0 / 2.2));
    if (sdxBug(SDX_GAMMA_SRGB)) {
        vec3 x = max(c, vec3(0.0));
        return mix(1.055 * pow(x, vec3(1.0 / 2.4)) - 0.055, 12.92 * x,
                   vec3(lessThanEqual(x, vec3(0.0031308))));
    }
    return c;
}

vec3 sdxTexel() {
    if (!sd_has_texture || sdxBug(SDX_TEXTURE_NOT_APPLIED)) return vec3(1.0);
    return texture(sd_texture, sd_uv).rgb;
}

#if defined(SD_FRAGMENT_STAGE) && !defined(SDX_GOURAUD)
void main() {
    vec3 N = sdxNormal(sdxBug(SDX_UNNORMALISED_NORMAL) ? sd_normal : normalize(sd_normal));
    if (SD_TWO_SIDED && !gl_FrontFacing) N = -N;
    sd_colour = vec4(sdxEncode(sdxShade(sd_position, N, sd_material.kd * sdxTexel())), 1.0);
}
#elif defined(SD_VERTEX_STAGE)
out vec3 sdx_front, sdx_back, sdx_frontRest, sdx_backRest;
void main() {
    vec3 N = sdxNormal(sdxBug(SDX_UNNORMALISED_NORMAL) ? sd_in_normal : normalize(sd_in_normal));
    vec3 B = SD_TWO_SIDED ? -N : N;
    sdx_front = sdxShade(sd_in_position, N, sd_material.kd);
    sdx_back = sdxShade(sd_in_position, B, sd_material.kd);
    sdx_frontRest = sdxShade(sd_in_position, N, vec3(0.0));
    sdx_backRest = sdxShade(sd_in_position, B, vec3(0.0));
}
#else
in vec3 sdx_front, sdx_back, sdx_frontRest, sdx_backRest;
void main() {
    vec3 full = gl_FrontFacing ? sdx_front : sdx_back;
    vec3 rest = gl_FrontFacing ? sdx_frontRest : sdx_backRest;
    sd_colour = vec4(sdxEncode(rest + sdxTexel() * (full - rest)), 1.0);
}
#endif
