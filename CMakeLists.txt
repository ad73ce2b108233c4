cmake_minimum_required(VERSION 3.22)
project(agp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Attractor Guided Planning: motion planning that learns from experience and demonstration")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(AGP_BUILD_TESTS "Build the test suite" ON)
option(AGP_BUILD_BENCH "Build the Google Benchmark kernels" ON)
option(AGP_BUILD_APPS "Build the agp command-line tool" ON)
option(AGP_WITH_OMPL "Build the OMPL adapter and peer planners" ON)
option(AGP_WITH_FCL "Build the FCL collision oracle (agp check --compare-fcl, tests)" ON)
option(AGP_NATIVE "Compile for this machine's instruction set (-march=native); never the default" OFF)
option(AGP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(cmake/agp_warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Sanitizers apply to everything we build so that the whole test run is instrumented.
if(AGP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------- library
# One library; folders are the modules (core -> model -> collision -> planning -> experience,
# mocap -> model, io for file formats). Sources are globbed per module so that adding a file
# needs no edit here.
set(agp_modules core model collision planning experience mocap io)
set(agp_sources)
foreach(m IN LISTS agp_modules)
  file(GLOB_RECURSE m_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${m}/*.cpp)
  list(APPEND agp_sources ${m_src})
endforeach()

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/agp/core/version.hpp @ONLY)

add_library(agp SHARED ${agp_sources})
add_library(agp::agp ALIAS agp)
target_include_directories(agp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(agp
  PUBLIC Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} yaml-cpp SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_include_directories(agp SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_features(agp PUBLIC cxx_std_20)
set_target_properties(agp PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME agp
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
agp_set_warnings(agp)
# The nearest-neighbour block scan must perform the scalar metric's IEEE operations exactly
# (no FMA contraction under its AVX-512 target): same tree, same path on every CPU.
set_source_files_properties(src/planning/nearest_scan.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The task index's leaf scan: the same IEEE operations on the baseline and AVX2 builds, and
# square roots that vectorise (no errno to set: their arguments are sums of squares).
set_source_files_properties(src/experience/task_leaf_scan.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;-fno-math-errno")
if(AGP_NATIVE)
  target_compile_options(agp PRIVATE -march=native)
endif()

# ---------------------------------------------------------------------------- install
install(TARGETS agp EXPORT agpTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/agp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/agp/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/agp/core)
install(EXPORT agpTargets NAMESPACE agp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/agp)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/agpConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/agpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/agp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/agpConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/agpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/agpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/agp)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/agp/data)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/agp/scenarios)

# ---------------------------------------------------------------------------- optional peers
if(AGP_WITH_FCL)
  find_package(fcl 0.7 REQUIRED)
endif()
if(AGP_WITH_OMPL)
  find_package(ompl REQUIRED)
endif()

# Oracles and adapters to third-party libraries live outside the core library so that
# agp::agp itself does not depend on FCL or OMPL.
if(AGP_WITH_FCL)
  file(GLOB agp_fcl_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapters/fcl/*.cpp)
  if(agp_fcl_src)
    add_library(agp_fcl STATIC ${agp_fcl_src})
    target_include_directories(agp_fcl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/adapters)
    target_link_libraries(agp_fcl PUBLIC agp fcl)
    agp_set_warnings(agp_fcl)
  endif()
endif()
if(AGP_WITH_OMPL)
  file(GLOB agp_ompl_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapters/ompl/*.cpp)
  if(agp_ompl_src)
    add_library(agp_ompl STATIC ${agp_ompl_src})
    target_include_directories(agp_ompl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/adapters)
    target_include_directories(agp_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
    target_link_libraries(agp_ompl PUBLIC agp ${OMPL_LIBRARIES})
    agp_set_warnings(agp_ompl)
  endif()
endif()

if(AGP_BUILD_APPS)
  add_subdirectory(apps/agp)
endif()
if(AGP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AGP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
