// Code-generation attributes of the ray tracer's hot functions
// (raytracer.cpp's packet loop, exact_surface.cpp's exact intersections).
// Internal to raytrace/.
#pragma once

// On a function: every call inside it inlined (GCC, Clang). The shading
// model passes its structs by value, as GLSL does; inlined whole into the
// tracer, those copies and the calls between its small functions go away
// (measured: docs/perf-raytrace.md).
#if defined(__GNUC__)
#define SHADEDIFF_FLATTEN __attribute__((flatten))
#else
#define SHADEDIFF_FLATTEN
#endif

// On a function: compiled three times, for x86-64-v4 (AVX-512), v3 (AVX2)
// and the baseline, the loader picking the CPU's best (GCC's ifunc-based
// function multiversioning). The tracer's packet loop with the shading
// inlined into it, and the exact surfaces' Newton iteration, gain from the
// wider registers and three-operand VEX forms (Cornell box +6%, exact
// teapot +10%: docs/perf-raytrace.md). No FMA is formed (-ffp-contract=off,
// CMakeLists.txt), so every clone gives the same pixels.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define SHADEDIFF_CLONES \
    __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SHADEDIFF_CLONES
#endif
