find_package(benchmark REQUIRED)
# Each bench/*.cpp is one program, bench_<name>. They print figures; they are not tests.
# `benches` builds them all (scripts/test.sh builds it, so that no bench stops compiling).
add_custom_target(benches)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(bench_${name} PRIVATE ${PLNAV_ALL_MODULES} benchmark::benchmark yaml-cpp)
  target_compile_definitions(bench_${name} PRIVATE PLNAV_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                             PLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(benches bench_${name})
endforeach()
