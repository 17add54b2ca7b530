# shadediff::raytrace — the reference renderer (Embree 3 + TBB).
find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)

add_library(shadediff_raytrace STATIC raytracer.cpp exact_surface.cpp exact_geometry.cpp)
add_library(shadediff::raytrace ALIAS shadediff_raytrace)
shadediff_export_folder(shadediff_raytrace raytrace)
target_link_libraries(shadediff_raytrace
    PUBLIC shadediff::core
    PRIVATE shadediff::warnings embree TBB::tbb)
