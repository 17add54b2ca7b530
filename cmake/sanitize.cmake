# Sanitizer and fuzzing builds (README "Sanitizers and fuzzing").
#
# SHADEDIFF_SANITIZE: every target (the glad loader included) is built and
# linked with AddressSanitizer + UndefinedBehaviorSanitizer. A UBSan finding
# aborts (-fno-sanitize-recover), so it fails its test like an ASan one.
# float-cast-overflow is UB in C++ but not part of GCC's -fsanitize=undefined:
# it is asked for by name (a float too large for its integer is what the
# extremes of issue 7 produce). scripts/test --sanitize builds into build-asan.
#
# SHADEDIFF_FUZZ (clang only): the same sanitizers plus libFuzzer's coverage
# instrumentation, and the fuzz/ targets. scripts/fuzz builds into build-fuzz.
option(SHADEDIFF_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SHADEDIFF_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(SHADEDIFF_SANITIZE OR SHADEDIFF_FUZZ)
    set(_shadediff_sanitizers -fsanitize=address,undefined,float-cast-overflow)
    add_compile_options(${_shadediff_sanitizers} -fno-sanitize-recover=all
                        -fno-omit-frame-pointer)
    add_link_options(${_shadediff_sanitizers})
    # GCC's flow analysis under the sanitizers' instrumentation reports
    # -Wmaybe-uninitialized inside libstdc++'s <regex> and <functional>
    # (the GCC manual warns that sanitizers cause false positive warnings).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        add_compile_options(-Wno-maybe-uninitialized)
    endif()
endif()

if(SHADEDIFF_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "SHADEDIFF_FUZZ needs clang (libFuzzer): CXX=clang++-14 CC=clang-14")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The runtime options of every sanitized test (tests/CMakeLists.txt sets them
# as the tests' ENVIRONMENT; the shadediff processes the tests start inherit
# them). Leaks inside Mesa and LLVM are suppressed by
# tests/sanitizer/lsan.supp, nothing else. intercept_tls_get_addr=0: GCC
# 12's sanitizer runtime takes a dynamic TLS block whose address happens to
# sit at a page offset equal to glibc 2.19's TLS header size for one with
# that header, reads a bogus range from it, and LeakSanitizer's tracer dies
# at exit ("Tracer caught signal 11", google/sanitizers#1322); `validate
# --bindings` hit it. Without the interceptor, dynamic TLS is not scanned.
set(SHADEDIFF_SANITIZER_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:intercept_tls_get_addr=0"
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizer/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
