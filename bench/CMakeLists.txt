# Benchmarks (Google Benchmark); run them all with bench/run or `make bench`.
add_executable(deform_bench deform_bench.cpp)
target_link_libraries(deform_bench PRIVATE finray_deform finray_fish benchmark::benchmark)
# A render's error against references of other seeds (bench/water_noise, bench/noise_vs_time).
add_executable(image_error image_error.cpp)
target_link_libraries(image_error PRIVATE finray_render)
# The school simulation's step by fish count.
add_executable(school_bench school_bench.cpp)
target_link_libraries(school_bench PRIVATE finray_swim benchmark::benchmark)
# A fish from a photograph, against decoding it.
add_executable(photo_bench photo_bench.cpp)
target_link_libraries(photo_bench PRIVATE finray_app benchmark::benchmark)
target_compile_definitions(photo_bench PRIVATE FINRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A tracked swim read and fitted, against reading its bytes.
add_executable(track_bench track_bench.cpp)
target_link_libraries(track_bench PRIVATE finray_app benchmark::benchmark)
