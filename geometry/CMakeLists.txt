# mjm_geometry: bone surfaces — mesh and point-cloud I/O (assimp, CGAL), reconstruction and
# remeshing (CGAL), topology checks, mass properties, seed 001 scaling. CGAL and assimp types
# stay inside this folder's .cpp files. Depends on mjm/core's TriMesh type only.
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)  # jet fitting and Poisson need Eigen (defines CGAL::Eigen3_support)
find_package(assimp REQUIRED)
add_library(mjm_geometry mass_properties.cpp mesh_io.cpp surface.cpp synthetic.cpp)
target_include_directories(mjm_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mjm_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL CGAL::Eigen3_support assimp::assimp)
# CGAL is heavy to compile: optimise its translation unit even in debug builds, and without
# debug information (CGAL's templates' DWARF costs a quarter of the file's compile time: 181 s
# of CPU with -g, 135 s without, at -O2). Splitting the file over five translation units was
# measured too: 294 s of CPU in all (the CGAL headers parsed five times), the largest part
# (Poisson) 100 s — no gain on two cores.
set(cgal_unit_options -O2 -g0 -Wno-unused-parameter)
# Under the sanitizers the CGAL unit is built without UBSan: its code is CGAL's templates (third
# party) behind a thin layer of ours, and UBSan's checks there doubled its compile time. ASan
# stays on: Eigen allocates differently when __SANITIZE_ADDRESS__ is defined, so a unit without
# it frees what an instrumented unit allocated the wrong way (a bad-free that the suite caught
# when this unit was built with no sanitizer at all).
if(MJM_SANITIZE)  # (the fuzz build keeps its coverage instrumentation there)
  list(APPEND cgal_unit_options -fno-sanitize=undefined)
endif()
set_source_files_properties(surface.cpp PROPERTIES COMPILE_OPTIONS "${cgal_unit_options}")
