#include "raytrace/exact_surface.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "raytrace/codegen.h"

namespace shadediff::raytrace {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct ObjectRay {
    glm::dvec3 o, d;  // object space: origin, direction (not unit)
};

ObjectRay toObject(const glm::dmat4& objectFromWorld, const RayD& r) {
    return {glm::dvec3(objectFromWorld * glm::dvec4(r.origin, 1.0)),
            glm::dmat3(objectFromWorld) * r.direction};
}

// The angle about +Y from +Z towards +X over 2 pi, in [0, 1): the `u` of
// makeSphere, makeCylinder and makeTorus (phi = 2 pi u, P = (sin phi, ., cos phi)).
double aroundY(double x, double z) {
    double u = std::atan2(x, z) / (2.0 * kPi);
    if (u < 0.0) u += 1.0;
    return u < 1.0 ? u : 0.0;
}

// The roots of a t^2 + 2 b t + c = 0 (a > 0) given its discriminant
// b^2 - a c >= 0, computed without cancellation; t0 <= t1.
void quadraticRoots(double a, double b, double c, double discriminant, double& t0, double& t1) {
    const double h = -(b + std::copysign(std::sqrt(discriminant), b));
    if (h == 0.0) {
        t0 = t1 = 0.0;  // b = 0 and a tangent (or c = 0): the double root at 0
        return;
    }
    t0 = c / h;
    t1 = h / a;
    if (t0 > t1) std::swap(t0, t1);
}

// ---- polynomial roots by isolation (the torus' quartic) -----------------------

// p(x) = c[0] + c[1] x + ... + c[n] x^n.
double horner(const double* c, int n, double x) {
    double y = c[n];
    for (int i = n - 1; i >= 0; --i) y = y * x + c[i];
    return y;
}

// The root of p in [a, b], where p is monotone and p(a), p(b) have opposite
// signs: Newton's method kept inside a shrinking bracket (bisection when a
// step leaves it), to full double precision.
double monotoneRoot(const double* c, const double* dc, int n, double a, double b, double fa) {
    double x = 0.5 * (a + b);
    for (int it = 0; it < 100; ++it) {
        const double fx = horner(c, n, x);
        if (fx == 0.0) return x;
        if ((fx < 0.0) == (fa < 0.0))
            a = x, fa = fx;
        else
            b = x;
        const double dfx = horner(dc, n - 1, x);
        double next = dfx != 0.0 ? x - fx / dfx : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (next == x || b - a <= 4.0 * std::numeric_limits<double>::epsilon() *
                                      std::max(std::abs(a), std::abs(b)))
            return next;
        x = next;
    }
    return x;
}

// The real roots of p (degree n in 1..4, c[n] != 0) in [lo, hi], ascending;
// returns how many. The roots of p' (recursively) cut [lo, hi] into pieces
// where p is monotone; each piece whose ends differ in sign holds one root.
// A root where p only touches zero (a tangent ray) is found only when p is
// exactly zero there.
int polynomialRoots(const double* c, int n, double lo, double hi, double* roots) {
    if (n == 1) {
        const double x = -c[0] / c[1];
        if (x >= lo && x <= hi) {
            roots[0] = x;
            return 1;
        }
        return 0;
    }
    double dc[4];
    for (int i = 1; i <= n; ++i) dc[i - 1] = double(i) * c[i];
    double cuts[6];
    int m = 0;
    cuts[m++] = lo;
    m += polynomialRoots(dc, n - 1, lo, hi, cuts + m);
    cuts[m++] = hi;
    int count = 0;
    double fa = horner(c, n, lo);
    if (fa == 0.0) roots[count++] = lo;
    for (int k = 0; k + 1 < m; ++k) {
        const double a = cuts[k], b = cuts[k + 1];
        const double fb = horner(c, n, b);
        if (fb == 0.0) {
            if (b > a || count == 0) roots[count++] = b;
        } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
            roots[count++] = monotoneRoot(c, dc, n, a, b, fa);
        }
        fa = fb;
    }
    return count;
}

// ---- Bezier patches ---------------------------------------------------------

// The cubic Bernstein basis at t and its derivative.
void bernstein(double t, double b[4], double d[4]) {
    const double s = 1.0 - t;
    b[0] = s * s * s, b[1] = 3.0 * t * s * s, b[2] = 3.0 * t * t * s, b[3] = t * t * t;
    d[0] = -3.0 * s * s, d[1] = 3.0 * s * (s - 2.0 * t), d[2] = 3.0 * t * (2.0 * s - t);
    d[3] = 3.0 * t * t;
}

// Splits the cubic with control points c[0], c[s], c[2s], c[3s] at t (de
// Casteljau), keeping the piece [0, t] or [t, 1], reparameterised to [0, 1].
void split(glm::dvec3* c, int stride, double t, bool keepLeft) {
    const glm::dvec3 p0 = c[0], p1 = c[stride], p2 = c[2 * stride], p3 = c[3 * stride];
    const glm::dvec3 q0 = glm::mix(p0, p1, t), q1 = glm::mix(p1, p2, t), q2 = glm::mix(p2, p3, t);
    const glm::dvec3 r0 = glm::mix(q0, q1, t), r1 = glm::mix(q1, q2, t), m = glm::mix(r0, r1, t);
    if (keepLeft) {
        c[stride] = q0, c[2 * stride] = r0, c[3 * stride] = m;
    } else {
        c[0] = m, c[stride] = r1, c[2 * stride] = q2;
    }
}

// The piece [t0, t1] of that cubic, in place.
void cubicPiece(glm::dvec3* c, int stride, double t0, double t1) {
    if (t1 < 1.0) split(c, stride, t1, true);
    if (t0 > 0.0) split(c, stride, t0 / t1, false);
}

// A cubic's Bezier control points c[0], c[s], c[2s], c[3s] to its power
// basis coefficients (of t^0 .. t^3), in place.
void toPowerBasis(glm::dvec3* c, int stride) {
    const glm::dvec3 c0 = c[0], c1 = c[stride], c2 = c[2 * stride], c3 = c[3 * stride];
    c[0] = c0;
    c[stride] = 3.0 * (c1 - c0);
    c[2 * stride] = 3.0 * (c2 - 2.0 * c1 + c0);
    c[3 * stride] = c3 - 3.0 * c2 + 3.0 * c1 - c0;
}

