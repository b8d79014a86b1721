cmake_minimum_required(VERSION 3.13)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(flexmbd VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The library: one source per class, mirrored by include/flexmbd/<module>/.
file(GLOB_RECURSE FLEXMBD_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM FLEXMBD_SOURCES ${CMAKE_SOURCE_DIR}/source/app/main.cc)
# The explicit force sweep's SIMD kernels (source/body/force_sweep_*.cc): one file per x86-64
# instruction set, each compiled with its own flags and called only where the processor has it
# (the choice is made at run time, so the binary of a login node runs on any compute node).
# The baseline (SSE2) file needs no flag; elsewhere than x86-64 only it is built.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(FLEXMBD_X86_KERNELS 1)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/source/body/force_sweep_avx2.cc PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/source/body/force_sweep_avx512.cc PROPERTIES
                              COMPILE_OPTIONS "-mavx512f;-mfma;-ffp-contract=fast")
else()
  set(FLEXMBD_X86_KERNELS 0)
  list(REMOVE_ITEM FLEXMBD_SOURCES ${CMAKE_SOURCE_DIR}/source/body/force_sweep_avx2.cc
       ${CMAKE_SOURCE_DIR}/source/body/force_sweep_avx512.cc)
endif()
add_library(flexmbd_lib STATIC ${FLEXMBD_SOURCES})
target_compile_definitions(flexmbd_lib PRIVATE FLEXMBD_X86_KERNELS=${FLEXMBD_X86_KERNELS})
target_include_directories(flexmbd_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
# No absolute paths in the library's flags: ccache then hits across clone folders.
target_compile_definitions(flexmbd_lib PUBLIC FLEXMBD_VERSION="${PROJECT_VERSION}")
deal_ii_setup_target(flexmbd_lib)

# Test hooks (include/flexmbd/base/test_hooks.h): faults the regression tests inject through
# environment variables. ON by default because CI's regression tests use them; OFF compiles
# them out (the environment is never read) and disables the tests that need them. Only
# test_hooks.cc sees the definition, so switching the option recompiles that file alone.
option(FLEXMBD_TEST_HOOKS "Compile in the test hooks (FLEXMBD_TEST_* environment variables)" ON)
if(FLEXMBD_TEST_HOOKS)
  set(FLEXMBD_TEST_HOOKS_VALUE 1)
else()
  set(FLEXMBD_TEST_HOOKS_VALUE 0)
endif()
set_source_files_properties(${CMAKE_SOURCE_DIR}/source/base/test_hooks.cc PROPERTIES
                            COMPILE_DEFINITIONS FLEXMBD_TEST_HOOKS=${FLEXMBD_TEST_HOOKS_VALUE})

# The multibody BDF drives SUNDIALS IDA itself and checkpoints IDA's memory (ida_impl.h).
# deal.II links IDAS, which exports the same IDA* functions with another memory layout, so
# IDA is the first library the executable needs: its functions are the ones every IDA* call
# in the process finds (tests/regression/restart_equality.py would fail otherwise).
find_library(SUNDIALS_IDA_LIBRARY NAMES sundials_ida REQUIRED)
add_executable(flexmbd ${CMAKE_SOURCE_DIR}/source/app/main.cc)
target_link_libraries(flexmbd -Wl,--no-as-needed ${SUNDIALS_IDA_LIBRARY} -Wl,--as-needed
                      flexmbd_lib)
deal_ii_setup_target(flexmbd)

enable_testing()
add_subdirectory(tests)
