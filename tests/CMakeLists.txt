# Unit tests: one executable per file in unit/, each returns non-zero when a check fails.
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
foreach(source ${UNIT_TESTS})
  get_filename_component(name ${source} NAME_WE)
  add_executable(test_${name} ${source})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE FLEXMBD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_${name} flexmbd_lib)
  deal_ii_setup_target(test_${name})
  add_test(NAME unit/${name} COMMAND test_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

set(PYTHON /usr/bin/python3)
set(FLEXMBD $<TARGET_FILE:flexmbd>)

# Regression tests: short real runs checked by a Python script that asserts the physics.
file(GLOB REGRESSION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.py)
list(FILTER REGRESSION_TESTS EXCLUDE REGEX "/_[^/]*$")  # helpers
foreach(script ${REGRESSION_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME regression/${name}
           COMMAND ${PYTHON} ${script} ${FLEXMBD} ${CMAKE_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(regression/${name} PROPERTIES TIMEOUT 900)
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
