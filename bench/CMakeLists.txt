find_package(benchmark REQUIRED)
file(GLOB bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src IN LISTS bench_src)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE agp benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE AGP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
                             AGP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  agp_set_warnings(${name})
  if(AGP_NATIVE)
    target_compile_options(${name} PRIVATE -march=native)
  endif()
endforeach()

# Not a Google Benchmark: replays one task of a sequence over many planner seeds.
find_package(CLI11 REQUIRED)
add_executable(task_replay ${CMAKE_CURRENT_SOURCE_DIR}/task_replay.cpp)
target_link_libraries(task_replay PRIVATE agp CLI11::CLI11)
agp_set_warnings(task_replay)