// A patch's point at (u, v) (Bernstein basis).
glm::dvec3 evaluatePoint(const BezierPatch& net, double u, double v) {
    double bu[4], du[4], bv[4], dv[4];
    bernstein(u, bu, du);
    bernstein(v, bv, dv);
    glm::dvec3 p(0.0);
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) p += bu[a] * bv[b] * net[std::size_t(4 * a + b)];
    return p;
}

// ---- lanes: kWidth doubles in GCC's vector types -----------------------------
// Lane-wise IEEE operations, the same in every clone (no contraction:
// CMakeLists.txt), so a lane computes what the scalar expression would.

constexpr int kWidth = 4;
using V = double __attribute__((vector_size(8 * kWidth)));
using M = std::int64_t __attribute__((vector_size(8 * kWidth)));  // lanes: -1 true, 0 false

V splat(double x) { return V{} + x; }
bool any(const M& m) {
    std::int64_t bits = 0;
    for (int i = 0; i < kWidth; ++i) bits |= m[i];
    return bits != 0;
}
// std::abs: the sign bit cleared.
V abs(V x) {
    M bits;
    std::memcpy(&bits, &x, sizeof x);
    bits &= std::numeric_limits<std::int64_t>::max();
    std::memcpy(&x, &bits, sizeof x);
    return x;
}
V sqrt(V x) {
    for (int i = 0; i < kWidth; ++i) x[i] = std::sqrt(x[i]);
    return x;
}

struct V3 {
    V x, y, z;
};
V3 splat(const glm::dvec3& v) { return {splat(v.x), splat(v.y), splat(v.z)}; }
V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 select(const M& m, const V3& a, const V3& b) {
    return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
// glm's dot, cross and normalize, in their order.
V dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
}
V3 normalize(const V3& v) {
    const V inverse = 1.0 / sqrt(dot(v, v));
    return {v.x * inverse, v.y * inverse, v.z * inverse};
}

// Up to kWidth rays, one a lane.
struct PieceRays {
    V3 origin, direction;
    V tMin, tMax;
    M active;  // the lanes holding a ray
};

// Lanes lane[0 .. count) of `rays` (count <= kWidth); the lanes after them
// repeat the first (inactive, and their arithmetic harmless).
PieceRays gatherLanes(const RayLanes& rays, const int* lane, int count) {
    PieceRays r;
    for (int k = 0; k < kWidth; ++k) {
        const int i = lane[k < count ? k : 0];
        r.origin.x[k] = rays.ox[i], r.origin.y[k] = rays.oy[i], r.origin.z[k] = rays.oz[i];
        r.direction.x[k] = rays.dx[i], r.direction.y[k] = rays.dy[i];
        r.direction.z[k] = rays.dz[i];
        r.tMin[k] = rays.tMin[i], r.tMax[k] = rays.tMax[i];
        r.active[k] = k < count ? -1 : 0;
    }
    return r;
}

// The rays of a search as Newton sees them: relative to the piece's corner
// (o, d), and as the intersection of the planes n1.p = e1, n2.p = e2.
struct Line {
    V3 o, d, n1, n2;
    V e1, e2, tMin, tMax;
};

// Lane i of `line` on every lane.
Line broadcast(const Line& line, int i) {
    auto one = [i](const V& x) { return splat(x[i]); };
    auto three = [&](const V3& v) { return V3{one(v.x), one(v.y), one(v.z)}; };
    return {three(line.o), three(line.d), three(line.n1), three(line.n2),
            one(line.e1),  one(line.e2),  one(line.tMin), one(line.tMax)};
}

// Newton's roots on each lane: the piece's (s, t) (clamped to it) and the ray's t.
struct Roots {
    V s, t, distance;
    M found, converged;
};

// P(s, t) = sum a[4 i + j] s^i t^j and its partial derivatives on every lane,
// by Horner's rule; ds[j] = 3 a[12 + j], ds[4 + j] = 2 a[8 + j].
void evaluatePower(const BezierPatch& a, const glm::dvec3* ds, const V& s, const V& t, V3& p,
                   V3& ps, V3& pt) {
    auto component = [&](int c, V& pc, V& psc, V& ptc) {
        V row[4], drow[4];  // at each power j of t: the polynomial in s and its derivative
        for (int j = 0; j < 4; ++j) {
            const double a0 = a[std::size_t(j)][c], a1 = a[std::size_t(4 + j)][c],
                         a2 = a[std::size_t(8 + j)][c], a3 = a[std::size_t(12 + j)][c];
            row[j] = ((a3 * s + a2) * s + a1) * s + a0;
            drow[j] = (ds[j][c] * s + ds[4 + j][c]) * s + a1;
        }
        pc = ((row[3] * t + row[2]) * t + row[1]) * t + row[0];
        psc = ((drow[3] * t + drow[2]) * t + drow[1]) * t + drow[0];
        ptc = ((3.0 * row[3]) * t + 2.0 * row[2]) * t + row[1];
    };
    component(0, p.x, ps.x, pt.x);
    component(1, p.y, ps.y, pt.y);
    component(2, p.z, ps.z, pt.z);
}

void addPoint(BoundsD& b, const glm::dvec3& p, bool first) {
    b.lower = first ? p : glm::min(b.lower, p);
    b.upper = first ? p : glm::max(b.upper, p);
}

// `b` grown by a relative margin, so that rounding never cuts a hit off.
BoundsD padded(BoundsD b) {
    const glm::dvec3 extent = b.upper - b.lower;
    const double margin =
        1e-9 * std::max({extent.x, extent.y, extent.z, glm::length(b.upper), glm::length(b.lower)});
    b.lower -= glm::dvec3(margin);
    b.upper += glm::dvec3(margin);
    return b;
}

