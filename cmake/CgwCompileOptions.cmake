# Compile options for the project's own targets. Third-party headers come in through imported
# targets, whose include directories CMake marks SYSTEM, so -Werror never fires on them.

# Warnings are errors in development and CI (tools/test-all and .ci/run turn CGW_WERROR on); off by
# default so that someone who just builds a release with another compiler version is not stopped
# by a new warning of that compiler.
option(CGW_WERROR "Treat warnings in the project's own code as errors (development, CI)" OFF)
add_library(cgw_warnings INTERFACE)
add_library(cgw::warnings ALIAS cgw_warnings)
target_compile_options(cgw_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Wdouble-promotion -Wformat=2 $<$<BOOL:${CGW_WERROR}>:-Werror>)

# g++ 12 at -O3 (Release) reports -Wrestrict inside libstdc++'s char_traits.h (a memcpy
# "accessing 9223372036854775810 or more bytes") for ordinary std::string concatenation
# (operator+ of a literal and a string): GCC bug 105329 (also filed as 105651), fixed in GCC 13.
# It fires wherever the -O3 inliner meets that code, not in a fixed set of files: a per-file list
# (dbc_writer.cpp, device_path_watch.cpp, j1939_profile.cpp) still missed atomic_file.cpp and
# compass-sim's sentence_format.cpp, and would break Release again with the next concatenation.
# Checked on each of those files: -O2 (RelWithDebInfo) and -Os (MinSizeRel) are clean, -O3
# fires. So -Wrestrict is off exactly for g++ 12 in Release; every other warning stays an error
# there, and -Wrestrict stays on in every other build type and with every other compiler.
target_compile_options(cgw_warnings INTERFACE
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_GREATER_EQUAL:$<CXX_COMPILER_VERSION>,12>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>,$<CONFIG:Release>>:-Wno-restrict>)

# Hardening as Debian's dpkg-buildflags gives it (hardening=+all on amd64/arm64): stack protector,
# _FORTIFY_SOURCE=2 (needs optimization, so not in Debug), full RELRO with immediate binding
# (-z now; PIE and -z relro are already Debian's g++/ld defaults). tools/package turns it on, so
# the shipped binaries carry it; off by default so that development and CI trees keep their
# compiler cache (the flags change every object). Not with sanitizers (FORTIFY's checked
# functions hide accesses from ASan).
option(CGW_HARDENING "Build with Debian's hardening flags (stack protector, FORTIFY, -z now)" OFF)
if(CGW_HARDENING)
  if(CGW_SANITIZE AND NOT CGW_SANITIZE STREQUAL "OFF")
    message(FATAL_ERROR "CGW_HARDENING and CGW_SANITIZE exclude each other")
  endif()
  add_compile_options(-fstack-protector-strong -Wformat -Werror=format-security
                      $<$<NOT:$<CONFIG:Debug>>:-D_FORTIFY_SOURCE=2>)
  add_link_options(-Wl,-z,relro -Wl,-z,now)
endif()

# Sanitizers apply to everything built in the tree (libraries, tools and tests alike), since a
# sanitized test linking an unsanitized library would miss the library's bugs.
string(TOLOWER "${CGW_SANITIZE}" _cgw_san)
if(_cgw_san STREQUAL "on" OR _cgw_san STREQUAL "address")
  set(CGW_SANITIZERS "address,undefined")
elseif(_cgw_san STREQUAL "undefined")
  set(CGW_SANITIZERS "undefined")
elseif(_cgw_san STREQUAL "off" OR _cgw_san STREQUAL "")
  set(CGW_SANITIZERS "")
else()
  message(FATAL_ERROR "CGW_SANITIZE must be OFF, ON or undefined (got '${CGW_SANITIZE}')")
endif()
if(CGW_SANITIZERS)
  message(STATUS "Sanitizers: ${CGW_SANITIZERS}")
  add_compile_options(-fsanitize=${CGW_SANITIZERS} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  # A sanitizer tree is for finding bugs, not for speed: -O1 is what the sanitizers' authors
  # recommend (good reports, no inlining that hides frames) and line tables (-g1) are all a report
  # needs. Against RelWithDebInfo's -O2 -g it halves the compile time of an Eigen-heavy unit
  # (eight calib test files with UBSan: 46 CPU-s at -O2 -g, 22 at -O1 -g1). Added after the build
  # type's flags, so it wins; an explicit Debug tree keeps its -O0 -g.
  add_compile_options($<$<NOT:$<CONFIG:Debug>>:-O1> $<$<NOT:$<CONFIG:Debug>>:-g1>)
  add_link_options(-fsanitize=${CGW_SANITIZERS})
endif()
