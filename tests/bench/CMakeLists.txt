find_package(benchmark REQUIRED)
add_executable(gaitcast-bench bench_step.cpp)
target_link_libraries(gaitcast-bench PRIVATE gaitcast_core benchmark::benchmark)