// World bounds of an object-space box through an affine map.
BoundsD transformedBox(const glm::dmat4& worldFromObject, glm::dvec3 lo, glm::dvec3 hi) {
    BoundsD b;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 p((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
        addPoint(b, glm::dvec3(worldFromObject * glm::dvec4(p, 1.0)), k == 0);
    }
    return padded(b);
}

}  // namespace

ExactShape::ExactShape(const ExactSurface& surface) : surface_(surface) {
    normalFromObject_ = glm::transpose(glm::dmat3(surface_.objectFromWorld));
    if (surface_.kind != ExactKind::Teapot) return;
    // An affine image of a Bezier patch is the Bezier patch of the mapped
    // control points: the teapot is searched in world space, no ray
    // transformed. dP/du x dP/dv maps to det(M) M^-T (dP/du x dP/dv): a
    // mirroring transform turns it inwards, hence the sign.
    orientation_ = glm::determinant(glm::dmat3(surface_.worldFromObject)) < 0.0 ? -1.0 : 1.0;
    worldPatches_.resize(surface_.patches.size());
    for (std::uint32_t patch = 0; patch < surface_.patches.size(); ++patch) {
        for (std::size_t q = 0; q < 16; ++q)
            worldPatches_[patch][q] =
                glm::dvec3(surface_.worldFromObject * glm::dvec4(surface_.patches[patch][q], 1.0));
        const BezierPatch& net = surface_.patches[patch];  // collapsed edges: exact in object space
        auto same = [&](int i0, int step) {
            for (int i = 1; i < 4; ++i)
                if (net[std::size_t(i0 + i * step)] != net[std::size_t(i0)]) return false;
            return true;
        };
        Collapsed c;
        c.u0 = same(0, 1), c.u1 = same(12, 1), c.v0 = same(0, 4), c.v1 = same(3, 4);
        collapsed_.push_back(c);
    }
    // The pieces' domains first, then the pieces in memory reserved once:
    // touching fresh memory is what building costs most.
    std::vector<Leaf> leaves;
    for (std::uint32_t patch = 0; patch < surface_.patches.size(); ++patch)
        addLeaves(patch, glm::dvec2(0.0), 1.0, 0, leaves);
    pieces_.reserve(leaves.size());
    for (const Leaf& leaf : leaves)
        pieces_.push_back(makePiece(leaf.patch, leaf.origin, leaf.size, leaf.axes, leaf.sinCone));
}

void ExactShape::addLeaves(std::uint32_t patch, glm::dvec2 origin, double size, int depth,
                           std::vector<Leaf>& leaves) const {
    const double half = 0.5 * size;
    auto split = [&] {
        for (int k = 0; k < 4; ++k)
            addLeaves(patch, origin + half * glm::dvec2(k & 1, k >> 1), half, depth + 1, leaves);
    };
    if (size > kPieceSize) return split();
    // The normals on a 3 x 3 grid over the domain: their mean and spread.
    constexpr int kSamples = 3;
    glm::dvec3 normals[kSamples * kSamples], mean(0.0);
    for (int i = 0; i < kSamples; ++i)
        for (int j = 0; j < kSamples; ++j) {
            const glm::dvec2 uv = origin + size * glm::dvec2(i, j) / double(kSamples - 1);
            glm::dvec3 n = orientation_ * patchNormal(patch, uv.x, uv.y);
            n = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0.0);
            normals[i * kSamples + j] = n;
            mean += n;
        }
    mean = glm::length(mean) > 0.0 ? glm::normalize(mean) : glm::dvec3(0, 1, 0);
    double cosMin = 1.0;
    for (const glm::dvec3& n : normals) cosMin = std::min(cosMin, glm::dot(n, mean));
    const double cone = std::acos(std::clamp(cosMin, -1.0, 1.0)) * 180.0 / kPi;
    if (depth < kPieceDepth && cone > kPieceCone) return split();
    // The box's axes: the mean normal, the u chord made orthogonal to it,
    // and their cross product.
    const glm::dvec3 p00 = evaluatePoint(worldPatches_[patch], origin.x, origin.y);
    const glm::dvec3 p10 = evaluatePoint(worldPatches_[patch], origin.x + size, origin.y);
    const glm::dvec3 p01 = evaluatePoint(worldPatches_[patch], origin.x, origin.y + size);
    const glm::dvec3 p11 = evaluatePoint(worldPatches_[patch], origin.x + size, origin.y + size);
    glm::dvec3 a = p10 - p00 + p11 - p01;
    a -= glm::dot(a, mean) * mean;
    if (!(glm::length(a) > 1e-9 * glm::length(p11 - p00)))
        a = std::abs(mean.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    a = glm::normalize(a - glm::dot(a, mean) * mean);
    const double widest = std::min(90.0, cone + kConeMargin) * kPi / 180.0;
    leaves.push_back({patch, origin, size, glm::transpose(glm::dmat3(mean, a, glm::cross(mean, a))),
                      std::sin(widest)});
}

