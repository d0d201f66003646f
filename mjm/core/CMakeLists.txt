# mjm_core: spatial math, Model/Data, force-element interface, time functions, dynamics,
# integrators, stability guard, run loop, the worker pool. Depends on Eigen (and threads) only.
add_library(mjm_core
  model.cpp
  time_function.cpp
  dynamics.cpp
  integrator.cpp
  stability.cpp
  simulator.cpp
  worker_pool.cpp)
target_include_directories(mjm_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(mjm_core PUBLIC Eigen3::Eigen Threads::Threads)
mjm_precompile(mjm_core ${mjm_pch_eigen})
