# Executor tests. The job and result files' round trip and the options (unit); the executors on
# short simulator runs: local threads, job files, GNU parallel over `-S :`, and a real one-node
# Slurm that the test starts when it can (label sim).
lipmwalk_add_test(NAME job_file_test SOURCES job_file_test.cc LIBS lipmwalk_exec)
lipmwalk_add_test(NAME exec_options_test SOURCES exec_options_test.cc LIBS lipmwalk_exec)
lipmwalk_add_test(NAME progress_test SOURCES progress_test.cc LIBS lipmwalk_exec LABELS unit)
# CLI11 is header only (Debian libcli11-dev); the test is built where it is installed
if(EXISTS /usr/include/CLI/CLI.hpp)
  lipmwalk_add_test(NAME exec_cli11_test SOURCES exec_cli11_test.cc LIBS lipmwalk_exec)
endif()
foreach(_t executor_test slurm_test)
  lipmwalk_add_test(NAME ${_t} SOURCES ${_t}.cc LIBS lipmwalk_exec lipmwalk_tune LABELS sim)
  target_compile_definitions(${_t} PRIVATE LIPMWALK_JOB_WORKER="$<TARGET_FILE:lipmwalk-job>")
  add_dependencies(${_t} lipmwalk-job)
endforeach()
lipmwalk_add_test(NAME tune_exec_test SOURCES tune_exec_test.cc LIBS lipmwalk_exec lipmwalk_tune
  LABELS sim)
target_compile_definitions(tune_exec_test PRIVATE LIPMWALK_JOB_WORKER="$<TARGET_FILE:lipmwalk-job>")
add_dependencies(tune_exec_test lipmwalk-job)
# the throughput measurement of doc/cluster.md: a program, not a test (not registered in CTest)
add_executable(exec_throughput exec_throughput.cc)
target_link_libraries(exec_throughput PRIVATE lipmwalk_exec lipmwalk_tune GTest::gtest)
target_include_directories(exec_throughput PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(exec_throughput PRIVATE LIPMWALK_JOB_WORKER="$<TARGET_FILE:lipmwalk-job>")
add_dependencies(exec_throughput lipmwalk-job)
set_target_properties(exec_throughput PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
lipmwalk_warnings(exec_throughput)
