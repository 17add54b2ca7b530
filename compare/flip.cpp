// FLIP (compare/flip.h). Written from the FLIP papers and the reference
// tool's documented behaviour; every constant below is the papers' or the
// reference tool's. All arithmetic is in float, in the reference tool's
// order, so that its figures are reproduced to rounding.
//
// Layout: two passes over the rows, each split into chunks of rows
// (src/util/parallel.h). Pass 1 converts a row of both images to YCxCz and
// filters it horizontally (colour: the CSF filters; features: Gaussian and
// its first and second derivatives) into planes of w x h floats; pass 2
// filters those vertically and turns each pixel into its FLIP value. Each
// pixel is computed the same way whatever the chunk, so the map does not
// depend on the number of threads.
#include "compare/flip.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "compare/colormaps.h"
#include "src/util/error.h"
#include "src/util/parallel.h"

namespace shadediff::compare {

namespace {

constexpr float kPi = 3.14159265358979f;  // the reference tool's float pi

// FLIP's parameters (HPG 2020, section 4): colour difference exponent q_c,
// the knee p_c of the remap (a fraction of the largest distance) and where
// it lands, p_t; the feature filters' width w (degrees) and exponent q_f.
constexpr float kQc = 0.7f, kPc = 0.4f, kPt = 0.95f, kW = 0.082f, kQf = 0.5f;

// The contrast sensitivity functions as sums of Gaussians in the spatial
// domain, a sqrt(pi / b) exp(-pi^2 x^2 / b) with x in degrees (HPG 2020,
// eq. 3 and table 1): achromatic, red-green, blue-yellow (two terms).
struct CsfTerm {
    float a, b;
};
constexpr CsfTerm kCsfY = {1.0f, 0.0047f};
constexpr CsfTerm kCsfCx = {1.0f, 0.0053f};
constexpr CsfTerm kCsfCz1 = {34.1f, 0.04f};
constexpr CsfTerm kCsfCz2 = {13.5f, 0.025f};
constexpr float kCsfLargestB = 0.04f;  // sets the filter radius: 3 standard deviations of it

// D65 white in XYZ (Y = 1), and its reciprocal as the reference tool writes it.
constexpr float kWhite[3] = {0.950428545f, 1.000000000f, 1.088900371f};
constexpr float kInvWhite[3] = {1.052156925f, 1.000000000f, 0.918357670f};

// Linear sRGB (D65) to XYZ and back.
constexpr float kRgbToXyz[3][3] = {
    {10135552.0f / 24577794.0f, 8788810.0f / 24577794.0f, 4435075.0f / 24577794.0f},
    {2613072.0f / 12288897.0f, 8788810.0f / 12288897.0f, 887015.0f / 12288897.0f},
    {1425312.0f / 73733382.0f, 8788810.0f / 73733382.0f, 70074185.0f / 73733382.0f}};
constexpr float kXyzToRgb[3][3] = {{3.241003275f, -1.537398934f, -0.498615861f},
                                   {-0.969224334f, 1.875930071f, 0.041554224f},
                                   {0.055639423f, -0.204011202f, 1.057148933f}};

// The tone mappers as (c0 x^2 + c1 x + c2) / (c3 x^2 + c4 x + c5) per
// channel. ACES: Narkowicz's fit with its 0.6 pre-exposure cancelled;
// Hable: the Uncharted 2 curve's fit; Reinhard: only its exposure range
// uses this row (x / (1 + x)); the mapping itself is x / (1 + Y).
constexpr float kToneCoefficients[3][6] = {
    {0.6f * 0.6f * 2.51f, 0.6f * 0.03f, 0.0f, 0.6f * 0.6f * 2.43f, 0.6f * 0.59f, 0.14f},
    {0.231683f, 0.013791f, 0.0f, 0.18f, 0.3f, 0.018f},
    {0.0f, 1.0f, 0.0f, 0.0f, 1.0f, 1.0f}};
constexpr float kToneTarget = 0.85f;  // HDR-FLIP: the tone-mapped value the exposures aim at

// Clamps to [lo, hi] with NaN -> lo, as the reference tool's max/min macros.
inline float clampUnit(float v) {
    const float m = v > 0.0f ? v : 0.0f;
    return m > 1.0f ? 1.0f : m;
}

inline float luminance709(float r, float g, float b) {
    return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

struct Vec3 {
    float x, y, z;
};

inline Vec3 rgbToXyz(Vec3 c) {
    return {kRgbToXyz[0][0] * c.x + kRgbToXyz[0][1] * c.y + kRgbToXyz[0][2] * c.z,
            kRgbToXyz[1][0] * c.x + kRgbToXyz[1][1] * c.y + kRgbToXyz[1][2] * c.z,
            kRgbToXyz[2][0] * c.x + kRgbToXyz[2][1] * c.y + kRgbToXyz[2][2] * c.z};
}

inline Vec3 xyzToRgb(Vec3 c) {
    return {kXyzToRgb[0][0] * c.x + kXyzToRgb[0][1] * c.y + kXyzToRgb[0][2] * c.z,
            kXyzToRgb[1][0] * c.x + kXyzToRgb[1][1] * c.y + kXyzToRgb[1][2] * c.z,
            kXyzToRgb[2][0] * c.x + kXyzToRgb[2][1] * c.y + kXyzToRgb[2][2] * c.z};
}

// Linear RGB to YCxCz: CIELab without the cube root (Y in [-16, 100]).
inline Vec3 rgbToYcxcz(Vec3 c) {
    Vec3 v = rgbToXyz(c);
    v = {v.x * kInvWhite[0], v.y * kInvWhite[1], v.z * kInvWhite[2]};
    return {116.0f * v.y - 16.0f, 500.0f * (v.x - v.y), 200.0f * (v.y - v.z)};
}

inline Vec3 ycxczToXyz(Vec3 c) {
    const float y = (c.x + 16.0f) / 116.0f;
    const float cx = c.y / 500.0f;
    const float cz = c.z / 200.0f;
    return {(y + cx) * kWhite[0], y * kWhite[1], (y - cz) * kWhite[2]};
}

inline Vec3 xyzToLab(Vec3 v) {
    constexpr float delta = 6.0f / 29.0f;
    constexpr float deltaSquare = delta * delta;
    constexpr float deltaCube = delta * deltaSquare;
    constexpr float factor = 1.0f / (3.0f * deltaSquare);
    constexpr float term = 4.0f / 29.0f;
    auto f = [&](float t) { return t > deltaCube ? std::pow(t, 1.0f / 3.0f) : factor * t + term; };
    const float fx = f(v.x * kInvWhite[0]), fy = f(v.y * kInvWhite[1]), fz = f(v.z * kInvWhite[2]);
    return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

// CIELab with the Hunt adjustment: a and b scaled by L / 100.
inline Vec3 hunt(Vec3 lab) { return {lab.x, 0.01f * lab.x * lab.y, 0.01f * lab.x * lab.z}; }

// HyAB: city-block distance in L, Euclidean in (a, b).
inline float hyab(Vec3 p, Vec3 q) {
    const float da = p.y - q.y, db = p.z - q.z;
    return std::fabs(p.x - q.x) + std::sqrt(da * da + db * db);
}

// The largest colour distance FLIP expects, green against blue, ^ q_c.
float maxColourDistance() {
    const Vec3 green = hunt(xyzToLab(rgbToXyz({0.0f, 1.0f, 0.0f})));
    const Vec3 blue = hunt(xyzToLab(rgbToXyz({0.0f, 0.0f, 1.0f})));
    return std::pow(hyab(green, blue), kQc);
}

// The filters, one weight per tap from -radius to radius.
struct Filters {
    int colourRadius = 0, featureRadius = 0;
    std::vector<float> y, cx, cz1, cz2;  // CSF (the blue-yellow one as two separable terms)
    std::vector<float> g, dg, ddg;       // feature: Gaussian, first and second derivative
};

// The CSF filters at `ppd`: each term sampled at x = k / ppd degrees over 3
// standard deviations of the widest term; Y and Cx normalised to sum 1.
// The blue-yellow filter, a sum of two Gaussians, is separated as two terms
// whose 2D sum is w1(x) w1(y) + w2(x) w2(y): each 1D term is the square
// root of its 2D amplitude times the Gaussian (sqrt(a sqrt(pi / b))
// exp(-pi^2 x^2 / b)), both scaled by 1 / sqrt(S1^2 + S2^2), S the sums,
// so the 2D filter sums to 1.
void setColourFilters(Filters& f, float ppd) {
    const float piSquare = kPi * kPi;
    const int r = int(std::ceil(3.0f * std::sqrt(kCsfLargestB / (2.0f * piSquare)) * ppd));
    f.colourRadius = r;
    const int n = 2 * r + 1;
    f.y.resize(n), f.cx.resize(n), f.cz1.resize(n), f.cz2.resize(n);
    auto gaussian = [&](float x2, CsfTerm t) {
        return t.a * std::sqrt(kPi / t.b) * std::exp(-piSquare * x2 / t.b);
    };
    auto gaussianRoot = [&](float x2, CsfTerm t) {
        return std::sqrt(t.a * std::sqrt(kPi / t.b)) * std::exp(-piSquare * x2 / t.b);
    };
    const float dx = 1.0f / ppd;
    float sumY = 0, sumCx = 0, sumCz1 = 0, sumCz2 = 0;
    for (int i = 0; i < n; ++i) {
        const float x = float(i - r) * dx;
        const float x2 = x * x;
        f.y[i] = gaussian(x2, kCsfY);
        f.cx[i] = gaussian(x2, kCsfCx);
        f.cz1[i] = gaussianRoot(x2, kCsfCz1);
        f.cz2[i] = gaussianRoot(x2, kCsfCz2);
        sumY += f.y[i], sumCx += f.cx[i], sumCz1 += f.cz1[i], sumCz2 += f.cz2[i];
    }
    const float normY = 1.0f / sumY, normCx = 1.0f / sumCx;
    const float normCz = 1.0f / std::sqrt(sumCz1 * sumCz1 + sumCz2 * sumCz2);
    for (int i = 0; i < n; ++i) {
        f.y[i] *= normY, f.cx[i] *= normCx;
        f.cz1[i] *= normCz, f.cz2[i] *= normCz;
    }
}

// The feature filters: a Gaussian of standard deviation w / 2 degrees
// (in pixels: 0.5 w ppd) over 3 standard deviations, sampled at whole
// pixels, normalised to sum 1; its first and second derivatives with their
// positive weights normalised to sum 1 and their negative ones to -1.
void setFeatureFilters(Filters& f, float ppd) {
    const float sd = 0.5f * kW * ppd;
    const int r = int(std::ceil(3.0f * sd));
    f.featureRadius = r;
    const int n = 2 * r + 1;
    f.g.resize(n), f.dg.resize(n), f.ddg.resize(n);
    float gSum = 0, dgPositive = 0, dgNegative = 0, ddgPositive = 0, ddgNegative = 0;
    for (int i = 0; i < n; ++i) {
        const float x = float(i - r);
        const float g = std::exp(-(x * x) / (2.0f * sd * sd));
        const float dg = -x * g;
        const float ddg = (x * x / (sd * sd) - 1.0f) * g;
        gSum += g;
        (dg > 0.0f ? dgPositive : dgNegative) += dg > 0.0f ? dg : -dg;
        (ddg > 0.0f ? ddgPositive : ddgNegative) += ddg > 0.0f ? ddg : -ddg;
        f.g[i] = g, f.dg[i] = dg, f.ddg[i] = ddg;
    }
    for (int i = 0; i < n; ++i) {
        f.g[i] /= gSum;
        f.dg[i] /= f.dg[i] > 0.0f ? dgPositive : dgNegative;
        f.ddg[i] /= f.ddg[i] > 0.0f ? ddgPositive : ddgNegative;
    }
}

// How pass 1 turns a pixel's linear RGB into what LDR-FLIP takes (linear
// RGB in [0, 1]): clamped (LDR), or exposed by `scale`, tone mapped and
// clamped (one exposure of HDR-FLIP).
struct PixelTransform {
    bool hdr = false;
    float scale = 1.0f;  // 2^exposure
    ToneMapper toneMapper = ToneMapper::Aces;

    Vec3 operator()(const glm::vec4& p) const {
        if (!hdr) return {clampUnit(p.r), clampUnit(p.g), clampUnit(p.b)};
        Vec3 c = {p.r * scale, p.g * scale, p.b * scale};
        if (toneMapper == ToneMapper::Reinhard) {
            const float k = 1.0f / (1.0f + luminance709(c.x, c.y, c.z));
            c = {c.x * k, c.y * k, c.z * k};
        } else {
            const float* t = kToneCoefficients[toneMapper == ToneMapper::Aces ? 0 : 1];
            auto map = [t](float x) {
                return ((x * x) * t[0] + x * t[1] + t[2]) / (x * x * t[3] + x * t[4] + t[5]);
            };
            c = {map(c.x), map(c.y), map(c.z)};
        }
        return {clampUnit(c.x), clampUnit(c.y), clampUnit(c.z)};
    }
};

// The planes pass 1 writes, per image (0: reference, 1: test), w x h each.
enum Plane { kY, kCx, kCz1, kCz2, kEdgeX, kPointX, kSmooth, kPlaneCount };

struct Work {
    int width = 0, height = 0, threads = 1;
    Filters filters;
    float cmax = 0, pccmax = 0;
    std::vector<float> planes[2][kPlaneCount];
};

// One row of both images, padded by `pad` pixels of their edge values on
// either side: Y, Cx, Cz and Y normalised to [0, 1].
struct RowScratch {
    std::vector<float> y, cx, cz, yn;
    std::vector<float> acc[2][8];  // pass 2 accumulators
};

// Pass 1 over rows [y0, y1).
void horizontalRows(Work& w, const Frame& image, int which, const PixelTransform& transform, int y0,
                    int y1, RowScratch& s) {
    const int width = w.width;
    const Filters& f = w.filters;
    const int pad = std::max(f.colourRadius, f.featureRadius);
    const std::size_t padded = std::size_t(width) + 2 * pad;
    s.y.resize(padded), s.cx.resize(padded), s.cz.resize(padded), s.yn.resize(padded);
    constexpr float oneOver116 = 1.0f / 116.0f, sixteenOver116 = 16.0f / 116.0f;
    for (int y = y0; y < y1; ++y) {
        const glm::vec4* row = &image.rgba[std::size_t(y) * width];
        for (int x = 0; x < width; ++x) {
            const Vec3 c = rgbToYcxcz(transform(row[x]));
            s.y[pad + x] = c.x, s.cx[pad + x] = c.y, s.cz[pad + x] = c.z;
            s.yn[pad + x] = c.x * oneOver116 + sixteenOver116;
        }
        for (std::vector<float>* v : {&s.y, &s.cx, &s.cz, &s.yn}) {
            std::fill(v->begin(), v->begin() + pad, (*v)[pad]);
            std::fill(v->begin() + pad + width, v->end(), (*v)[pad + width - 1]);
        }
        float* out[kPlaneCount];
        for (int p = 0; p < kPlaneCount; ++p)
            out[p] = w.planes[which][p].data() + std::size_t(y) * width;
        for (int p = 0; p < kPlaneCount; ++p) std::fill(out[p], out[p] + width, 0.0f);
        // Each output is a sum over the taps in order, as the reference's.
        const int rc = f.colourRadius;
        for (int k = 0; k < 2 * rc + 1; ++k) {
            const float* yy = s.y.data() + pad - rc + k;
            const float* cx = s.cx.data() + pad - rc + k;
            const float* cz = s.cz.data() + pad - rc + k;
            const float wy = f.y[k], wcx = f.cx[k], wz1 = f.cz1[k], wz2 = f.cz2[k];
            for (int x = 0; x < width; ++x) {
                out[kY][x] += wy * yy[x];
                out[kCx][x] += wcx * cx[x];
                out[kCz1][x] += wz1 * cz[x];
                out[kCz2][x] += wz2 * cz[x];
            }
        }
        const int rf = f.featureRadius;
        for (int k = 0; k < 2 * rf + 1; ++k) {
            const float* yn = s.yn.data() + pad - rf + k;
            const float wg = f.g[k], wd = f.dg[k], wdd = f.ddg[k];
            for (int x = 0; x < width; ++x) {
                out[kEdgeX][x] += wd * yn[x];
                out[kPointX][x] += wdd * yn[x];
                out[kSmooth][x] += wg * yn[x];
            }
        }
    }
}

// The colour difference of two filtered YCxCz pixels, remapped to [0, 1].
inline float colourDifference(const Work& w, Vec3 ref, Vec3 test) {
    auto toHunt = [](Vec3 c) {
        const Vec3 rgb = xyzToRgb(ycxczToXyz(c));
        return hunt(xyzToLab(rgbToXyz({clampUnit(rgb.x), clampUnit(rgb.y), clampUnit(rgb.z)})));
    };
    float d = std::pow(hyab(toHunt(ref), toHunt(test)), kQc);
    if (d < w.pccmax)
        d *= kPt / w.pccmax;
    else
        d = kPt + ((d - w.pccmax) / (w.cmax - w.pccmax)) * (1.0f - kPt);
    return d;
}

// Pass 2 over rows [y0, y1): FLIP into map (LDR), or the larger of it and
// what map holds (one HDR exposure; exposureMap, when not null, gets
// `exposureValue` where this exposure is larger).
void verticalRows(const Work& w, int y0, int y1, RowScratch& s, float* map, float* exposureMap,
                  float exposureValue, bool keepLarger) {
    const int width = w.width, height = w.height;
    const Filters& f = w.filters;
    constexpr float normalization = 0.70710678118654752f;  // 1 / sqrt(2)
    for (int i = 0; i < 2; ++i)
        for (auto& a : s.acc[i]) a.resize(width);
    for (int y = y0; y < y1; ++y) {
        for (int i = 0; i < 2; ++i)
            for (auto& a : s.acc[i]) std::fill(a.begin(), a.end(), 0.0f);
        const int rc = f.colourRadius;
        for (int k = 0; k < 2 * rc + 1; ++k) {
            const std::size_t row = std::size_t(std::clamp(y - rc + k, 0, height - 1)) * width;
            const float wy = f.y[k], wcx = f.cx[k], wz1 = f.cz1[k], wz2 = f.cz2[k];
            for (int i = 0; i < 2; ++i) {
                const float* py = w.planes[i][kY].data() + row;
                const float* pcx = w.planes[i][kCx].data() + row;
                const float* pz1 = w.planes[i][kCz1].data() + row;
                const float* pz2 = w.planes[i][kCz2].data() + row;
                float* ay = s.acc[i][0].data();
                float* acx = s.acc[i][1].data();
                float* az1 = s.acc[i][2].data();
                float* az2 = s.acc[i][3].data();
                for (int x = 0; x < width; ++x) {
                    ay[x] += wy * py[x];
                    acx[x] += wcx * pcx[x];
                    az1[x] += wz1 * pz1[x];
                    az2[x] += wz2 * pz2[x];
                }
            }
        }
        const int rf = f.featureRadius;
        for (int k = 0; k < 2 * rf + 1; ++k) {
            const std::size_t row = std::size_t(std::clamp(y - rf + k, 0, height - 1)) * width;
            const float wg = f.g[k], wd = f.dg[k], wdd = f.ddg[k];
            for (int i = 0; i < 2; ++i) {
                const float* ex = w.planes[i][kEdgeX].data() + row;
                const float* px = w.planes[i][kPointX].data() + row;
                const float* sm = w.planes[i][kSmooth].data() + row;
                float* adx = s.acc[i][4].data();
                float* addx = s.acc[i][5].data();
                float* ady = s.acc[i][6].data();
                float* addy = s.acc[i][7].data();
                for (int x = 0; x < width; ++x) {
                    adx[x] += wg * ex[x];
                    addx[x] += wg * px[x];
                    ady[x] += wd * sm[x];
                    addy[x] += wdd * sm[x];
                }
            }
        }
        const std::size_t rowStart = std::size_t(y) * width;
        for (int x = 0; x < width; ++x) {
            const auto& r = s.acc[0];
            const auto& t = s.acc[1];
            const float colour = colourDifference(w, {r[0][x], r[1][x], r[2][x] + r[3][x]},
                                                  {t[0][x], t[1][x], t[2][x] + t[3][x]});
            const float edgeRef = std::sqrt(r[4][x] * r[4][x] + r[6][x] * r[6][x]);
            const float edgeTest = std::sqrt(t[4][x] * t[4][x] + t[6][x] * t[6][x]);
            const float pointRef = std::sqrt(r[5][x] * r[5][x] + r[7][x] * r[7][x]);
            const float pointTest = std::sqrt(t[5][x] * t[5][x] + t[7][x] * t[7][x]);
            const float edge = std::fabs(edgeRef - edgeTest);
            const float point = std::fabs(pointRef - pointTest);
            const float feature = std::pow(normalization * (edge > point ? edge : point), kQf);
            const float value = std::pow(colour, 1.0f - feature);
            float& out = map[rowStart + x];
            if (!keepLarger) {
                out = value;
            } else if (value > out) {
                out = value;
                if (exposureMap) exposureMap[rowStart + x] = exposureValue;
            }
        }
    }
}

// One LDR-FLIP of both frames through `transform` into map.
void ldrFlip(Work& w, const Frame& ref, const Frame& test, const PixelTransform& transform,
             float* map, float* exposureMap, float exposureValue, bool keepLarger) {
    const int chunks = parallel::chunkCount(w.height);
    std::vector<RowScratch> scratch(std::size_t(w.threads));
    parallel::forEachChunk(chunks, w.threads, [&](int chunk, int worker) {
        const int y0 = chunk * parallel::kChunkRows;
        const int y1 = std::min(w.height, y0 + parallel::kChunkRows);
        horizontalRows(w, ref, 0, transform, y0, y1, scratch[std::size_t(worker)]);
        horizontalRows(w, test, 1, transform, y0, y1, scratch[std::size_t(worker)]);
    });
    parallel::forEachChunk(chunks, w.threads, [&](int chunk, int worker) {
        const int y0 = chunk * parallel::kChunkRows;
        const int y1 = std::min(w.height, y0 + parallel::kChunkRows);
        verticalRows(w, y0, y1, scratch[std::size_t(worker)], map, exposureMap, exposureValue,
                     keepLarger);
    });
}

// The exposed value at which the tone mapper's row reaches kToneTarget:
// the larger root of (c0 - t c3) x^2 + (c1 - t c4) x + (c2 - t c5) = 0.
float toneTargetInput(ToneMapper t) {
    const float* c = kToneCoefficients[t == ToneMapper::Aces ? 0 : t == ToneMapper::Hable ? 1 : 2];
    const float a = c[0] - kToneTarget * c[3];
    const float b = c[1] - kToneTarget * c[4];
    const float k = c[2] - kToneTarget * c[5];
    if (a == 0.0f) return -k / b;
    const float d1 = -0.5f * (b / a);
    const float d2 = std::sqrt((d1 * d1) - (k / a));
    return d1 + d2;
}

// Bits of a non-negative float, in the order of the values.
inline std::uint32_t floatBits(float v) { return std::bit_cast<std::uint32_t>(v); }

Error usage(const std::string& message) { return Error(ExitCode::Usage, "flip: " + message); }

}  // namespace

const char* toString(ToneMapper t) {
    switch (t) {
        case ToneMapper::Aces:
            return "aces";
        case ToneMapper::Hable:
            return "hable";
        case ToneMapper::Reinhard:
            return "reinhard";
    }
    return "?";
}

std::optional<ToneMapper> parseToneMapper(std::string_view s) {
    std::string lower(s);
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "aces") return ToneMapper::Aces;
    if (lower == "hable") return ToneMapper::Hable;
    if (lower == "reinhard") return ToneMapper::Reinhard;
    return std::nullopt;
}

float flipPixelsPerDegree(float distance, float resolutionX, float monitorWidth) {
    return distance * (resolutionX / monitorWidth) * (kPi / 180.0f);
}

float flipDefaultPpd() { return flipPixelsPerDegree(0.7f, 3840.0f, 0.7f); }

FlipExposureRange flipExposureRange(const Frame& ref, ToneMapper toneMapper) {
    const float x = toneTargetInput(toneMapper);
    std::vector<float> lum;
    lum.reserve(ref.pixelCount());
    float yMax = -std::numeric_limits<float>::infinity();
    for (const glm::vec4& p : ref.rgba) {
        const float y = luminance709(p.r, p.g, p.b);
        if (!std::isfinite(y)) continue;
        lum.push_back(y);
        yMax = std::max(yMax, y);
    }
    FlipExposureRange range;
    if (!(yMax > 0.0f)) return range;  // nothing lit: start = stop = 0
    auto median = [](std::vector<float>& v) {
        const std::size_t m = v.size() / 2;
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(m), v.end());
        return v[m];
    };
    float yMedian = median(lum);
    if (!(yMedian > 0.0f)) {
        std::erase_if(lum, [](float y) { return !(y > 0.0f); });
        yMedian = median(lum);
        range.medianOfPositive = true;
    }
    range.start = float(std::log2(double(x / yMax)));
    range.stop = float(std::log2(double(x / yMedian)));
    return range;
}

int flipExposureCount(float start, float stop) {
    return int(std::max(2.0f, std::ceil(stop - start)));
}

namespace {

// The values of a map over a mask in buckets by the top bits of the floats
// (values >= 0: bit order is value order), with their counts and sums, so
// that a weighted percentile sorts one bucket, not the image.
struct FlipBuckets {
    static constexpr int kShift = 15;
    std::span<const float> map;
    std::span<const std::uint8_t> mask;
    std::size_t size = (std::size_t(floatBits(1.0f)) >> kShift) + 2;
    std::vector<std::uint32_t> count = std::vector<std::uint32_t>(size, 0);
    std::vector<double> sum = std::vector<double>(size, 0.0);
    double total = 0, lo = std::numeric_limits<double>::infinity(), hi = 0;
    std::uint64_t pixels = 0;

