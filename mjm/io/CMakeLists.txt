# mjm_io: CSV reading, run output writers, data paths ("shared:"). Depends on mjm_core.
add_library(mjm_io csv.cpp writers.cpp checkpoint.cpp svg_plot.cpp data_path.cpp)
target_link_libraries(mjm_io PUBLIC mjm_core nlohmann_json::nlohmann_json)
mjm_precompile(mjm_io ${mjm_pch_eigen} <nlohmann/json.hpp>)
# "shared:" in case paths defaults to the `shared` folder beside the source tree (README "Data")
set_source_files_properties(data_path.cpp PROPERTIES COMPILE_DEFINITIONS
  "MJM_DEFAULT_SHARED_DIR=\"${PROJECT_SOURCE_DIR}/../shared\"")
