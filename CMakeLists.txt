cmake_minimum_required(VERSION 3.25)
project(meltdem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MELTDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MELTDEM_BUILD_TESTS "Build the test suite" ON)
# OFF: no thermal or melting code in the binary (src/thermal, src/melting, sim/heat_transfer);
# enable_heat_transfer is refused at its deck line. The test suite needs the thermal module.
option(MELTDEM_THERMAL "Build the thermal module (heat transfer and melting)" ON)

# ---- dependencies: all from Debian packages, nothing downloaded ----
find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR
    "meltdem needs the parallel (MPI) build of HDF5, but the HDF5 found "
    "(${HDF5_INCLUDE_DIRS}) is serial. On Debian: apt-get install libhdf5-openmpi-dev, "
    "then reconfigure (or run scripts/setup.sh).")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

add_custom_target(meltdem_git_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/git_commit.hpp -P ${CMAKE_SOURCE_DIR}/scripts/write_git_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/git_commit.hpp
  VERBATIM)
configure_file(src/core/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/build_info.hpp @ONLY)

add_compile_options(-Wall -Wextra -Wshadow)
# GCC 12 reports -Wrestrict inside libstdc++ for `"literal" + std::string` (GCC bug 105329,
# a false positive fixed in GCC 13); it says nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(MELTDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB_RECURSE MELTDEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
if(NOT MELTDEM_THERMAL)
  list(FILTER MELTDEM_SOURCES EXCLUDE REGEX "/src/(thermal|melting)/|/src/sim/heat_transfer\\.cpp$")
  if(MELTDEM_BUILD_TESTS)
    message(STATUS "MELTDEM_THERMAL=OFF: the test suite needs the thermal module and is not built")
    set(MELTDEM_BUILD_TESTS OFF)
  endif()
endif()
add_library(meltdem_lib STATIC ${MELTDEM_SOURCES})
add_dependencies(meltdem_lib meltdem_git_commit)
# The SIMD contact law: no FMA contraction (lanes and the scalar law agree to the bit on
# every ISA), no errno from sqrt and no trapping-math (so it vectorises), OpenMP SIMD
# pragmas only (no OpenMP runtime).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/contact/hertz_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
target_include_directories(meltdem_lib PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_include_directories(meltdem_lib SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(meltdem_lib PUBLIC ${HDF5_DEFINITIONS})
target_compile_definitions(meltdem_lib PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
if(NOT MELTDEM_THERMAL)
  target_compile_definitions(meltdem_lib PUBLIC MELTDEM_THERMAL=0)  # core/features.hpp: 1 by default
endif()
target_link_libraries(meltdem_lib PUBLIC MPI::MPI_C Eigen3::Eigen ${HDF5_LIBRARIES})

add_executable(meltdem apps/meltdem.cpp)
target_link_libraries(meltdem PRIVATE meltdem_lib CLI11::CLI11)
add_dependencies(meltdem meltdem_git_commit)
set_target_properties(meltdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(MELTDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