    std::size_t bucketOf(float v) const {
        return std::min(std::size_t(floatBits(v > 0.0f ? v : 0.0f)) >> kShift, size - 1);
    }
    bool counted(std::size_t i) const { return mask.empty() || mask[i]; }

    FlipBuckets(std::span<const float> m, std::span<const std::uint8_t> k) : map(m), mask(k) {
        for (std::size_t i = 0; i < map.size(); ++i) {
            if (!counted(i)) continue;
            const float v = map[i];
            ++pixels;
            total += v;
            lo = std::min(lo, double(v));
            hi = std::max(hi, double(v));
            const std::size_t b = bucketOf(v);
            ++count[b];
            sum[b] += v;
        }
    }

    // In ascending order, the first value at which the running sum exceeds
    // p times the total.
    double weightedPercentile(double p) const {
        const double target = p * total;
        if (!(total > 0.0)) return 0.0;
        double running = 0;
        for (std::size_t b = 0; b < size; ++b) {
            if (running + sum[b] <= target) {
                running += sum[b];
                continue;
            }
            std::vector<float> values;
            values.reserve(count[b]);
            for (std::size_t i = 0; i < map.size(); ++i)
                if (counted(i) && bucketOf(map[i]) == b) values.push_back(map[i]);
            std::sort(values.begin(), values.end());
            for (float v : values) {
                running += v;
                if (running > target) return v;
            }
            return values.empty() ? hi : values.back();
        }
        return hi;
    }
};

}  // namespace

FlipStats flipStats(std::span<const float> map, std::span<const std::uint8_t> mask) {
    const FlipBuckets buckets(map, mask);
    FlipStats s;
    s.pixels = buckets.pixels;
    if (s.pixels == 0) return s;
    s.mean = buckets.total / double(s.pixels);
    s.min = buckets.lo;
    s.max = buckets.hi;
    s.weightedMedian = buckets.weightedPercentile(0.5);
    s.weightedQuartile1 = buckets.weightedPercentile(0.25);
    s.weightedQuartile3 = buckets.weightedPercentile(0.75);
    return s;
}

double flipWeightedPercentile(std::span<const float> map, double p,
                              std::span<const std::uint8_t> mask) {
    return FlipBuckets(map, mask).weightedPercentile(p);
}

FlipVerdict applyFlipRule(const FlipResult& result, const FlipRule& rule,
                          std::span<const std::uint8_t> mask) {
    FlipVerdict v;
    if (rule.failMean == rule.failMean && result.stats.pixels > 0 &&
        result.stats.mean > rule.failMean)
        v.failed = true;
    if (rule.percentile == rule.percentile) {
        v.percentileValue = flipWeightedPercentile(result.map, rule.percentile / 100.0, mask);
        if (result.stats.pixels > 0 && v.percentileValue > rule.percentileThreshold)
            v.failed = true;
    }
    return v;
}

void parseFlipPercentileRule(const std::string& text, FlipRule& rule) {
    auto bad = [&](const std::string& why) {
        return Error(ExitCode::Usage, "--fail-flip-percentile: '" + text + "': " + why);
    };
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos) throw bad("expected P:T, e.g. 50:0.1");
    auto number = [&](const std::string& part, const char* what) {
        std::size_t used = 0;
        double v = 0;
        try {
            v = std::stod(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (part.empty() || used != part.size() || !std::isfinite(v))
            throw bad(std::string(what) + " '" + part + "' is not a number");
        return v;
    };
    const double p = number(text.substr(0, colon), "the percentile");
    const double t = number(text.substr(colon + 1), "the threshold");
    if (p < 0.0 || p > 100.0) throw bad("the percentile must be in [0, 100]");
    if (t < 0.0 || t > 1.0) throw bad("the threshold must be in [0, 1]");
    rule.percentile = p;
    rule.percentileThreshold = t;
}

std::array<FlipRegionStats, kRegionCount> flipByRegion(std::span<const float> map,
                                                       std::span<const Region> regions,
                                                       std::span<const std::uint8_t> mask) {
    std::array<FlipRegionStats, kRegionCount> out{};
    std::array<double, kRegionCount> sums{};
    for (std::size_t i = 0; i < map.size() && i < regions.size(); ++i) {
        if (!mask.empty() && !mask[i]) continue;
        FlipRegionStats& r = out[std::size_t(regions[i])];
        ++r.pixels;
        sums[std::size_t(regions[i])] += map[i];
        r.max = std::max(r.max, double(map[i]));
    }
    for (int k = 0; k < kRegionCount; ++k)
        if (out[k].pixels) out[k].mean = sums[k] / double(out[k].pixels);
    return out;
}

FlipResult flipFrames(const Frame& ref, const Frame& test, const FlipOptions& options) {
    if (ref.width != test.width || ref.height != test.height)
        throw Error(ExitCode::SizeMismatch,
                    "flip: image sizes differ: reference " + std::to_string(ref.width) + "x" +
                        std::to_string(ref.height) + ", test " + std::to_string(test.width) + "x" +
                        std::to_string(test.height));
    const float ppd = options.ppd == 0.0f ? flipDefaultPpd() : options.ppd;
    if (!(ppd > 0.0f) || !std::isfinite(ppd))
        throw usage("pixels per degree must be positive, not " + std::to_string(ppd));
    if (!options.mask.empty() && options.mask.size() != ref.pixelCount())
        throw usage("the mask has " + std::to_string(options.mask.size()) + " pixels, the images " +
                    std::to_string(ref.pixelCount()));
    FlipResult result;
    result.width = ref.width;
    result.height = ref.height;
    result.hdr = options.hdr;
    result.ppd = ppd;
    result.map.assign(ref.pixelCount(), 0.0f);
    if (ref.pixelCount() == 0) return result;

    Work w;
    w.width = ref.width;
    w.height = ref.height;
    w.threads = parallel::workerCount(options.threads, parallel::chunkCount(ref.height));
    setColourFilters(w.filters, ppd);
    setFeatureFilters(w.filters, ppd);
    w.cmax = maxColourDistance();
    w.pccmax = kPc * w.cmax;
    for (auto& image : w.planes)
        for (auto& plane : image) plane.resize(ref.pixelCount());

    if (!options.hdr) {
        ldrFlip(w, ref, test, PixelTransform{}, result.map.data(), nullptr, 0.0f, false);
    } else {
        result.toneMapper = options.toneMapper;
        if (!options.startExposure || !options.stopExposure) {
            const FlipExposureRange range = flipExposureRange(ref, options.toneMapper);
            result.startExposure = options.startExposure.value_or(range.start);
            result.stopExposure = options.stopExposure.value_or(range.stop);
            result.medianOfPositive = !options.stopExposure && range.medianOfPositive;
        } else {
            result.startExposure = *options.startExposure;
            result.stopExposure = *options.stopExposure;
        }
        if (!std::isfinite(result.startExposure) || !std::isfinite(result.stopExposure))
            throw usage("exposures must be finite");
        if (result.startExposure > result.stopExposure)
            throw usage("the start exposure (" + std::to_string(result.startExposure) +
                        ") must not be above the stop exposure (" +
                        std::to_string(result.stopExposure) + ")");
        if (options.exposures == 1 || options.exposures < 0)
            throw usage("the number of exposures must be at least 2, not " +
                        std::to_string(options.exposures));
        result.exposures = options.exposures
                               ? options.exposures
                               : flipExposureCount(result.startExposure, result.stopExposure);
        if (options.exposureMap) result.exposureMap.assign(ref.pixelCount(), 0.0f);
        const float step =
            (result.stopExposure - result.startExposure) / float(result.exposures - 1);
        for (int i = 0; i < result.exposures; ++i) {
            PixelTransform t;
            t.hdr = true;
            t.toneMapper = options.toneMapper;
            t.scale = std::pow(2.0f, result.startExposure + float(i) * step);
            ldrFlip(w, ref, test, t, result.map.data(),
                    options.exposureMap ? result.exposureMap.data() : nullptr,
                    float(i) / float(result.exposures - 1), true);
        }
    }
    result.stats = flipStats(result.map, options.mask);
    return result;
}

RgbImage renderFlipMap(const FlipResult& result) {
    RgbImage image;
    image.width = result.width;
    image.height = result.height;
    image.pixels.resize(result.map.size() * 3);
    for (std::size_t i = 0; i < result.map.size(); ++i) {
        // The reference tool's 256 steps (its index wraps: only 1.0 exactly
        // reaches 255).
        const int step = int(result.map[i] * 255.0f + 0.5f) % 256;
        std::memcpy(&image.pixels[i * 3], kMagma256Table[std::size_t(step)].data(), 3);
    }
    return image;
}

}  // namespace shadediff::compare
