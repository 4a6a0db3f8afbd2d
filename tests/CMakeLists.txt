# Tests: GoogleTest executables registered with CTest.
#   tests/unit/test_*.cpp    one executable per file, each one CTest test (its cases in one process)
#   tests/verify/test_*.cpp  physics against analytic answers, one executable per file
#   tests/stability/test_*.cpp  the stability suite: stiff and extreme cases, one executable per file
#   tests/stability/fuzz_deck.sh  the deck parser under libFuzzer for 30 s (needs clang)
#   tests/mpi/test_*.cpp     run under mpirun at 1, 2 and 4 ranks
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(meltdem_test_main STATIC test_main.cpp)
target_link_libraries(meltdem_test_main PUBLIC meltdem_lib GTest::gtest)
target_include_directories(meltdem_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(MELTDEM_TEST_ENV
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# Where tests find the program and the example decks.
target_compile_definitions(meltdem_test_main PUBLIC
  MELTDEM_BINARY_PATH="$<TARGET_FILE:meltdem>" MELTDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# WHOLE: one CTest test per executable (its cases run in one process: the unit tests are
# small, and a process per case spent most of their time starting MPI); otherwise one CTest
# test per case. Either way `ctest -R` selects by name and GTEST_FILTER narrows a whole one.
function(meltdem_serial_tests folder)
  cmake_parse_arguments(T "WHOLE" "" "" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${folder}_${name} ${src})
    target_link_libraries(${folder}_${name} PRIVATE meltdem_test_main)
    add_dependencies(${folder}_${name} meltdem)
    if(T_WHOLE)
      add_test(NAME ${folder}.${name} COMMAND ${folder}_${name})
      set_tests_properties(${folder}.${name} PROPERTIES ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS ${folder} TIMEOUT 600)
    else()
      gtest_discover_tests(${folder}_${name}
        TEST_PREFIX "${folder}."
        DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS ${folder} TIMEOUT 600)
    endif()
  endforeach()
endfunction()

meltdem_serial_tests(unit WHOLE)
meltdem_serial_tests(verify)
meltdem_serial_tests(stability)
meltdem_serial_tests(faults)

# Fails (does not skip) when clang or libFuzzer is missing: scripts/setup.sh installs them.
add_test(NAME stability.fuzz_deck
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/fuzz_deck.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} 30)
set_tests_properties(stability.fuzz_deck PROPERTIES LABELS stability TIMEOUT 900)

file(GLOB mpi_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.cpp)
foreach(src ${mpi_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(mpi_${name} ${src})
  target_link_libraries(mpi_${name} PRIVATE meltdem_test_main)
  add_dependencies(mpi_${name} meltdem)
  foreach(np 1 2 4)
    add_test(NAME mpi.${name}.np${np}
      COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np}
              $<TARGET_FILE:mpi_${name}>)
    set_tests_properties(mpi.${name}.np${np} PROPERTIES
      ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS mpi PROCESSORS ${np} TIMEOUT 600)
  endforeach()
endforeach()

# The quick accuracy study (scripts/verify/run.py --quick): every rung is a real run of the
# binary; it fails when an observed order of convergence or an error leaves its stated band.
# Debian's python3 first: it has numpy, matplotlib and h5py (a pyenv shim may not).
find_program(MELTDEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MELTDEM_PYTHON3)
  find_program(MELTDEM_PYTHON3 NAMES python3 REQUIRED)
endif()
add_test(NAME study.quick
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/verify/run.py --quick
          --binary $<TARGET_FILE:meltdem> --out ${CMAKE_BINARY_DIR}/verification-quick)
set_tests_properties(study.quick PROPERTIES
  ENVIRONMENT "${MELTDEM_TEST_ENV};PYTHONDONTWRITEBYTECODE=1" LABELS study TIMEOUT 600)

# The sphere Stefan reference (scripts/verify/stefan_sphere.py): its own convergence and
# independent checks, numpy only, no binary; about 10 s.
add_test(NAME study.stefan_sphere
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/verify/stefan_sphere.py --selftest --quick)
set_tests_properties(study.stefan_sphere PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" LABELS study TIMEOUT 120)

# ParaView's own readers on the dumps of a run that melts away, and scripts/render.py under
# Xvfb. Fails (does not skip) without pvpython: scripts/setup.sh installs python3-paraview.
find_program(MELTDEM_PVPYTHON NAMES pvpython)
if(NOT MELTDEM_PVPYTHON)
  set(MELTDEM_PVPYTHON pvpython)
endif()
add_test(NAME paraview.read_dumps
  COMMAND ${MELTDEM_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paraview/read_dumps.py $<TARGET_FILE:meltdem>
          ${CMAKE_BINARY_DIR}/paraview-dumps ${CMAKE_SOURCE_DIR}/scripts/render.py)
set_tests_properties(paraview.read_dumps PROPERTIES
  ENVIRONMENT "${MELTDEM_TEST_ENV};PYTHONDONTWRITEBYTECODE=1" LABELS paraview TIMEOUT 300)

# cmake --install puts a working meltdem and its plotting scripts under a prefix (--help
# imports their log reader from the prefix's share/meltdem/python).
add_test(NAME build.install
  COMMAND bash -c "rm -rf \"$1\" && cmake --install \"$2\" --prefix \"$1\" >/dev/null && \"$1/bin/meltdem\" --version && \"$1/bin/meltdem\" check \"$1/share/meltdem/inputs/impact.in\" && \"$1/bin/meltdem-plot-thermo\" --help >/dev/null && \"$1/bin/meltdem-plot-scene\" --help >/dev/null"
          install_test ${CMAKE_BINARY_DIR}/install-test ${CMAKE_BINARY_DIR})
set_tests_properties(build.install PROPERTIES ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS build TIMEOUT 120)

# cpack -G DEB makes a package that, unpacked into a scratch root, runs an example deck.
add_test(NAME build.package_deb
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/package_deb.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/package-test)
set_tests_properties(build.package_deb PROPERTIES ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS build TIMEOUT 300)

# The bash completion installed beside the program (subcommands, files, help's commands).
add_test(NAME unit.bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/completion.sh ${CMAKE_SOURCE_DIR}/scripts/completion/meltdem.bash
          $<TARGET_FILE:meltdem> ${CMAKE_BINARY_DIR}/completion-test)
set_tests_properties(unit.bash_completion PROPERTIES ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS unit TIMEOUT 60)

# The mechanical build (-DMELTDEM_THERMAL=OFF) beside this one: mechanical decks give the same
# checksum with and without the thermal module, a heat deck is refused at its line.
add_test(NAME build.thermal_off
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mechanical_build/thermal_off.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(build.thermal_off PROPERTIES
  ENVIRONMENT "${MELTDEM_TEST_ENV}" LABELS build TIMEOUT 900)

# The shell model's melting front against the sphere Stefan reference
# (scripts/verify/stefan_study.py --quick): Bi = 1 and 10 at 5 and 10 shells through the
# binary; fails when onset (5 %) or t50 (1 %) at 5 shells, the order in N or a logged
# surface above Tmelt leaves its band.
add_test(NAME study.stefan_front
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/verify/stefan_study.py --quick
          --binary $<TARGET_FILE:meltdem> --out ${CMAKE_BINARY_DIR}/stefan-front-quick)
set_tests_properties(study.stefan_front PROPERTIES
  ENVIRONMENT "${MELTDEM_TEST_ENV};PYTHONDONTWRITEBYTECODE=1" LABELS study TIMEOUT 600)

# The plot helpers on a deck that starts empty and on a hand-written log (headless, seconds).
add_test(NAME plots.helpers
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plots/test_plot_helpers.py $<TARGET_FILE:meltdem>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot-helpers)
set_tests_properties(plots.helpers PROPERTIES ENVIRONMENT "${MELTDEM_TEST_ENV};PYTHONDONTWRITEBYTECODE=1" LABELS unit TIMEOUT 120)

# Every command and keyword the parsers declare appears in docs/deck.md (standard library only).
add_test(NAME docs.deck_keywords
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/deck_keywords_documented.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.deck_keywords PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" LABELS docs TIMEOUT 60)

# One piece of steel scrap in its bath (scripts/verify/scrap_piece.py --quick): frozen shell,
# remelt and melt-away through the binary at 5 and 20 shells against the sphere Stefan
# reference with solidification; fails when an error leaves its band or the books open.
add_test(NAME study.scrap_piece
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/verify/scrap_piece.py --quick
          --binary $<TARGET_FILE:meltdem> --out ${CMAKE_BINARY_DIR}/scrap-piece-quick)
set_tests_properties(study.scrap_piece PROPERTIES
  ENVIRONMENT "${MELTDEM_TEST_ENV};PYTHONDONTWRITEBYTECODE=1" LABELS study TIMEOUT 300)
