find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module folder (tests/<module>/*_test.cpp), so a module's tests build
# and run on their own: agp_test_core, agp_test_model, ...
set(AGP_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Third-party data (../shared/data)")
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB module_tests CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    if(module_tests)
      set(t agp_test_${module})
      add_executable(${t} ${module_tests})
      target_link_libraries(${t} PRIVATE agp GTest::gtest GTest::gtest_main GTest::gmock
                            nlohmann_json::nlohmann_json ${urdfdom_LIBRARIES} yaml-cpp SQLite::SQLite3)
      target_include_directories(${t} SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
      target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      if(TARGET agp_fcl)
        target_link_libraries(${t} PRIVATE agp_fcl)
        target_compile_definitions(${t} PRIVATE AGP_HAVE_FCL=1)
      endif()
      if(TARGET agp_ompl)
        target_link_libraries(${t} PRIVATE agp_ompl)
        target_compile_definitions(${t} PRIVATE AGP_HAVE_OMPL=1)
      endif()
      target_compile_definitions(${t} PRIVATE
        AGP_TEST_DATA_DIR="${AGP_TEST_DATA_DIR}"
        AGP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        AGP_BINARY_DIR="${PROJECT_BINARY_DIR}")
      agp_set_warnings(${t})
      if(AGP_SANITIZE AND module STREQUAL "ompl")
        # libompl has no frame pointers: LeakSanitizer needs the slow unwinder to see the OMPL
        # frame that tests/lsan.supp names (a leak inside OMPL 1.5.2's SPARSdb).
        gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT
          "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0")
      else()
        gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
      endif()
    endif()
  endif()
endforeach()

# The CLI tests (tests/cli) run the tool itself.
if(TARGET agp_test_cli)
  add_dependencies(agp_test_cli agp_cli)
endif()

# The installed package is usable from another project (find_package(agp)).
if(NOT AGP_SANITIZE)
  add_test(NAME install.find_package
           COMMAND ${CMAKE_COMMAND} -DAGP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DAGP_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
  set_tests_properties(install.find_package PROPERTIES TIMEOUT 900)
endif()
