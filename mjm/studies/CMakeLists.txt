# mjm_studies: studies over many variants of one case — case variants run in process with shared
# bone meshes and contact surfaces (case_variants, case/surface_cache), sweeps. Depends on
# mjm_case and below; the commands (mjm/app) read the studies' files and write their reports.
add_library(mjm_studies case_variants.cpp sweep.cpp sweep_file.cpp diagnose.cpp cyclic.cpp calibrate.cpp
            model_expression.cpp)
target_link_libraries(mjm_studies PUBLIC mjm_case mjm_analysis mjm_io mjm_forearm mjm_core yaml-cpp)
mjm_precompile(mjm_studies ${mjm_pch_eigen} <yaml-cpp/yaml.h>)
