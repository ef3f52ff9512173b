# Shared build settings and helpers for lipmwalk targets.

# Warnings for the project's own targets (not for third-party code).
function(lipmwalk_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-psabi)
endfunction()

# lipmwalk_add_test(NAME name SOURCES a.cc ... [LIBS lib ...] [LABELS label ...] [TIMEOUT s])
# One GoogleTest executable, registered with CTest. Default label: "unit". Tests labelled "eval"
# are long simulator runs that `make test` skips (run them with `make eval`).
function(lipmwalk_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  lipmwalk_warnings(${T_NAME})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "LIPMWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR};LIPMWALK_BINARY_DIR=${CMAKE_BINARY_DIR}")
endfunction()

# lipmwalk_add_bench(NAME name SOURCES a.cc ... [LIBS lib ...])
function(lipmwalk_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  lipmwalk_warnings(${B_NAME})
  set_target_properties(${B_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()
