# libFuzzer targets (README "Fuzzing"): built by the `fuzz` preset (clang 14, DICAMP_FUZZ=ON) and
# run by scripts/fuzz. The libraries are instrumented for coverage and sanitizers here, so the
# top-level CMakeLists.txt only adds this directory.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DICAMP_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

set(DICAMP_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                           -fno-omit-frame-pointer)
foreach(lib dicamp_core dicamp_postproc dicamp_campaign dicamp_cli)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${DICAMP_FUZZ_SANITIZERS})
endforeach()
target_link_options(dicamp PRIVATE -fsanitize=address,undefined)  # should anyone build `all`

file(GLOB fuzz_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(f ${fuzz_files})
  get_filename_component(stem ${f} NAME_WE)
  add_executable(${stem} ${f})
  target_link_libraries(${stem} PRIVATE dicamp_cli)
  target_compile_options(${stem} PRIVATE -fsanitize=fuzzer ${DICAMP_FUZZ_SANITIZERS})
  target_link_options(${stem} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${stem} PRIVATE DICAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  list(APPEND DICAMP_FUZZ_TARGETS ${stem})
endforeach()
add_custom_target(fuzz_targets DEPENDS ${DICAMP_FUZZ_TARGETS})
