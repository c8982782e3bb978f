# Benchmarks (Google Benchmark); run them all with bench/run or `make bench`.
add_executable(deform_bench deform_bench.cpp)
target_link_libraries(deform_bench PRIVATE finray_deform finray_fish benchmark::benchmark)
