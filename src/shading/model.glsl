// The local illumination model of shadediff (docs/design.md, "The shading model"),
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
#define SD_REFLECTION_COOK_TORRANCE 2
#define SD_REFLECTION_OREN_NAYAR 3

// Which reflection models this text carries. C++ (both precisions) and the
// stability compute shader compile all of them; a raster program defines
// SD_REFLECTION_IN_USE (one SD_REFLECTION_*) ahead of this file, and the code
// of every other model is left out of its shaders (Oren-Nayar's specular is
// Blinn-Phong's lobe, so that one comes along with it).
#ifdef SD_REFLECTION_IN_USE
#define SD_HAS_PHONG (SD_REFLECTION_IN_USE == SD_REFLECTION_PHONG)
#define SD_HAS_BLINN \
    (SD_REFLECTION_IN_USE == SD_REFLECTION_BLINN || SD_REFLECTION_IN_USE == SD_REFLECTION_OREN_NAYAR)
#define SD_HAS_COOK_TORRANCE (SD_REFLECTION_IN_USE == SD_REFLECTION_COOK_TORRANCE)
#define SD_HAS_OREN_NAYAR (SD_REFLECTION_IN_USE == SD_REFLECTION_OREN_NAYAR)
#else
#define SD_HAS_PHONG 1
#define SD_HAS_BLINN 1
#define SD_HAS_COOK_TORRANCE 1
#define SD_HAS_OREN_NAYAR 1
#endif

// Smallest denominator of the attenuation a = 1 / (kc + kl d + kq d^2): a light
// closer than ~1e-6 units to a surface under pure inverse-square falloff is
// clamped instead of giving Inf.
#define SD_MIN_ATTENUATION_DENOMINATOR Real(1.0e-12)
// Below this length a vector has no direction (the half vector when L = -V,
// the light vector when the light sits on the shaded point).
#define SD_MIN_LENGTH Real(1.0e-20)
// Largest finite colour component we return (just under FLT_MAX).
#define SD_MAX_RADIANCE Real(3.0e38)
#define SD_PI Real(3.14159265358979323846)
// Smallest denominator of the quotients below whose denominator may vanish
// (Beckmann's exponent, Cook-Torrance's 1 / (4 NV)).
#define SD_MIN_DENOMINATOR Real(1.0e-20)
// Cook-Torrance shades a roughness below this as this: Beckmann's D peaks at
// 1 / (pi r^2), 3.2e5 here, and a narrower lobe than this one is below what
// float resolves of N.H near 1 (1 - N.H steps by 6e-8; the lobe's half
// width in 1 - N.H is r^2 ln 2 / 2 = 3.5e-7 here, a handful of steps).
#define SD_MIN_ROUGHNESS Real(1.0e-3)
// Beckmann's exp((N.H^2 - 1) / (r^2 N.H^2)) is taken as 0 below exp(-80):
// D is then under 3e-29 (see beckmann()), and the division by N.H^4 never
// meets an N.H that small.
#define SD_MIN_BECKMANN_EXPONENT Real(-80.0)

// The model's inputs, each written once as a field list: X(type, name) per
// field. The structs below, the rasterizer's generated constants and material
// records, the stability cases and the compute shader's unpacking are all
// expanded from these lists, so a new field is added here (and where the
// scene's value is converted: toShadingMaterial / toShadingLight in
// model.h) and nowhere else.
//   ShadingMaterial: ka, kd, ks reflectances (linear RGB; kd already times
//     map_Kd where textured; ks is Cook-Torrance's F0), ns the specular
//     exponent (>= 0), illum 0 (kd only), 1 (ambient + diffuse) or 2 (all),
//     roughness r in (0, 1] (Cook-Torrance's Beckmann r; Oren-Nayar's sigma
//     in radians).
//   ShadingLight: type SD_LIGHT_*; position (point, spot; world); direction
//     (unit; directional: the way light travels; spot: the cone axis);
//     diffuse Id and specular Is (linear RGB); attenuation (kc, kl, kq), not
//     all zero; falloff SD_SPOT_*; cosCutoff = cos(cutoff_deg); cosInner =
//     cos(inner_deg) (SD_SPOT_SMOOTHSTEP); exponent (SD_SPOT_EXPONENT, >= 0).
#define SD_MATERIAL_FIELDS(X) \
    X(Vec3, ka) X(Vec3, kd) X(Vec3, ks) X(Real, ns) X(int, illum) X(Real, roughness)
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

