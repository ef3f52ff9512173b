# lipmwalk (exported as lipmwalk::lipmwalk): the walking engine. Depends on Eigen only: no MuJoCo,
# yaml-cpp, msgpack or I/O here. Its public interface is include/lipmwalk/ (installed as
# <prefix>/include/lipmwalk/); src/ is a private include path (lipmwalk_warnings) and never part
# of what a user sees.
add_library(lipmwalk STATIC joints.cc params.cc)
add_library(lipmwalk::lipmwalk ALIAS lipmwalk)
target_include_directories(lipmwalk
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# PUBLIC for the project's own code (the internal headers use Eigen; the public ones do not); a
# user gets Eigen's headers with it, and lipmwalkConfig.cmake finds Eigen3 (header-only).
target_link_libraries(lipmwalk PUBLIC Eigen3::Eigen)
target_compile_features(lipmwalk PUBLIC cxx_std_17)
set_target_properties(lipmwalk PROPERTIES POSITION_INDEPENDENT_CODE ON)
lipmwalk_warnings(lipmwalk)

# Each stage adds its sources with target_sources(lipmwalk PRIVATE ...).
add_subdirectory(pendulum)
add_subdirectory(body)
add_subdirectory(planner)
add_subdirectory(observer)
add_subdirectory(engine)
add_subdirectory(odometry)
