# One test executable per folder of tests/ (mirroring the source tree). GPU tests run on
# lavapipe with the validation layer on and fail on any validation message.
include(GoogleTest)
set(STRANDLAB_TEST_DATA ${PROJECT_SOURCE_DIR}/experiments/assets)

# ONE_PROCESS suite: that gtest suite (the pattern matches its full test names) runs as a
# single ctest test instead of one process per test, for suites whose tests share expensive
# set-up in a static cache (tests/methods/test_hard_cases.cpp).
function(strandlab_test name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "ONE_PROCESS" "")
  file(GLOB src CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT src)
    message(FATAL_ERROR "strandlab_test(${name}): no tests in tests/${dir}/")
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    STRANDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRANDLAB_SHARED_DATA="${STRANDLAB_TEST_DATA}"
    STRANDLAB_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  if(arg_ONE_PROCESS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_ONE_PROCESS}"
      PROPERTIES ENVIRONMENT "STRANDLAB_VALIDATION=1")
    string(REGEX REPLACE "[*]$" "" one_name "${arg_ONE_PROCESS}")
    add_test(NAME ${one_name} COMMAND ${name} --gtest_filter=${arg_ONE_PROCESS})
    set_tests_properties(${one_name} PROPERTIES ENVIRONMENT "STRANDLAB_VALIDATION=1")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "STRANDLAB_VALIDATION=1")
  endif()
endfunction()

strandlab_test(test_core core strandlab_core strandlab_io)
strandlab_test(test_io io strandlab_io)
strandlab_test(test_stages stages strandlab_runtime)
strandlab_test(test_app app strandlab_app)
if(STRANDLAB_OFFLINE)
  strandlab_test(test_io_offline io_offline strandlab_io_offline strandlab_runtime)
  strandlab_test(test_methods methods strandlab_offline ONE_PROCESS "HardCases*")
  strandlab_test(test_reference reference strandlab_offline)
endif()

add_subdirectory(layering)

# The figure and summary scripts (Python, Debian's matplotlib/numpy: /usr/bin/python3, not a
# pyenv interpreter that lacks them), on synthetic results folders.
add_test(NAME Figures.Scripts COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/figures/test_figures.py)