ExactShape::Piece ExactShape::makePiece(std::uint32_t patch, glm::dvec2 origin, double size,
                                        const glm::dmat3& axes, double sinCone) const {
    // The piece's own control net: the patch's blossoms over its domain.
    BezierPatch net = worldPatches_[patch];
    for (int b = 0; b < 4; ++b) cubicPiece(&net[std::size_t(b)], 4, origin.x, origin.x + size);
    for (int a = 0; a < 4; ++a) cubicPiece(&net[std::size_t(4 * a)], 1, origin.y, origin.y + size);
    Piece s;
    s.axes = axes;
    s.sinCone = sinCone;
    s.origin = origin;
    s.size = size;
    s.patch = patch;
    // A Bezier patch lies in the convex hull of its control points.
    for (std::size_t q = 0; q < 16; ++q) {
        const glm::dvec3 x = axes * net[q];  // (row . q) for each row of `axes`
        s.lower = q == 0 ? x : glm::min(s.lower, x);
        s.upper = q == 0 ? x : glm::max(s.upper, x);
    }
    const double margin = 1e-9 * (glm::length(s.upper - s.lower) + glm::length(net[0]));
    s.lower -= glm::dvec3(margin);
    s.upper += glm::dvec3(margin);
    s.extent = glm::length(s.upper - s.lower);
    // Grown by more than the farthest a hit may lie outside the piece (a
    // grazing ray's nearest iterate, within 1e-7 of the extent: hitPiece).
    for (std::size_t q = 0; q < 16; ++q) addPoint(s.points, net[q], q == 0);
    s.points = padded(s.points);
    s.points.lower -= glm::dvec3(1e-6 * s.extent);
    s.points.upper += glm::dvec3(1e-6 * s.extent);
    // Relative to P(0, 0), in the power basis, for Newton.
    s.base = net[0];
    for (std::size_t q = 0; q < 16; ++q) s.power[q] = net[q] - s.base;
    for (int col = 0; col < 4; ++col) toPowerBasis(&s.power[std::size_t(col)], 4);
    for (int row = 0; row < 4; ++row) toPowerBasis(&s.power[std::size_t(4 * row)], 1);
    for (std::size_t j = 0; j < 4; ++j)
        s.ds[j] = 3.0 * s.power[12 + j], s.ds[4 + j] = 2.0 * s.power[8 + j];
    // The corners relative to P(0, 0) from the power basis: P(1, 0) = sum_i
    // a_i0, P(0, 1) = sum_j a_0j, P(1, 1) = sum of all (in this order: the
    // chord seed's bits depend on it).
    for (int i = 0; i < 4; ++i) {
        s.c10 += s.power[std::size_t(4 * i)], s.c01 += s.power[std::size_t(i)];
        for (int j = 0; j < 4; ++j) s.c11 += s.power[std::size_t(4 * i + j)];
    }
    const Collapsed& c = collapsed_[patch];
    s.pole = (c.u0 && origin.x == 0.0) || (c.u1 && origin.x + size == 1.0) ||
             (c.v0 && origin.y == 0.0) || (c.v1 && origin.y + size == 1.0);
    return s;
}

std::size_t ExactShape::primitiveCount() const {
    switch (surface_.kind) {
        case ExactKind::Cylinder:
            return surface_.caps ? 3 : 1;
        case ExactKind::Teapot:
            return pieces_.size();
        default:
            return 1;
    }
}

BoundsD ExactShape::bounds(std::size_t primitive) const {
    const glm::dmat4& m = surface_.worldFromObject;
    switch (surface_.kind) {
        case ExactKind::Sphere: {
            const glm::dvec3 r(surface_.radius);
            return transformedBox(m, surface_.center - r, surface_.center + r);
        }
        case ExactKind::Cylinder: {
            const double r = surface_.radius, h = 0.5 * surface_.height;
            if (primitive == 0) return transformedBox(m, {-r, -h, -r}, {r, h, r});
            const double y = primitive == 1 ? h : -h;
            return transformedBox(m, {-r, y, -r}, {r, y, r});
        }
        case ExactKind::Torus: {
            const double outer = surface_.majorRadius + surface_.minorRadius;
            const double r = surface_.minorRadius;
            return transformedBox(m, {-outer, -r, -outer}, {outer, r, outer});
        }
        case ExactKind::Teapot: {
            // The corners of the oriented box, cut to the control points' box
            // (the piece lies in both).
            const Piece& p = pieces_[primitive];
            const glm::dmat3 world = glm::transpose(p.axes);  // columns: the axes
            BoundsD b;
            for (int k = 0; k < 8; ++k) {
                const glm::dvec3 x((k & 1) ? p.upper.x : p.lower.x, (k & 2) ? p.upper.y : p.lower.y,
                                   (k & 4) ? p.upper.z : p.lower.z);
                addPoint(b, world * x, k == 0);
            }
            b = padded(b);
            return {glm::max(b.lower, p.points.lower), glm::min(b.upper, p.points.upper)};
        }
        case ExactKind::Faces:
            break;
    }
    return {};
}

bool ExactShape::intersect(std::size_t primitive, const RayD& ray, double tMin, double tMax,
                           ExactHit& hit) const {
    switch (surface_.kind) {
        case ExactKind::Sphere:
            return hitSphere(ray, tMin, tMax, hit);
        case ExactKind::Cylinder:
            return hitCylinder(primitive, ray, tMin, tMax, hit);
        case ExactKind::Torus:
            return hitTorus(ray, tMin, tMax, hit);
        case ExactKind::Teapot:
            break;
        case ExactKind::Faces:
            return false;
    }
    // A piece: the packet test on one lane.
    RayLanes one;
    one.count = 1;
    for (int k = 0; k < RayLanes::kLanes; ++k)
        one.ox[k] = one.oy[k] = one.oz[k] = one.dx[k] = one.dy[k] = one.dz[k] = one.tMin[k] =
            one.tMax[k] = 0.0;
    one.ox[0] = ray.origin.x, one.oy[0] = ray.origin.y, one.oz[0] = ray.origin.z;
    one.dx[0] = ray.direction.x, one.dy[0] = ray.direction.y, one.dz[0] = ray.direction.z;
    one.tMin[0] = tMin, one.tMax[0] = tMax;
    bool may = false, found = false;
    mayHit(primitive, one, &may);
    if (may) intersect(primitive, one, &may, &hit, &found);
    return found;
}

