# The latency/throughput harness (README.md here; figures in docs/PERFORMANCE.md "Latency and
# throughput"): three small C programs, run by run.py inside tools/vcan-run. Built with the tree,
# never registered as tests (their figures are timings, not pass/fail).
#
# Plain C, so that the floor (null_forwarder) and the instruments carry no C++ runtime or
# library of the project: only what the kernel needs. enable_language here rather than in the
# top-level project(): no other target uses C.
enable_language(C)

foreach(prog feeder capture null_forwarder)
  add_executable(latency_${prog} ${prog}.c)
  set_target_properties(latency_${prog} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS ON)
  # -O2 whatever the build type: the floor must not be a debug build next to a Release gateway.
  target_compile_options(latency_${prog} PRIVATE -O2 -Wall -Wextra -Wpedantic -Wshadow
                         -Wconversion -Wsign-conversion -Wcast-align -Wformat=2
                         $<$<BOOL:${CGW_WERROR}>:-Werror>)
endforeach()
target_link_libraries(latency_null_forwarder PRIVATE m)
