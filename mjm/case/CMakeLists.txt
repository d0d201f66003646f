# mjm_case: units, YAML case parser, compiler to Model. Depends on core, tissues, io, analysis
# (a case's initial equilibrium), geometry, contact, forearm, yaml-cpp.
add_library(mjm_case units.cpp yaml_reader.cpp parser.cpp tissue_types.cpp spec_value.cpp compiler.cpp surface_cache.cpp reconstruction_store.cpp)
target_link_libraries(mjm_case PUBLIC mjm_core mjm_tissues mjm_io mjm_analysis mjm_geometry mjm_contact mjm_forearm yaml-cpp ${CMAKE_DL_LIBS})