// The slab test of a piece's oriented box, lane-wise: along each axis k
// (a row of `axes`) the ray's interval (tMin, tMax) is cut to where
// lower[k] <= axis.p <= upper[k]; an axis the ray runs parallel to (pd ==
// 0) leaves the interval as it is and rejects the ray when its origin lies
// outside the slab. An interval emptied by any axis stays empty (tMin only
// grows, tMax only shrinks), so it is tested once, at the end.
SHADEDIFF_CLONES void ExactShape::mayHit(std::size_t primitive, const RayLanes& rays,
                                         bool* out) const {
    if (surface_.kind != ExactKind::Teapot) {
        for (int i = 0; i < rays.count; ++i) out[i] = true;
        return;
    }
    // kWidth lanes at a time; RayLanes pads its lanes to a multiple of kWidth.
    static_assert(RayLanes::kLanes % kWidth == 0);
    const Piece& s = pieces_[primitive];
    for (int g = 0; g < rays.count; g += kWidth) {
        V ox, oy, oz, dx, dy, dz, lo, hi;
        std::memcpy(&ox, rays.ox + g, sizeof ox), std::memcpy(&oy, rays.oy + g, sizeof oy);
        std::memcpy(&oz, rays.oz + g, sizeof oz), std::memcpy(&dx, rays.dx + g, sizeof dx);
        std::memcpy(&dy, rays.dy + g, sizeof dy), std::memcpy(&dz, rays.dz + g, sizeof dz);
        std::memcpy(&lo, rays.tMin + g, sizeof lo), std::memcpy(&hi, rays.tMax + g, sizeof hi);
        M reject = splat(0.0) < 0.0;
        for (int k = 0; k < 3; ++k) {
            const double ax = s.axes[0][k], ay = s.axes[1][k], az = s.axes[2][k];  // row k
            const double lower = s.lower[k], upper = s.upper[k];
            const V po = (ax * ox + ay * oy) + az * oz;
            const V pd = (ax * dx + ay * dy) + az * dz;
            const V inv = 1.0 / pd;
            const V t0 = (lower - po) * inv, t1 = (upper - po) * inv;
            const M swap = t0 > t1;
            const V near = swap ? t1 : t0, far = swap ? t0 : t1;
            const M parallel = pd == 0.0;
            const V nextLo = lo < near ? near : lo, nextHi = far < hi ? far : hi;
            lo = parallel ? lo : nextLo;
            hi = parallel ? hi : nextHi;
            const M outsideSlab = (po < lower) | (po > upper), empty = lo > hi;
            reject |= parallel ? outsideSlab : empty;
        }
        for (int i = g; i < std::min(g + kWidth, rays.count); ++i) out[i] = reject[i - g] == 0;
    }
}

// The pieces' Newton iteration on kWidth lanes at a time, inlined into
// the clones.
SHADEDIFF_FLATTEN SHADEDIFF_CLONES void ExactShape::intersect(std::size_t primitive,
                                                              const RayLanes& rays, const bool* may,
                                                              ExactHit* hits, bool* found) const {
    if (surface_.kind != ExactKind::Teapot) {
        for (int i = 0; i < rays.count; ++i)
            found[i] = may[i] && intersect(primitive,
                                           {{rays.ox[i], rays.oy[i], rays.oz[i]},
                                            {rays.dx[i], rays.dy[i], rays.dz[i]}},
                                           rays.tMin[i], rays.tMax[i], hits[i]);
        return;
    }
    int lane[kWidth];
    int count = 0;
    for (int i = 0; i < rays.count; ++i) {
        found[i] = false;
        if (!may[i]) continue;
        lane[count++] = i;
        if (count == kWidth)
            hitPiece(pieces_[primitive], rays, lane, count, hits, found), count = 0;
    }
    if (count > 0) hitPiece(pieces_[primitive], rays, lane, count, hits, found);
}

void ExactShape::finish(const RayD& ray, double t, const glm::dvec3& objectNormal,
                        ExactHit& hit) const {
    finishWorld(ray, t, normalFromObject_ * objectNormal, hit);
}

void ExactShape::finishWorld(const RayD& ray, double t, const glm::dvec3& normal,
                             ExactHit& hit) const {
    hit.t = t;
    hit.position = ray.origin + t * ray.direction;
    const double len = glm::length(normal);
    hit.normal = len > 0.0 ? normal / len : glm::dvec3(0.0, 1.0, 0.0);
}

bool ExactShape::hitSphere(const RayD& ray, double tMin, double tMax, ExactHit& hit) const {
    const ObjectRay r = toObject(surface_.objectFromWorld, ray);
    const double radius = surface_.radius;
    const glm::dvec3 q = r.o - surface_.center;
    const double a = glm::dot(r.d, r.d), b = glm::dot(q, r.d), c = glm::dot(q, q) - radius * radius;
    // b^2 - a c = a (r^2 - |l|^2) with l the ray's closest approach to the
    // centre: no cancellation between b^2 and a c for a distant origin.
    const glm::dvec3 l = q - (b / a) * r.d;
    const double discriminant = a * (radius * radius - glm::dot(l, l));
    if (!(a > 0.0) || discriminant < 0.0) return false;
    double t0, t1;
    quadraticRoots(a, b, c, discriminant, t0, t1);
    const double t = t0 > tMin && t0 < tMax ? t0 : t1;
    if (!(t > tMin && t < tMax)) return false;
    const glm::dvec3 n = (q + t * r.d) / radius;  // object space, unit up to rounding
    finish(ray, t, n, hit);
    const glm::dvec3 d = glm::normalize(n);
    // makeSphere: u = phi / 2 pi around Y, v = 1 - theta / pi from the north pole.
    hit.uv = {aroundY(d.x, d.z), 1.0 - std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi};
    hit.primitive = 0;
    return true;
}

bool ExactShape::hitCylinder(std::size_t primitive, const RayD& ray, double tMin, double tMax,
                             ExactHit& hit) const {
    const ObjectRay r = toObject(surface_.objectFromWorld, ray);
    const double radius = surface_.radius, h = 0.5 * surface_.height;
    if (primitive == 0) {  // the side x^2 + z^2 = r^2, |y| <= h
        const double a = r.d.x * r.d.x + r.d.z * r.d.z;
        if (!(a > 0.0)) return false;  // along the axis: never meets the side
        const double b = r.o.x * r.d.x + r.o.z * r.d.z;
        const double c = r.o.x * r.o.x + r.o.z * r.o.z - radius * radius;
        const double lx = r.o.x - (b / a) * r.d.x, lz = r.o.z - (b / a) * r.d.z;
        const double discriminant = a * (radius * radius - (lx * lx + lz * lz));
        if (discriminant < 0.0) return false;
        double roots[2];
        quadraticRoots(a, b, c, discriminant, roots[0], roots[1]);
        for (double t : roots) {
            if (!(t > tMin && t < tMax)) continue;
            const glm::dvec3 p = r.o + t * r.d;
            if (std::abs(p.y) > h) continue;
            finish(ray, t, glm::dvec3(p.x, 0.0, p.z) / radius, hit);
            // makeCylinder: u = phi / 2 pi, v from the bottom (0) to the top (1).
            hit.uv = {aroundY(p.x, p.z), std::clamp((p.y + h) / surface_.height, 0.0, 1.0)};
            hit.primitive = 0;
            return true;
        }
        return false;
    }
    // A cap: the disc y = +h (primitive 1) or -h (2), x^2 + z^2 <= r^2.
    const double y = primitive == 1 ? h : -h;
    if (r.d.y == 0.0) return false;
    const double t = (y - r.o.y) / r.d.y;
    if (!(t > tMin && t < tMax)) return false;
    const double x = r.o.x + t * r.d.x, z = r.o.z + t * r.d.z;
    if (x * x + z * z > radius * radius) return false;
    finish(ray, t, glm::dvec3(0.0, primitive == 1 ? 1.0 : -1.0, 0.0), hit);
    // makeCylinder's caps: (u, v) = (1 + (x, z) / r) / 2 on both.
    hit.uv = {0.5 + 0.5 * x / radius, 0.5 + 0.5 * z / radius};
    hit.primitive = std::uint32_t(primitive);
    return true;
}

