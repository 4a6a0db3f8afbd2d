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
# CTest's own switch says the same: -DBUILD_TESTING=OFF builds the program alone (no GTest).
if(DEFINED BUILD_TESTING AND NOT BUILD_TESTING)
  set(MELTDEM_BUILD_TESTS OFF)
endif()
# OFF: no thermal or melting code in the binary (src/thermal, src/melting); enable_heat_transfer
# is refused at its deck line. The test suite needs the thermal module.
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

# ---- the module map (docs/ARCHITECTURE.md): each folder of src/ is a target that sees
# only the folders it declares; lower modules first ----
include(cmake/MeltdemModules.cmake)
add_library(meltdem_external INTERFACE)
target_include_directories(meltdem_external SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(meltdem_external INTERFACE ${HDF5_DEFINITIONS} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
if(NOT MELTDEM_THERMAL)
  target_compile_definitions(meltdem_external INTERFACE MELTDEM_THERMAL=0)  # core/features.hpp: 1 by default
endif()
target_link_libraries(meltdem_external INTERFACE MPI::MPI_C Eigen3::Eigen)
add_library(meltdem_generated INTERFACE)  # build_info.hpp, git_commit.hpp
target_include_directories(meltdem_generated INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(meltdem_generated meltdem_git_commit)

meltdem_module(core LIBS meltdem_external)
meltdem_module(particles DEPS core)
meltdem_module(parallel DEPS core particles)
meltdem_module(neighbor DEPS core particles parallel)
meltdem_module(config DEPS core)
meltdem_module(pipeline DEPS core particles parallel neighbor)
meltdem_module(integrate DEPS core particles pipeline)
meltdem_module(walls DEPS core config)
meltdem_module(contact DEPS core config particles neighbor walls pipeline)
meltdem_module(insertion DEPS core config walls particles parallel neighbor pipeline)
meltdem_module(files DEPS core particles LIBS ${HDF5_LIBRARIES} meltdem_generated)
meltdem_module(deck DEPS core config)
set(MELTDEM_SIM_DEPS core particles parallel neighbor config pipeline integrate walls contact insertion files deck)
if(MELTDEM_THERMAL)
  meltdem_module(thermal DEPS core config particles parallel neighbor walls contact pipeline)
  meltdem_module(melting DEPS core config particles thermal pipeline)
  meltdem_module(fluid DEPS core config particles parallel thermal pipeline)
  list(APPEND MELTDEM_SIM_DEPS thermal melting fluid)
elseif(MELTDEM_BUILD_TESTS)
  message(STATUS "MELTDEM_THERMAL=OFF: the test suite needs the thermal module and is not built")
  set(MELTDEM_BUILD_TESTS OFF)
endif()
meltdem_module(sim DEPS ${MELTDEM_SIM_DEPS})
# The SIMD contact law: no FMA contraction (lanes and the scalar law agree to the bit on
# every ISA), no errno from sqrt and no trapping-math (so it vectorises), OpenMP SIMD
# pragmas only (no OpenMP runtime).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/contact/hertz_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-fopenmp-simd")

# Everything, for the program and the tests (which may look at any module).
add_library(meltdem_lib INTERFACE)
target_link_libraries(meltdem_lib INTERFACE meltdem_sim meltdem_generated)
target_include_directories(meltdem_lib INTERFACE ${CMAKE_SOURCE_DIR}/src)

add_executable(meltdem apps/meltdem.cpp)
target_link_libraries(meltdem PRIVATE meltdem_lib CLI11::CLI11)
add_dependencies(meltdem meltdem_git_commit)
# The command reference, embedded for `meltdem help` (regenerated when docs/deck.md changes).
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/generated/deck_reference.hpp
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/docs/deck.md -DOUT=${CMAKE_BINARY_DIR}/generated/deck_reference.hpp
          -DNAME=kDeckReference -P ${CMAKE_SOURCE_DIR}/scripts/embed_text.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/docs/deck.md ${CMAKE_SOURCE_DIR}/scripts/embed_text.cmake
  VERBATIM)
target_sources(meltdem PRIVATE ${CMAKE_BINARY_DIR}/generated/deck_reference.hpp)
set_target_properties(meltdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# cmake --install build/release --prefix DIR: DIR/bin/meltdem, the plotting scripts beside it
# (their log reader in DIR/share/meltdem/python), the example decks in DIR/share/meltdem/inputs.
include(GNUInstallDirs)
install(TARGETS meltdem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS scripts/plot_thermo.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME meltdem-plot-thermo)
install(PROGRAMS scripts/plot_scene.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME meltdem-plot-scene)
install(FILES scripts/thermo_csv.py DESTINATION ${CMAKE_INSTALL_DATADIR}/meltdem/python)
install(DIRECTORY inputs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/meltdem/inputs)
install(FILES scripts/completion/meltdem.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME meltdem)
# The man page, generated from the command reference when Python is there (standard library).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/meltdem.1
    COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/make_manpage.py ${CMAKE_SOURCE_DIR}/docs/deck.md
            ${PROJECT_VERSION} ${CMAKE_BINARY_DIR}/meltdem.1
    DEPENDS ${CMAKE_SOURCE_DIR}/docs/deck.md ${CMAKE_SOURCE_DIR}/scripts/make_manpage.py
    VERBATIM)
  add_custom_target(meltdem_manpage ALL DEPENDS ${CMAKE_BINARY_DIR}/meltdem.1)
  install(FILES ${CMAKE_BINARY_DIR}/meltdem.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
install(FILES README.md LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# cpack -G DEB (in the build folder): a Debian package of the same install, to /usr. Its
# library dependencies come from dpkg-shlibdeps (package dpkg-dev) when present.
set(CPACK_PACKAGE_NAME meltdem)
set(CPACK_PACKAGE_VENDOR "the meltdem developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "MPI-parallel soft-sphere DEM with heat transfer and particle melting")
set(CPACK_PACKAGE_CONTACT "the meltdem developers")
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
find_program(MELTDEM_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(MELTDEM_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "openmpi-bin")
else()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "openmpi-bin, libopenmpi3, libhdf5-openmpi-103-1")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-numpy, python3-matplotlib, python3-h5py")
include(CPack)

if(MELTDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
