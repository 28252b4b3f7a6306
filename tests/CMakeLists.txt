# One test executable per folder of tests/ (mirroring the source tree). GPU tests run on
# lavapipe with the validation layer on and fail on any validation message.
include(GoogleTest)
set(STRANDLAB_TEST_DATA ${PROJECT_SOURCE_DIR}/experiments/assets)

function(strandlab_test name dir)
  file(GLOB src CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT src)
    message(FATAL_ERROR "strandlab_test(${name}): no tests in tests/${dir}/")
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    STRANDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRANDLAB_SHARED_DATA="${STRANDLAB_TEST_DATA}"
    STRANDLAB_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "STRANDLAB_VALIDATION=1")
endfunction()

strandlab_test(test_core core strandlab_core strandlab_io)
strandlab_test(test_io io strandlab_io)
strandlab_test(test_stages stages strandlab_runtime)
strandlab_test(test_app app strandlab_app)
if(STRANDLAB_OFFLINE)
  strandlab_test(test_io_offline io_offline strandlab_io_offline strandlab_runtime)
  strandlab_test(test_methods methods strandlab_offline)
  strandlab_test(test_reference reference strandlab_offline)
endif()

# The figure and summary scripts (Python, Debian's matplotlib/numpy: /usr/bin/python3, not a
# pyenv interpreter that lacks them), on synthetic results folders.
add_test(NAME Figures.Scripts COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/figures/test_figures.py)
