# shadediff::raytrace — the reference renderer (Embree 3 + TBB).
find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)

add_library(shadediff_raytrace STATIC raytracer.cpp exact_surface.cpp exact_geometry.cpp)
add_library(shadediff::raytrace ALIAS shadediff_raytrace)
shadediff_export_folder(shadediff_raytrace raytrace)
target_link_libraries(shadediff_raytrace
    PUBLIC shadediff::core
    PRIVATE shadediff::warnings embree TBB::tbb)
# sqrt and pow need not set errno (nothing here reads it): sqrt compiles to
# the instruction alone, without a branch to the library call.
# No a * b + c fused into one FMA: the tracer's hot loop is compiled for
# several instruction sets (raytracer.cpp, SHADEDIFF_CLONES), and a fused
# multiply-add rounds once where the plain x86-64 code rounds twice, so the
# reference's pixels would depend on the CPU. With contraction off every
# clone computes the same bits (checked on every built-in scene:
# docs/perf-raytrace.md).
# No semantic interposition: the library is position-independent (the Python
# module links it), and GCC would otherwise keep every exported function
# (ExactShape::hitPiece, ...) out of line in case another definition
# replaced it at load time, so the exact surfaces' flattened, cloned
# intersection called the baseline x86-64 Newton instead of inlining it.
# GCC notes that a function taking a 256-bit vector (exact_surface.cpp's
# lanes) passes it differently with and without AVX: those functions are
# internal and inlined into the clones, so no call crosses the two.
target_compile_options(shadediff_raytrace PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-fno-math-errno -ffp-contract=off>
    $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition -Wno-psabi>)
