# mjm_io: CSV reading, run output writers. Depends on mjm_core.
add_library(mjm_io csv.cpp writers.cpp checkpoint.cpp svg_plot.cpp)
target_link_libraries(mjm_io PUBLIC mjm_core nlohmann_json::nlohmann_json)
