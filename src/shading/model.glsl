// The local illumination model of shadediff (DESIGN.md, "The shading model"),
// written once. This file is valid GLSL 4.50 and valid C++ with GLM:
//   - GLSL: the rasterizer prepends "#define Real float" and "#define Vec3 vec3".
//   - C++:  src/shading/model.h includes it twice, with Real/Vec3 = float/vec3
//           (the ray tracer) and double/dvec3 (the oracle for numerical tests).
// Rules inside: GLSL wins. Parameters by value, no references, templates,
// overloading on Real, or in/out; only built-ins both languages have. Literals
// are written Real(0.5) rather than 0.5f so that the double build keeps them
// exact and GLSL still sees plain float constants.
//
// All vectors are world space. N is the unit shading normal, already turned
// towards the viewer's side where two-sided lighting applies (facingNormal), V
// the unit vector from the shaded point to the eye. Colours are linear RGB and
// never clamped here, except the final guard against overflow (finish()).

// C++ defines SD_INLINE as `inline` (the functions live in a header); GLSL
// has no such keyword.
#ifndef SD_INLINE
#define SD_INLINE
#endif

// Light types, spot falloffs, reflection models: the integers both sides use.
#define SD_LIGHT_POINT 0
#define SD_LIGHT_DIRECTIONAL 1
#define SD_LIGHT_SPOT 2
#define SD_SPOT_HARD 0
#define SD_SPOT_SMOOTHSTEP 1
#define SD_SPOT_EXPONENT 2
#define SD_REFLECTION_PHONG 0
#define SD_REFLECTION_BLINN 1

// Smallest denominator of the attenuation a = 1 / (kc + kl d + kq d^2): a light
// closer than ~1e-6 units to a surface under pure inverse-square falloff is
// clamped instead of giving Inf.
#define SD_MIN_ATTENUATION_DENOMINATOR Real(1.0e-12)
// Below this length a vector has no direction (the half vector when L = -V,
// the light vector when the light sits on the shaded point).
#define SD_MIN_LENGTH Real(1.0e-20)
// Largest finite colour component we return (just under FLT_MAX).
#define SD_MAX_RADIANCE Real(3.0e38)

// The model's inputs, each written once as a field list: X(type, name) per
// field. The structs below, the rasterizer's generated constants and material
// records, the stability cases and the compute shader's unpacking are all
// expanded from these lists, so a new field is added here (and where the
// scene's value is converted: toShadingMaterial / toShadingLight in
// model.h) and nowhere else.
//   ShadingMaterial: ka, kd, ks reflectances (linear RGB; kd already times
//     map_Kd where textured), ns the specular exponent (>= 0), illum 0 (kd
//     only), 1 (ambient + diffuse) or 2 (all).
//   ShadingLight: type SD_LIGHT_*; position (point, spot; world); direction
//     (unit; directional: the way light travels; spot: the cone axis);
//     diffuse Id and specular Is (linear RGB); attenuation (kc, kl, kq), not
//     all zero; falloff SD_SPOT_*; cosCutoff = cos(cutoff_deg); cosInner =
//     cos(inner_deg) (SD_SPOT_SMOOTHSTEP); exponent (SD_SPOT_EXPONENT, >= 0).
#define SD_MATERIAL_FIELDS(X) X(Vec3, ka) X(Vec3, kd) X(Vec3, ks) X(Real, ns) X(int, illum)
#define SD_LIGHT_FIELDS(X)                                                              \
    X(int, type) X(Vec3, position) X(Vec3, direction) X(Vec3, diffuse) X(Vec3, specular) \
    X(Vec3, attenuation) X(int, falloff) X(Real, cosCutoff) X(Real, cosInner) X(Real, exponent)
#define SD_DECLARE_FIELD(T, name) T name;

struct ShadingMaterial {
    SD_MATERIAL_FIELDS(SD_DECLARE_FIELD)
};

struct ShadingLight {
    SD_LIGHT_FIELDS(SD_DECLARE_FIELD)
};

// What shadeSurface sums over: the ambient light, the reflection model and
// the lights. C++ (model.h defines SD_CPP) points at an array of lights;
// GLSL has no pointers, so the host program defines sdLight(i): the
// rasterizer generates it from the scene's lights as compile-time constants
// (its loop unrolls and every branch on a light's type folds away), the
// stability compute shader returns the case's light.
#ifdef SD_CPP
struct ShadingLights {
    Vec3 ambient;               // Ia, linear RGB
    int reflection;             // SD_REFLECTION_*
    int count;                  // number of lights
    const ShadingLight* light;  // count lights
};
#define SD_LIGHT_AT(lights, i) lights.light[i]
#else
struct ShadingLights {
    Vec3 ambient;    // Ia, linear RGB
    int reflection;  // SD_REFLECTION_*
    int count;       // number of lights
};
ShadingLight sdLight(int i);
#define SD_LIGHT_AT(lights, i) sdLight(i)
#endif

// x^e for x in [0, 1], e >= 0, defined everywhere: x^0 = 1 (also 0^0, the
// limit of the lobe as ns -> 0), 0^e = 0 for e > 0. GLSL's pow is undefined
// at x = 0 with e <= 0, so neither case reaches it.
SD_INLINE Real safePow(Real x, Real e) {
    if (e <= Real(0.0)) return Real(1.0);
    if (x <= Real(0.0)) return Real(0.0);
    return pow(min(x, Real(1.0)), e);
}

// v / |v|, or `fallback` for a vector too short to have a direction.
SD_INLINE Vec3 safeNormalize(Vec3 v, Vec3 fallback) {
    Real len = length(v);
    if (!(len > SD_MIN_LENGTH)) return fallback;
    return v / len;
}

