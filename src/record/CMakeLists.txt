# lipmwalk_record: the cycle record (doc/record.md), written by lipmwalk-lola and lipmwalk-sim and
# read by lipmwalk-sysid. Depends on the engine's joint table only (no simulator, no LoLA).
add_library(lipmwalk_record STATIC excitation.cc record.cc)
target_include_directories(lipmwalk_record PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(lipmwalk_record PUBLIC lipmwalk)
lipmwalk_warnings(lipmwalk_record)
