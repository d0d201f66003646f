# mjm_core: spatial math, Model/Data, force-element interface, time functions, dynamics,
# integrators, stability guard, run loop. Depends on Eigen only.
add_library(mjm_core
  model.cpp
  time_function.cpp
  dynamics.cpp
  integrator.cpp
  stability.cpp
  simulator.cpp)
target_include_directories(mjm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mjm_core PUBLIC Eigen3::Eigen)
mjm_precompile(mjm_core ${mjm_pch_eigen})