bool ExactShape::hitTorus(const RayD& ray, double tMin, double tMax, ExactHit& hit) const {
    const ObjectRay r = toObject(surface_.objectFromWorld, ray);
    const double R = surface_.majorRadius, rr = surface_.minorRadius;
    const double length = glm::length(r.d);
    if (!(length > 0.0)) return false;
    // Along the unit direction D by the distance s = t |d|, measured from O,
    // the ray's point closest to the centre: the polynomial's coefficients stay
    // of the torus' size however far the eye is.
    const glm::dvec3 D = r.d / length;
    const double s0 = -glm::dot(r.o, D);
    const glm::dvec3 O = r.o + s0 * D;
    const double outer = R + rr, oo = glm::dot(O, O);
    if (oo >= outer * outer) return false;  // outside the bounding sphere
    const double half = std::sqrt(outer * outer - oo);
    double lo = std::max(tMin * length - s0, -half), hi = std::min(tMax * length - s0, half);
    if (D.y != 0.0) {  // and inside the slab |y| <= r
        double a = (-rr - O.y) / D.y, b = (rr - O.y) / D.y;
        if (a > b) std::swap(a, b);
        lo = std::max(lo, a), hi = std::min(hi, b);
    } else if (std::abs(O.y) > rr) {
        return false;
    }
    if (!(lo < hi)) return false;
    // (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + z^2) at p = O + sigma D, |D| = 1.
    // It has the sign of (sqrt(x^2 + z^2) - R)^2 + y^2 - r^2 (its other
    // factor, (sqrt(x^2 + z^2) + R)^2 + y^2 - r^2, is positive).
    const double od = glm::dot(O, D), k = oo + R * R - rr * rr;
    const double dxz = D.x * D.x + D.z * D.z, oxz = O.x * O.x + O.z * O.z;
    const double odxz = O.x * D.x + O.z * D.z, r2 = 4.0 * R * R;
    const double c[5] = {k * k - r2 * oxz, 4.0 * od * k - 2.0 * r2 * odxz,
                         4.0 * od * od + 2.0 * k - r2 * dxz, 4.0 * od, 1.0};
    double roots[4];
    const int n = polynomialRoots(c, 4, lo, hi, roots);
    for (int i = 0; i < n; ++i) {
        // Polish on g(sigma) = (q - R)^2 + y^2 - r^2, q = sqrt(x^2 + z^2):
        // well conditioned at the surface, where the quartic's coefficients
        // carry the rounding of terms of size (R + r)^4.
        double sigma = roots[i];
        for (int it = 0; it < 3; ++it) {
            const glm::dvec3 p = O + sigma * D;
            const double q = std::sqrt(p.x * p.x + p.z * p.z);
            if (!(q > 0.0)) break;
            const double g = (q - R) * (q - R) + p.y * p.y - rr * rr;
            const double dg = 2.0 * (q - R) * (p.x * D.x + p.z * D.z) / q + 2.0 * p.y * D.y;
            if (dg == 0.0) break;
            const double next = sigma - g / dg;
            // A step much larger than the quartic root's error: keep the root.
            if (!(std::abs(next - sigma) < 1e-6 * outer)) break;
            sigma = next;
        }
        const double t = (s0 + sigma) / length;
        if (!(t > tMin && t < tMax)) continue;
        const glm::dvec3 p = r.o + t * r.d;
        const double q = std::sqrt(p.x * p.x + p.z * p.z);
        // Outward: from the tube's core circle to p.
        const glm::dvec3 core =
            q > 0.0 ? glm::dvec3(R * p.x / q, 0.0, R * p.z / q) : glm::dvec3(R, 0.0, 0.0);
        finish(ray, t, (p - core) / rr, hit);
        // makeTorus: u = phi / 2 pi around Y, v = psi / 2 pi around the tube.
        double v = std::atan2(p.y, q - R) / (2.0 * kPi);
        if (v < 0.0) v += 1.0;
        hit.uv = {aroundY(p.x, p.z), v < 1.0 ? v : 0.0};
        hit.primitive = 0;
        return true;
    }
    return false;
}

