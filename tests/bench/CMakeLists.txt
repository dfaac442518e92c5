find_package(benchmark REQUIRED)
add_executable(gaitcast-bench bench_step.cpp)
target_link_libraries(gaitcast-bench PRIVATE gaitcast_core gaitcast_validation benchmark::benchmark)

if(GAITCAST_BUILD_DDS)
  # Latency and capacity of the three services (docs/services.md; driven by service_bench.py).
  add_executable(gaitcast-service-probe service_probe.cpp)
  target_link_libraries(gaitcast-service-probe PRIVATE gaitcast_svc gaitcast_validation CLI11::CLI11)
endif()
