# Manual pages generated from a program's own --help (help2man), so that the page cannot drift
# from the options the program really takes. One line per installed program:
#
#   cgw_add_man_page(<target> SECTION <1|8> DESCRIPTION "<the NAME line: what it is>")
#
# The page is built (target man-<target>, part of `all`) as <build>/man/<target>.<section>.gz and
# installed to share/man/man<section>/. help2man runs the built program; in a cross build it runs
# it through CMAKE_CROSSCOMPILING_EMULATOR (qemu-user). The page's date comes from
# SOURCE_DATE_EPOCH (the last commit's date when the source is a git checkout) so that two builds
# of the same source give the same page.
option(CGW_MAN_PAGES "Generate and install the manual pages (needs help2man)" ON)
if(CGW_MAN_PAGES)
  find_program(CGW_HELP2MAN help2man)
  find_program(CGW_GZIP gzip)
  if(NOT CGW_HELP2MAN OR NOT CGW_GZIP)
    message(FATAL_ERROR "CGW_MAN_PAGES needs help2man and gzip (tools/install-deps installs them); "
                        "or configure with -DCGW_MAN_PAGES=OFF")
  endif()
  if(NOT DEFINED CGW_SOURCE_DATE_EPOCH)
    execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} log -1 --format=%ct
                    OUTPUT_VARIABLE _cgw_epoch OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE _cgw_epoch_rc ERROR_QUIET)
    if(NOT _cgw_epoch_rc EQUAL 0 OR _cgw_epoch STREQUAL "")
      string(TIMESTAMP _cgw_epoch "%s" UTC)
    endif()
    set(CGW_SOURCE_DATE_EPOCH ${_cgw_epoch} CACHE STRING "Date of the manual pages (seconds)")
  endif()
endif()

function(cgw_add_man_page target)
  cmake_parse_arguments(A "" "SECTION;DESCRIPTION" "" ${ARGN})
  if(A_UNPARSED_ARGUMENTS OR NOT A_SECTION OR NOT A_DESCRIPTION)
    message(FATAL_ERROR "cgw_add_man_page(${target} SECTION n DESCRIPTION text)")
  endif()
  # Every installed program has a page, so this is also the list of programs (vcan-tests).
  set_property(GLOBAL APPEND PROPERTY CGW_PROGRAMS ${target})
  if(NOT CGW_MAN_PAGES)
    return()
  endif()
  set(dir ${PROJECT_BINARY_DIR}/man)
  set(page ${dir}/${target}.${A_SECTION})
  # help2man runs "<program> --help"; the wrapper gives it the emulator in a cross build and a
  # program name without the build path (help2man prints the name it was given).
  set(wrapper ${dir}/bin/${target})
  string(JOIN " " emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
  file(GENERATE OUTPUT ${wrapper}
       CONTENT "#!/bin/sh\nexec ${emulator} \"$<TARGET_FILE:${target}>\" \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
  add_custom_command(
    OUTPUT ${page}.gz
    COMMAND ${CMAKE_COMMAND} -E env SOURCE_DATE_EPOCH=${CGW_SOURCE_DATE_EPOCH}
            ${CGW_HELP2MAN} --no-info --no-discard-stderr --section=${A_SECTION}
            --name=${A_DESCRIPTION} --version-string=${PROJECT_VERSION}
            --source=compass-gateway --output=${page} ${wrapper}
    # -n: no name or time stamp inside the archive (reproducible; lintian checks it)
    COMMAND ${CGW_GZIP} -9nf ${page}
    DEPENDS ${target}
    COMMENT "Manual page ${target}(${A_SECTION}) from ${target} --help"
    VERBATIM)
  add_custom_target(man-${target} ALL DEPENDS ${page}.gz)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${A_SECTION})
endfunction()