glm::dvec3 ExactShape::patchNormal(std::uint32_t patch, double u, double v) const {
    const BezierPatch& q = worldPatches_[patch];
    const Collapsed& c = collapsed_[patch];
    double bu[4], du[4], bv[4], dv[4];
    bernstein(u, bu, du);
    bernstein(v, bv, dv);
    auto at = [&](int a, int b) { return q[std::size_t(4 * a + b)]; };
    glm::dvec3 pu(0.0), pv(0.0);
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            pu += du[a] * bv[b] * at(a, b);
            pv += bu[a] * dv[b] * at(a, b);
        }
    // Near an edge collapsed to a point, the derivative along it vanishes
    // like the distance to it; divided by that distance exactly (the
    // collapsed edge's own points cancel term by term), it keeps full
    // precision, and at the edge it is the limit of dP/du x dP/dv.
    if ((c.v1 && v >= 0.5) || (c.v0 && v < 0.5)) {
        const int e = c.v1 && v >= 0.5 ? 3 : 0;  // the collapsed column b = e
        const double w = 1.0 - v;
        // B_b(v) / (1 - v) for b < 3, or B_b(v) / v for b > 0.
        const double f[4] = {e == 3 ? w * w : 0.0, e == 3 ? 3.0 * v * w : 3.0 * w * w,
                             e == 3 ? 3.0 * v * v : 3.0 * v * w, e == 3 ? 0.0 : v * v};
        pu = glm::dvec3(0.0);
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) pu += du[a] * f[b] * (at(a, b) - at(a, e));
    } else if ((c.u1 && u >= 0.5) || (c.u0 && u < 0.5)) {
        const int e = c.u1 && u >= 0.5 ? 3 : 0;  // the collapsed row a = e
        const double w = 1.0 - u;
        const double f[4] = {e == 3 ? w * w : 0.0, e == 3 ? 3.0 * u * w : 3.0 * w * w,
                             e == 3 ? 3.0 * u * u : 3.0 * u * w, e == 3 ? 0.0 : u * u};
        pv = glm::dvec3(0.0);
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) pv += f[a] * dv[b] * (at(a, b) - at(e, b));
    }
    return glm::cross(pu, pv);
}

