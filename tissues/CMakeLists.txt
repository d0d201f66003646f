# mjm_tissues: force elements (spring-dashpots, bushings, ligaments, joint limits and friction, muscles,
# penalty joints, paths with wrapping) and their force laws. Depends on mjm_core. Every .cpp of the
# folder is part of it, so that a new element is its two files here and its row in
# mjm/case/tissue_types.cpp (docs/contributing.md, "Adding a tissue type").
file(GLOB mjm_tissues_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mjm_tissues ${mjm_tissues_sources})
target_link_libraries(mjm_tissues PUBLIC mjm_core)
mjm_precompile(mjm_tissues ${mjm_pch_eigen})
