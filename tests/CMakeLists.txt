# MPI launcher for the tests that run on several ranks: deal.II's, else the first on the PATH.
# Open MPI refuses to run as root (CI does) unless told it may; --oversubscribe lets a test
# have more ranks than the machine has cores.
if(DEAL_II_MPIEXEC)
  set(FLEXMBD_MPIEXEC_DEFAULT ${DEAL_II_MPIEXEC})
else()
  find_program(FLEXMBD_MPIEXEC_DEFAULT NAMES mpiexec mpirun)
endif()
set(MPIEXEC_EXECUTABLE ${FLEXMBD_MPIEXEC_DEFAULT} CACHE FILEPATH "MPI launcher of the mpi_ tests")
if(DEAL_II_MPIEXEC_NUMPROC_FLAG)
  set(FLEXMBD_MPIEXEC_NUMPROC_FLAG ${DEAL_II_MPIEXEC_NUMPROC_FLAG})
else()
  set(FLEXMBD_MPIEXEC_NUMPROC_FLAG -n)
endif()
set(FLEXMBD_MPI_TEST_RANKS 2 CACHE STRING "Ranks of the mpi_ unit tests")
set(FLEXMBD_MPIEXEC_PREFLAGS --oversubscribe CACHE STRING "Launcher flags of the mpi_ tests")
set(FLEXMBD_MPI_TEST_ENVIRONMENT OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                                 OPENBLAS_NUM_THREADS=1)

# Unit tests: one executable per file in unit/, each returns non-zero when a check fails.
# Files named mpi_*.cc run on FLEXMBD_MPI_TEST_RANKS ranks (mpiexec -n 2 test_mpi_X).
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
foreach(source ${UNIT_TESTS})
  get_filename_component(name ${source} NAME_WE)
  add_executable(test_${name} ${source})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE FLEXMBD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_${name} flexmbd_lib)
  deal_ii_setup_target(test_${name})
  if(name MATCHES "^mpi_")
    if(NOT MPIEXEC_EXECUTABLE)
      message(FATAL_ERROR "unit/${name} needs an MPI launcher: set MPIEXEC_EXECUTABLE")
    endif()
    add_test(NAME unit/${name}
             COMMAND ${MPIEXEC_EXECUTABLE} ${FLEXMBD_MPIEXEC_NUMPROC_FLAG} ${FLEXMBD_MPI_TEST_RANKS}
                     ${FLEXMBD_MPIEXEC_PREFLAGS} $<TARGET_FILE:test_${name}>
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(unit/${name} PROPERTIES PROCESSORS ${FLEXMBD_MPI_TEST_RANKS}
                         ENVIRONMENT "${FLEXMBD_MPI_TEST_ENVIRONMENT}" TIMEOUT 600)
  else()
    add_test(NAME unit/${name} COMMAND test_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()

set(PYTHON /usr/bin/python3)
set(FLEXMBD $<TARGET_FILE:flexmbd>)

# Regression tests: short real runs checked by a Python script that asserts the physics.
# A script that sets a FLEXMBD_TEST_* variable needs the test hooks: without FLEXMBD_TEST_HOOKS
# it is disabled (ctest lists it as "Not Run (Disabled)").
file(GLOB REGRESSION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.py)
list(FILTER REGRESSION_TESTS EXCLUDE REGEX "/_[^/]*$")  # helpers
foreach(script ${REGRESSION_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME regression/${name}
           COMMAND ${PYTHON} ${script} ${FLEXMBD} ${CMAKE_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(regression/${name} PROPERTIES TIMEOUT 900)
  file(STRINGS ${script} hook_lines REGEX "FLEXMBD_TEST_")
  if(hook_lines AND NOT FLEXMBD_TEST_HOOKS)
    set_tests_properties(regression/${name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()

# Bad input: each case must fail with a non-zero exit and its message (input_errors/cases.txt).
add_test(NAME input_errors
         COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/input_errors/run_cases.py ${FLEXMBD}
                 ${CMAKE_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Every example input passes --dry-run, so inputs never rot.
file(GLOB_RECURSE EXAMPLE_INPUTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/prm/*.prm)
foreach(input ${EXAMPLE_INPUTS})
  file(RELATIVE_PATH name ${CMAKE_SOURCE_DIR}/prm ${input})
  add_test(NAME dry_run/${name} COMMAND ${FLEXMBD} run ${input} --dry-run
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# doc/parameters.md is generated from the declarations; it must be current.
add_test(NAME parameters_doc_current
         COMMAND ${PYTHON} ${CMAKE_SOURCE_DIR}/scripts/make_parameters_doc.py ${FLEXMBD}
                 ${CMAKE_SOURCE_DIR}/doc/parameters.md --check)

# The repository stands alone: no tracked file points to notes kept outside it.
add_test(NAME standalone_check
         COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/standalone_check.py ${CMAKE_SOURCE_DIR})

# Every tracked C++ file is as .clang-format says (scripts/format.sh applies it). Debian 12's
# clang-format is version 14 (package clang-format, installed by scripts/setup.sh).
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format clang-format-14 clang-format-15
             clang-format-16 DOC "clang-format of the format test")
add_test(NAME format
         COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/format_check.py ${CMAKE_SOURCE_DIR}
                 ${CLANG_FORMAT_EXECUTABLE})

# The module order of doc/architecture.md is the include graph's (a module includes only the
# modules above it).
add_test(NAME module_order
         COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/module_order_check.py ${CMAKE_SOURCE_DIR})
