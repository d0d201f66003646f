# Benchmarks (Google Benchmark): built with the project, run by hand, never by ctest.
find_package(benchmark REQUIRED)
add_executable(bench_chain bench_chain.cpp)
target_link_libraries(bench_chain PRIVATE mjm_core mjm_tissues benchmark::benchmark)
set_target_properties(bench_chain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_reconstruct bench_reconstruct.cpp)
target_link_libraries(bench_reconstruct PRIVATE mjm_geometry benchmark::benchmark)
set_target_properties(bench_reconstruct PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
