# lipmwalk_exec: job files and executors (local threads, GNU parallel, Slurm) for the evaluation's
# runs (src/exec/executor.h), and the worker program lipmwalk-job that runs one job file.
add_library(lipmwalk_exec STATIC executor.cc exec_options.cc job_file.cc progress.cc)
target_include_directories(lipmwalk_exec PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(lipmwalk_exec PUBLIC lipmwalk_eval PRIVATE yaml-cpp)
lipmwalk_warnings(lipmwalk_exec)

add_executable(lipmwalk-job lipmwalk_job_main.cc)
target_link_libraries(lipmwalk-job PRIVATE lipmwalk_exec)
lipmwalk_warnings(lipmwalk-job)
