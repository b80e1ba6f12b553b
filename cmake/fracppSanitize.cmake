# Sanitizer and libFuzzer builds (`make sanitize`, `make fuzz`), in their own build tree.
#
# FRACPP_SANITIZE is a -fsanitize= list (e.g. "address,undefined") applied to every target of
# the tree; findings are fatal (-fno-sanitize-recover=all), so a UBSan report fails its test.
# FRACPP_BUILD_FUZZ adds the libFuzzer targets of tests/fuzz and compiles the whole tree with
# libFuzzer's coverage instrumentation (clang only), so the sanitizer tests and the fuzz targets
# share one compile of the library.
set(FRACPP_SANITIZE "" CACHE STRING "Sanitizers for every target, a -fsanitize= list such as address,undefined")
option(FRACPP_BUILD_FUZZ "Build the libFuzzer targets under tests/fuzz (clang)" OFF)

if(FRACPP_SANITIZE)
  add_compile_options(-fsanitize=${FRACPP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FRACPP_SANITIZE})
endif()

if(FRACPP_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FRACPP_BUILD_FUZZ needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