// The piece test on up to kWidth rays at once, each lane computing, in the
// vector types' lane-wise IEEE operations, what a test of its ray alone
// computes, in the same order (glm::dot is (x + y) + z, glm::normalize v * (1 /
// sqrt(v.v)), std::max(a, b) a < b ? b : a): a lane's hit is the same to
// the bit whichever rays share its group. Lanes whose iteration has ended
// keep their state while the others go on.
void ExactShape::hitPiece(const Piece& s, const RayLanes& rays, const int* lane, int count,
                          ExactHit* hits, bool* found) const {
    const PieceRays r = gatherLanes(rays, lane, count);
    const V3 o = r.origin - splat(s.base), &d = r.direction;
    // The ray as the intersection of two planes n1.p = e1, n2.p = e2: Newton
    // then solves two equations in (s, t), the piece's own parameters.
    const V ax = abs(d.x), ay = abs(d.y), az = abs(d.z);
    const M alongX = (ax > ay) & (ax > az);
    const V zero = splat(0.0);
    const V3 n1 = normalize(V3{alongX ? d.y : zero, alongX ? -d.x : d.z, alongX ? zero : -d.y});
    const V3 n2 = normalize(cross(n1, d));
    const V e1 = dot(n1, o), e2 = dot(n2, o);
    const Line line{o, d, n1, n2, e1, e2, r.tMin, r.tMax};

    // The seed: where the ray meets the chord triangles (00, 10, 11) and
    // (00, 11, 01) of the piece's corners, extended beyond their edges.
    V seedS = splat(0.5), seedT = splat(0.5);
    V inside = splat(-kInf);  // how far inside its triangle the chord hit is
    auto chord = [&](const glm::dvec3& ea, const glm::dvec3& eb, bool lower) {
        const V3 pv = cross(d, splat(eb));
        const V det = dot(splat(ea), pv);
        const V3 qv = cross(o, splat(ea));
        const V inv = 1.0 / det;
        const V beta = dot(o, pv) * inv, gamma = dot(d, qv) * inv;
        // std::min({a, b, c}): the first of the smallest
        V margin = 1.0 - beta - gamma;
        margin = beta < margin ? beta : margin;
        margin = gamma < margin ? gamma : margin;
        const M take = (abs(det) > 0.0) & ~(margin <= inside);
        inside = take ? margin : inside;
        // (s, t) of the triangle's corners: (0,0) (1,0) (1,1), or (0,0) (1,1) (0,1).
        seedS = take ? (lower ? beta + gamma : beta) : seedS;
        seedT = take ? (lower ? gamma : beta + gamma) : seedT;
    };
    chord(s.c10, s.c11, true);
    chord(s.c11, s.c01, false);

    // Newton on F(s, t) = (n1.P - e1, n2.P - e2). Converged when F is at
    // the rounding of P itself, or after a step below 1e-5 of the piece:
    // Newton converges quadratically, so the error left is of order
    // (|P''| / |P'|) 1e-10, and a piece (its normals within ~10 degrees) is
    // nearly bilinear, |P''| / |P'| < 1: below 1e-10 of the piece.
    const double tolerance = 1e-14 * s.extent;
    constexpr double kOverlap = 1e-9;  // neighbouring pieces share their edges
    auto inDomain = [&](const V& x, const V& y) {
        return (x >= -kOverlap) & (x <= 1.0 + kOverlap) & (y >= -kOverlap) & (y <= 1.0 + kOverlap);
    };
    // The roots Newton reaches from (s0, t0) on the lanes of `active`, where
    // they lie in the piece (found). A grazing ray (a double root) converges
    // slowly: its iterate nearest the ray in the piece stands in where it
    // comes within kNear of the piece.
    auto solve = [&](const Line& l, V s0, V t0, M active) {
        constexpr double kNear = 1e-7;
        Roots root;
        V3 p = splat(glm::dvec3(0.0));
        V bestS = zero, bestT = zero, bestF = splat(kInf);
        V3 bestP = p;
        M converged = zero < zero, live = active;
        V st = s0, tt = t0;
        for (int it = 0; it < 16 && any(live); ++it) {
            V3 q, ps, pt;
            evaluatePower(s.power, s.ds, st, tt, q, ps, pt);
            p = select(live, q, p);
            const V f1 = dot(l.n1, q) - l.e1, f2 = dot(l.n2, q) - l.e2;
            const V fa = abs(f1), fb = abs(f2);
            const V f = fa < fb ? fb : fa;
            const M atRoot = live & (f <= tolerance);
            converged |= atRoot;
            live &= ~atRoot;
            const M better = live & inDomain(st, tt) & (f < bestF);
            bestF = better ? f : bestF, bestS = better ? st : bestS, bestT = better ? tt : bestT;
            bestP = select(better, q, bestP);
            const V j11 = dot(l.n1, ps), j12 = dot(l.n1, pt);
            const V j21 = dot(l.n2, ps), j22 = dot(l.n2, pt);
            const V det = j11 * j22 - j12 * j21;
            live &= abs(det) > 0.0;
            V stepS = (j22 * f1 - j12 * f2) / det, stepT = (j11 * f2 - j21 * f1) / det;
            const V as = abs(stepS), at = abs(stepT);
            const V len = as < at ? at : as;
            const M small = live & (len < 1e-5);
            // to first order, like the step
            p = select(small,
                       p - (V3{stepS * ps.x, stepS * ps.y, stepS * ps.z} +
                            V3{stepT * pt.x, stepT * pt.y, stepT * pt.z}),
                       p);
            converged |= small;
            // At most half the piece per step: a grazing seed does not jump
            // to a far-off root of the extended surface.
            // (rarely: a branch keeps the division off the usual path)
            const M far = len > 0.5;
            if (any(far)) {
                const V shrink = 0.5 / len;
                stepS = far ? stepS * shrink : stepS, stepT = far ? stepT * shrink : stepT;
            }
            st = live ? st - stepS : st, tt = live ? tt - stepT : tt;
            const M left = (st < -0.5) | (st > 1.5) | (tt < -0.5) | (tt > 1.5);  // left the piece
            live &= ~(small | left);
        }
        // Not converged: the nearest iterate, if near enough. Converged
        // outside the piece: the root lies in a neighbour, which finds it itself.
        const M near = ~converged & (bestF < kNear * s.extent);
        st = near ? bestS : st, tt = near ? bestT : tt;
        p = select(near, bestP, p);
        const V t = dot(p - l.o, l.d) / dot(l.d, l.d);
        root.found = active & (near | (converged & inDomain(st, tt))) & (t > l.tMin) & (t < l.tMax);
        // glm::clamp(x, 0, 1): min(max(x, 0), 1)
        st = st < 0.0 ? zero : st, tt = tt < 0.0 ? zero : tt;
        root.s = 1.0 < st ? splat(1.0) : st, root.t = 1.0 < tt ? splat(1.0) : tt;
        root.distance = t;
        root.converged = converged;
        return root;
    };
    // The outward normal direction at each root (not unit) on the lanes of `lanes`.
    auto normalAt = [&](const Roots& root, M lanes) {
        if (s.pole) {
            V3 n = splat(glm::dvec3(0.0));
            for (int i = 0; i < kWidth; ++i) {
                if (!lanes[i]) continue;
                const glm::dvec2 uv = s.origin + s.size * glm::dvec2(root.s[i], root.t[i]);
                const glm::dvec3 m = orientation_ * patchNormal(s.patch, uv.x, uv.y);
                n.x[i] = m.x, n.y[i] = m.y, n.z[i] = m.z;
            }
            return n;
        }
        // dP/ds x dP/dt of the piece points as the patch's dP/du x dP/dv.
        V3 p, ps, pt;
        evaluatePower(s.power, s.ds, root.s, root.t, p, ps, pt);
        const V3 c = cross(ps, pt);
        return V3{orientation_ * c.x, orientation_ * c.y, orientation_ * c.z};
    };
    Roots root = solve(line, seedS, seedT, r.active);
    // A ray within the piece's normal cone of its tangent plane may cross it
    // twice. The piece is a graph over the plane of its mean normal n0, so
    // from an origin on the n0 side of all of it the first crossing is the
    // one where the ray goes against the normal (from the far side, with
    // it): such a root is the nearest. Otherwise Newton also starts in each
    // quarter, and the nearest root wins.
    const V3 axis = splat(glm::dvec3(s.axes[0][0], s.axes[1][0], s.axes[2][0]));  // row 0: n0
    const M grazing = r.active & (abs(dot(axis, d)) < s.sinCone * sqrt(dot(d, d)));
    if (any(grazing)) {
        const V3 n = normalAt(root, grazing & root.found);
        const V side = dot(axis, r.origin), facing = dot(n, d);
        const M first = root.found & (((side > s.upper.x) & (facing < 0.0)) |
                                      ((side < s.lower.x) & (facing > 0.0)));
        const M again = grazing & ~first;
        // Each such ray's four starts at once, a lane each; the nearest root
        // wins, taken in the quarters' order.
        static_assert(kWidth == 4, "one lane a quarter");
        const V quarterS = {0.25, 0.75, 0.25, 0.75}, quarterT = {0.25, 0.25, 0.75, 0.75};
        for (int i = 0; i < kWidth; ++i) {
            if (!again[i]) continue;
            const Roots q = solve(broadcast(line, i), quarterS, quarterT, zero == zero);
            for (int k = 0; k < kWidth; ++k) {
                if (!q.found[k] || (root.found[i] && !(q.distance[k] < root.distance[i]))) continue;
                root.s[i] = q.s[k], root.t[i] = q.t[k], root.distance[i] = q.distance[k];
                root.converged[i] = q.converged[k], root.found[i] = -1;
            }
        }
    }
    const V3 n = normalAt(root, root.found);
    // finishWorld's operations on every lane: unit normal, position, (u, v).
    const V length = sqrt(dot(n, n));
    const M degenerate = ~(length > 0.0);
    const V3 unit = {degenerate ? zero : n.x / length, degenerate ? splat(1.0) : n.y / length,
                     degenerate ? zero : n.z / length};
    const V3 position =
        r.origin + V3{root.distance * d.x, root.distance * d.y, root.distance * d.z};
    const V u = s.origin.x + s.size * root.s, v = s.origin.y + s.size * root.t;
    for (int i = 0; i < count; ++i) {
        found[lane[i]] = root.found[i] != 0;
        if (!found[lane[i]]) continue;
        ExactHit& hit = hits[lane[i]];
        hit.t = root.distance[i];
        hit.position = {position.x[i], position.y[i], position.z[i]};
        hit.normal = {unit.x[i], unit.y[i], unit.z[i]};
        hit.uv = {u[i], v[i]};
        hit.primitive = s.patch;
        hit.converged = root.converged[i] != 0;
    }
}

}  // namespace shadediff::raytrace