// Two-sided lighting: on a back-facing triangle (facing decided by its
// geometric normal, as OpenGL decides it) the shading normal is negated.
SD_INLINE Vec3 facingNormal(Vec3 n, bool backFacing, bool twoSided) {
    if (twoSided && backFacing) return -n;
    return n;
}

// a = 1 / (kc + kl d + kq d^2), d >= 0 in world units.
SD_INLINE Real attenuationFactor(Vec3 k, Real d) {
    Real denominator = k.x + k.y * d + k.z * d * d;
    return Real(1.0) / max(denominator, SD_MIN_ATTENUATION_DENOMINATOR);
}

// The spot cone factor s for cosTheta = cos(angle between -L and the axis).
SD_INLINE Real spotFactor(ShadingLight l, Real cosTheta) {
    if (cosTheta < l.cosCutoff) return Real(0.0);
    if (l.falloff == SD_SPOT_SMOOTHSTEP && l.cosInner > l.cosCutoff)
        return smoothstep(l.cosCutoff, l.cosInner, cosTheta);
    if (l.falloff == SD_SPOT_EXPONENT) return safePow(cosTheta, l.exponent);
    return Real(1.0);  // hard edge; also smoothstep with inner = cutoff
}

// The specular lobe S for unit N, L, V with N.L > 0.
SD_INLINE Real specularLobe(Vec3 N, Vec3 L, Vec3 V, Real ns, int reflection) {
    if (reflection == SD_REFLECTION_PHONG) {
        Vec3 R = Real(2.0) * dot(N, L) * N - L;
        return safePow(max(dot(R, V), Real(0.0)), ns);
    }
    // Blinn-Phong. H is undefined when L = -V (light straight behind the
    // viewer's line of sight, seen through the surface): no highlight.
    Vec3 h = L + V;
    Real len = length(h);
    if (!(len > SD_MIN_LENGTH)) return Real(0.0);
    return safePow(max(dot(N, h / len), Real(0.0)), ns);
}

// One light's term a * s * (kd Id max(N.L, 0) + ks Is S), given the unit
// light vector L and the factor a * s.
SD_INLINE Vec3 lightTerm(Vec3 N, Vec3 V, ShadingMaterial m, Vec3 L, Vec3 Id, Vec3 Is, Real as,
               int reflection) {
    Real nl = dot(N, L);
    if (m.illum == 0 || !(nl > Real(0.0)) || !(as > Real(0.0))) return Vec3(Real(0.0));
    Vec3 c = m.kd * Id * nl;
    if (m.illum >= 2) c += m.ks * Is * specularLobe(N, L, V, m.ns, reflection);
    return as * c;
}

// The three light types. P is the shaded point. When a point or spot light
// sits on P, L has no direction: it is taken as N (the light touches the
// surface from the front).
SD_INLINE Vec3 shadePoint(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    Vec3 toLight = l.position - P;
    Real d = length(toLight);
    Vec3 L = safeNormalize(toLight, N);
    return lightTerm(N, V, m, L, l.diffuse, l.specular, attenuationFactor(l.attenuation, d),
                     reflection);
}

SD_INLINE Vec3 shadeDirectional(Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    return lightTerm(N, V, m, -l.direction, l.diffuse, l.specular, Real(1.0), reflection);
}

SD_INLINE Vec3 shadeSpot(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    Vec3 toLight = l.position - P;
    Real d = length(toLight);
    Vec3 L = safeNormalize(toLight, N);
    Real s = spotFactor(l, dot(-L, l.direction));
    Real a = attenuationFactor(l.attenuation, d);
    return lightTerm(N, V, m, L, l.diffuse, l.specular, a * s, reflection);
}

// Any light, by its type.
SD_INLINE Vec3 shadeLight(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    if (l.type == SD_LIGHT_DIRECTIONAL) return shadeDirectional(N, V, m, l, reflection);
    if (l.type == SD_LIGHT_SPOT) return shadeSpot(P, N, V, m, l, reflection);
    return shadePoint(P, N, V, m, l, reflection);
}

// The ambient term ka Ia, or kd alone for illum 0 (colour, no lighting).
SD_INLINE Vec3 ambientTerm(ShadingMaterial m, Vec3 Ia) {
    if (m.illum == 0) return m.kd;
    return m.ka * Ia;
}

// The last step of every evaluation: the sum of the terms, kept finite.
// Inputs in range cannot make NaN above; this clamps overflow to a finite
// maximum (an intensity of 1e30 over a tiny distance still returns a number).
SD_INLINE Vec3 finish(Vec3 c) {
    return min(max(c, Vec3(Real(0.0))), Vec3(SD_MAX_RADIANCE));
}

// V for a point P seen from `eye` (world space); N where P is the eye.
SD_INLINE Vec3 viewVector(Vec3 eye, Vec3 P, Vec3 N) {
    return safeNormalize(eye - P, N);
}

// THE entry point (DESIGN.md): I = ka Ia + sum over the lights, finished.
// P world space, N the unit shading normal (facing-corrected), V the unit
// vector to the eye. The ray tracer, every generated shader, the stability
// cases and the GLSL compute path call this; none sums the lights itself.
SD_INLINE Vec3 shadeSurface(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLights lights) {
    Vec3 c = ambientTerm(m, lights.ambient);
    for (int i = 0; i < lights.count; ++i)
        c += shadeLight(P, N, V, m, SD_LIGHT_AT(lights, i), lights.reflection);
    return finish(c);
}
