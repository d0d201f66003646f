# mjm_tissues: force elements (spring-dashpots, bushings, …). Depends on mjm_core.
add_library(mjm_tissues
  spring_dashpot.cpp
  linear_bushing.cpp)
target_link_libraries(mjm_tissues PUBLIC mjm_core)
