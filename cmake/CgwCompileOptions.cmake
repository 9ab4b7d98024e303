# Compile options for the project's own targets. Third-party headers come in through imported
# targets, whose include directories CMake marks SYSTEM, so -Werror never fires on them.

add_library(cgw_warnings INTERFACE)
add_library(cgw::warnings ALIAS cgw_warnings)
target_compile_options(cgw_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Wdouble-promotion -Wformat=2 -Werror)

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
  add_link_options(-fsanitize=${CGW_SANITIZERS})
endif()
