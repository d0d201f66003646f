# Benchmarks (Google Benchmark): built with the project, run by hand, never by ctest.
find_package(benchmark REQUIRED)
add_executable(bench_chain bench_chain.cpp)
target_link_libraries(bench_chain PRIVATE mjm_core mjm_tissues benchmark::benchmark)
set_target_properties(bench_chain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_reconstruct bench_reconstruct.cpp)
target_link_libraries(bench_reconstruct PRIVATE mjm_geometry benchmark::benchmark)
set_target_properties(bench_reconstruct PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The contact benchmark runs Simbody's ElasticFoundationForce beside mjm's contact (peer).
find_package(Simbody REQUIRED)
add_executable(bench_contact bench_contact.cpp)
target_include_directories(bench_contact SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(bench_contact PRIVATE mjm_contact mjm_geometry mjm_core benchmark::benchmark ${Simbody_LIBRARIES})
# Simbody 3.7's headers predate C++20's rewritten comparisons (ambiguous operator==): C++17 here.
set_target_properties(bench_contact PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                      CXX_STANDARD 17)
# MuJoCo (libmujoco-dev) on the same chain as bench_chain; `bench_mujoco --check` compares the
# two trajectories and is the one benchmark ctest runs (a mismatch makes the timings void).
# Debian's mujocoConfig.cmake names /usr/include/libqhull_r/, which libmujoco-dev does not pull
# in, so the imported target fails to generate: the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_executable(bench_mujoco bench_mujoco.cpp)
target_include_directories(bench_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(bench_mujoco PRIVATE mjm_core mjm_tissues ${MUJOCO_LIBRARY} benchmark::benchmark)
set_target_properties(bench_mujoco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_test(NAME bench.mujoco_same_trajectory COMMAND bench_mujoco --check)
add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE mjm_app benchmark::benchmark)
target_compile_definitions(bench_sweep PRIVATE MJM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
