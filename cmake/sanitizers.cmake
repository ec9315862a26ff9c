# Sanitizer and fuzzing builds of this project's own targets (the targets defined
# after this file is included). System libraries (yaml-cpp, Fast DDS, gtest, the
# standard library) are prebuilt Debian packages and stay uninstrumented.
#   -DFCS_SANITIZE=address,undefined   ASan + UBSan; any UB aborts (-fno-sanitize-recover)
#   -DFCS_SANITIZE=thread              TSan
#       Uninstrumented libraries are seen by TSan only through the pthread calls it
#       intercepts: their atomics-based hand-offs are invisible, so a process that runs
#       Fast DDS threads (any DDS participant) gets reports that are not races in our
#       code. The TSan stage therefore runs no participant (tests/runtime) and needs no
#       suppressions; a TSan run of the nodes would need e.g. "called_from_lib:libfastrtps.so"
#       and "race:eprosima::" in a TSAN_OPTIONS=suppressions= file, each to be justified.
#   -DFCS_FUZZ=ON                      libFuzzer targets (tests/fuzz/, clang only): every
#                                      target gets coverage (-fsanitize=fuzzer-no-link),
#                                      the fuzz executables link -fsanitize=fuzzer.
set(FCS_SANITIZE "" CACHE STRING "Sanitizers for this project's targets: address,undefined or thread (empty: none)")
option(FCS_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

if(FCS_SANITIZE)
  string(REPLACE "," ";" _fcs_sanitizers "${FCS_SANITIZE}")
  foreach(s IN LISTS _fcs_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR "FCS_SANITIZE: unsupported sanitizer '${s}' (address, undefined, leak, thread)")
    endif()
  endforeach()
  if("thread" IN_LIST _fcs_sanitizers AND ("address" IN_LIST _fcs_sanitizers OR "leak" IN_LIST _fcs_sanitizers))
    message(FATAL_ERROR "FCS_SANITIZE: thread cannot be combined with address or leak")
  endif()
  add_compile_options(-fsanitize=${FCS_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FCS_SANITIZE})
  if("undefined" IN_LIST _fcs_sanitizers)
    # Undefined behaviour fails the test instead of printing a line and going on.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  message(STATUS "fcs: sanitizers ${FCS_SANITIZE} on this project's targets")
endif()

if(FCS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FCS_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
