# Google Benchmark harnesses: built (with CGW_BUILD_BENCHMARKS, default ON), never run as tests.
# docs/PERFORMANCE.md lists the figures and the commands that produced them. One self-contained
# add_executable block per bench; add new ones below.
if(NOT CGW_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

# calib_bench: plane fit on 1k/10k/100k samples, full estimate, paper method, per-sample
# compensation, attitude composition and the live coverage tracker.
add_executable(calib_bench calib_bench.cpp)
target_link_libraries(calib_bench PRIVATE cgw::calib benchmark::benchmark cgw::warnings)

# compass_calibrate_bench: compass-calibrate's phases on 100k rows (CSV reader from memory and
# from a file, default estimate(), JSON); tools/bench/compass-calibrate-100k.sh times the process.
add_executable(compass_calibrate_bench compass_calibrate_bench.cpp)
target_link_libraries(compass_calibrate_bench PRIVATE cgw::compass_calibrate_core
                                              benchmark::benchmark cgw::warnings)

# latency/: the end-to-end latency and throughput harness (C programs + run.py under vcan-run);
# not Google Benchmark, see latency/README.md.
add_subdirectory(latency)