// v / |v| for len = |v|, or `fallback` for a vector too short to have a
// direction. One division and three products, not three divisions: the
// ray tracer evaluates this several times per pixel, and a division costs
// it about four products' time (the result can differ from v / len by an
// ulp: two roundings instead of one).
SD_INLINE Vec3 normalizeByLength(Vec3 v, Real len, Vec3 fallback) {
    if (!(len > SD_MIN_LENGTH)) return fallback;
    return v * (Real(1.0) / len);
}

SD_INLINE Vec3 safeNormalize(Vec3 v, Vec3 fallback) {
    return normalizeByLength(v, length(v), fallback);
}

// The unit normal of triangle (a, b, c), (b - a) x (c - a) normalised, or
// `fallback` when the triangle has no direction. The cross product's squared
// length is a fourth power of the edges: in float it overflows past edges of
// about 1.4e9 and vanishes below about 1e-10, so edges longer than 2^30 or
// shorter than 2^-30 are divided by their largest component first (which
// the normalisation cancels); other edges are used as they are.
SD_INLINE Vec3 faceNormal(Vec3 a, Vec3 b, Vec3 c, Vec3 fallback) {
    Vec3 e1 = b - a;
    Vec3 e2 = c - a;
    Real m = max(max(max(abs(e1.x), abs(e1.y)), max(abs(e1.z), abs(e2.x))),
                 max(abs(e2.y), abs(e2.z)));
    if (m > Real(1073741824.0) || (m > Real(0.0) && m < Real(9.313225746154785e-10))) {
        Real s = Real(1.0) / m;
        e1 = e1 * s;
        e2 = e2 * s;
    }
    return safeNormalize(cross(e1, e2), fallback);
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

#if SD_HAS_PHONG
// Phong's lobe S = max(R.V, 0)^ns for unit N, L, V with N.L > 0.
SD_INLINE Real phongLobe(Vec3 N, Vec3 L, Vec3 V, Real ns) {
    Vec3 R = Real(2.0) * dot(N, L) * N - L;
    return safePow(max(dot(R, V), Real(0.0)), ns);
}
#endif

#if SD_HAS_BLINN
// Blinn-Phong's lobe S = max(N.H, 0)^ns for unit N, L, V with N.L > 0. H is
// undefined when L = -V (light straight behind the viewer's line of sight,
// seen through the surface): no highlight.
SD_INLINE Real blinnLobe(Vec3 N, Vec3 L, Vec3 V, Real ns) {
    Vec3 h = L + V;
    Real len = length(h);
    if (!(len > SD_MIN_LENGTH)) return Real(0.0);
    return safePow(max(dot(N, h) / len, Real(0.0)), ns);  // N.(h / |h|)
}
#endif

#if SD_HAS_COOK_TORRANCE
// Beckmann's D = exp((NH^2 - 1) / (r^2 NH^2)) / (pi r^2 NH^4), with nh = N.H
// in (0, 1], sin2 = 1 - NH^2 (as |N x H|^2, which float keeps accurate near
// NH = 1 where 1 - NH^2 cancels) and r >= SD_MIN_ROUGHNESS. Where the
// exponent x is above SD_MIN_BECKMANN_EXPONENT, NH^2 >= 1 / (1 + 80 r^2)
// >= 1/81, so the denominator is at least pi r^2 / 6561 (5e-10). Below, D
// <= exp(-80) * max(4 x^2 / pi, 4 / (pi r^2)) < 3e-29: taken as 0.
SD_INLINE Real beckmann(Real nh, Real sin2, Real r) {
    Real r2 = r * r;
    Real nh2 = nh * nh;
    Real x = -sin2 / max(r2 * nh2, SD_MIN_DENOMINATOR);  // clamped only where x << -80
    if (!(x > SD_MIN_BECKMANN_EXPONENT)) return Real(0.0);
    return exp(x) / (SD_PI * r2 * nh2 * nh2);
}

// Cook-Torrance's microfacet specular Is-factor D F G / (4 NV), per channel
// (F is), for unit N, L, V with N.L > 0; 0 where N.V <= 0.
//   D Beckmann (above); F = ks + (1 - ks)(1 - VH)^5 (Schlick, ks as F0);
//   G = min(1, 2 NH NV / VH, 2 NH NL / VH).
// H = (L + V) / |L + V| exists: N.L > 0 and N.V > 0 make N.(L + V) > 0.
// G / (4 NV): G <= 2 NH NV / VH cancels NV except where L and V both graze
// and VH -> 0; there 1 / (4 NV) takes NV >= SD_MIN_DENOMINATOR, finite.
SD_INLINE Vec3 cookTorranceSpecular(Vec3 N, Vec3 L, Vec3 V, Vec3 ks, Real roughness) {
    Real nv = min(dot(N, V), Real(1.0));
    if (!(nv > Real(0.0))) return Vec3(Real(0.0));
    Real nl = min(dot(N, L), Real(1.0));
    Vec3 H = safeNormalize(L + V, N);
    Real nh = min(dot(N, H), Real(1.0));
    if (!(nh > Real(0.0))) return Vec3(Real(0.0));
    Vec3 nxh = cross(N, H);
    Real D = beckmann(nh, dot(nxh, nxh), max(roughness, SD_MIN_ROUGHNESS));
    Real vh = min(max(dot(V, H), Real(0.0)), Real(1.0));
    // G: the division only where its quotient is below 1 (so vh > g >= 0).
    Real g = Real(2.0) * nh * min(nv, nl);
    Real G = g >= vh ? Real(1.0) : g / vh;
    Real t = Real(1.0) - vh;
    Real t2 = t * t;
    Vec3 F = ks + (Vec3(Real(1.0)) - ks) * (t2 * t2 * t);
    return F * (D * G / (Real(4.0) * max(nv, SD_MIN_DENOMINATOR)));
}
#endif

#if SD_HAS_OREN_NAYAR
// Oren-Nayar's diffuse factor max(NL, 0) (A + B max(0, cos dphi) sin a tan b)
// for unit N, L, V with N.L > 0 and sigma = roughness in radians:
// A = 1 - 0.5 s^2 / (s^2 + 0.33), B = 0.45 s^2 / (s^2 + 0.09); thi = acos NL,
// thr = acos NV, a = max(thi, thr), b = min(thi, thr); cos dphi between the
// tangential parts of L and V (0 where either is zero).
// a is the angle with the smaller cosine, b the one with the larger; sines
// as |N x L| and |N x V| (accurate near 0, where sqrt(1 - c^2) is not). The
// product NL tan b is written sin b (NL / cos b): cos b = max(NL, NV) >= NL
// > 0, so the quotient is in (0, 1] and nothing overflows as b -> 90 deg.
// At sigma = 0, A = 1 and B = 0: exactly Lambert's N.L.
SD_INLINE Real orenNayarDiffuse(Vec3 N, Vec3 L, Vec3 V, Real sigma) {
    Real nl = dot(N, L);
    Real nv = dot(N, V);
    Real s2 = sigma * sigma;
    Real A = Real(1.0) - Real(0.5) * s2 / (s2 + Real(0.33));
    Real B = Real(0.45) * s2 / (s2 + Real(0.09));
    Vec3 lt = safeNormalize(L - N * nl, Vec3(Real(0.0)));
    Vec3 vt = safeNormalize(V - N * nv, Vec3(Real(0.0)));
    Real cosPhi = max(dot(lt, vt), Real(0.0));
    Real sinI = length(cross(N, L));
    Real sinR = length(cross(N, V));
    Real sinAlpha = nl < nv ? sinI : sinR;
    Real sinBeta = nl < nv ? sinR : sinI;
    Real cosBeta = max(nl, nv);
    return A * nl + B * cosPhi * sinAlpha * sinBeta * (nl / cosBeta);
}
#endif

// The diffuse factor that multiplies kd Id: N.L (Lambert; also
// Cook-Torrance's diffuse), or Oren-Nayar's, for N.L > 0.
SD_INLINE Real diffuseFactor(Vec3 N, Vec3 L, Vec3 V, ShadingMaterial m, int reflection) {
#if SD_HAS_OREN_NAYAR
    if (reflection == SD_REFLECTION_OREN_NAYAR) return orenNayarDiffuse(N, L, V, m.roughness);
#endif
    return dot(N, L);
}

// The specular factor that multiplies Is, per channel, for N.L > 0: ks S
// (Phong, Blinn-Phong and Oren-Nayar's specular, which is Blinn-Phong's) or
// Cook-Torrance's D F G / (4 NV), which has no further ks.
SD_INLINE Vec3 specularFactor(Vec3 N, Vec3 L, Vec3 V, ShadingMaterial m, int reflection) {
#if SD_HAS_COOK_TORRANCE
    if (reflection == SD_REFLECTION_COOK_TORRANCE)
        return cookTorranceSpecular(N, L, V, m.ks, m.roughness);
#endif
#if SD_HAS_PHONG
    if (reflection == SD_REFLECTION_PHONG) return m.ks * phongLobe(N, L, V, m.ns);
#endif
#if SD_HAS_BLINN
    return m.ks * blinnLobe(N, L, V, m.ns);
#else
    return Vec3(Real(0.0));
#endif
}

// One light's term a * s * (kd Id diffuse + Is specular), given the unit
// light vector L and the factor a * s; with Lambert and ks S that is
// docs/design.md's a * s * (kd Id max(N.L, 0) + ks Is S).
SD_INLINE Vec3 lightTerm(Vec3 N, Vec3 V, ShadingMaterial m, Vec3 L, Vec3 Id, Vec3 Is, Real as,
               int reflection) {
    Real nl = dot(N, L);
    if (m.illum == 0 || !(nl > Real(0.0)) || !(as > Real(0.0))) return Vec3(Real(0.0));
    Vec3 c = m.kd * Id * diffuseFactor(N, L, V, m, reflection);
    if (m.illum >= 2) c += Is * specularFactor(N, L, V, m, reflection);
    return as * c;
}

// The three light types. P is the shaded point. When a point or spot light
// sits on P, L has no direction: it is taken as N (the light touches the
// surface from the front).
SD_INLINE Vec3 shadePoint(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    Vec3 toLight = l.position - P;
    Real d = length(toLight);
    Vec3 L = normalizeByLength(toLight, d, N);
    return lightTerm(N, V, m, L, l.diffuse, l.specular, attenuationFactor(l.attenuation, d),
                     reflection);
}

SD_INLINE Vec3 shadeDirectional(Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    return lightTerm(N, V, m, -l.direction, l.diffuse, l.specular, Real(1.0), reflection);
}

SD_INLINE Vec3 shadeSpot(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLight l, int reflection) {
    Vec3 toLight = l.position - P;
    Real d = length(toLight);
    Vec3 L = normalizeByLength(toLight, d, N);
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

// THE entry point (docs/design.md): I = ka Ia + sum over the lights, finished.
// P world space, N the unit shading normal (facing-corrected), V the unit
// vector to the eye. The ray tracer, every generated shader, the stability
// cases and the GLSL compute path call this; none sums the lights itself.
SD_INLINE Vec3 shadeSurface(Vec3 P, Vec3 N, Vec3 V, ShadingMaterial m, ShadingLights lights) {
    Vec3 c = ambientTerm(m, lights.ambient);
    for (int i = 0; i < lights.count; ++i)
        c += shadeLight(P, N, V, m, SD_LIGHT_AT(lights, i), lights.reflection);
    return finish(c);
}
