find_package(doctest REQUIRED)
include(doctest)

# One executable for every suite keeps the build short; CTest sees each TEST_CASE on its own.
file(GLOB partrace_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(PARTRACE_SANITIZE)
  # The sanitized run covers the library's layers (math to io, the MJCF parser, the report writer
  # and the fuzz slice). The robot suites compile for minutes each under the sanitizers and run
  # the same layers; the search suite's coverage checks run thousands of closed-form evaluations
  # through code the other suites exercise; the geometry and analysis suites, and the code they
  # test, have been sanitizer-clean since they landed. Those run in the Release tree only,
  # keeping CI under its 30 minutes: a suite that changes goes back on this list's right side.
  list(FILTER partrace_test_sources EXCLUDE REGEX "test_(walker|quadruped|arm|search|geometry|analysis)\\.cpp$")
endif()
if(NOT TARGET partrace::mjcf)
  list(FILTER partrace_test_sources EXCLUDE REGEX "test_mjcf\\.cpp$")
endif()
add_executable(partrace_tests main.cpp ${partrace_test_sources})
# The suites compile in two unity batches: each batch generates the library's code once instead of
# once per suite, which halves the suites' build. Every suite therefore keeps its names in a
# namespace of its own (namespace test_<file>). -DPARTRACE_UNITY_TESTS=OFF compiles them one by one,
# quicker when working on a single suite.
option(PARTRACE_UNITY_TESTS "Compile the test suites in two unity batches" ON)
if(PARTRACE_UNITY_TESTS)
  list(LENGTH partrace_test_sources partrace_test_count)
  math(EXPR partrace_unity_batch "(${partrace_test_count} + 1) / 2")
  set_target_properties(partrace_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${partrace_unity_batch})
  set_source_files_properties(main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
target_link_libraries(partrace_tests PRIVATE partrace::partrace partrace_project_options doctest::doctest)
# The separately compiled definitions (../CMakeLists.txt), compiled here with the suites' own flags
# (eigen_checks.hpp below must reach every use of Eigen), each as a translation unit of its own.
target_sources(partrace_tests PRIVATE ${partrace_compiled_sources})
set_source_files_properties(${partrace_compiled_sources} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_compile_definitions(partrace_tests PRIVATE PARTRACE_SEPARATE_COMPILATION)
if(TARGET partrace::mjcf)
  # The MJCF suite: its fixtures, the project's MJCF scenes, and MuJoCo as the oracle when it is
  # installed (its sample models found through the libmujoco-samples package, see ../CMakeLists.txt).
  target_link_libraries(partrace_tests PRIVATE partrace::mjcf)
  target_compile_definitions(partrace_tests PRIVATE
    PARTRACE_MJCF_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures/mjcf"
    PARTRACE_BENCHMARK_MJCF="${PROJECT_SOURCE_DIR}/benchmarks/mujoco")
  find_library(PARTRACE_MUJOCO_LIBRARY mujoco)
  find_path(PARTRACE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  if(PARTRACE_MUJOCO_LIBRARY AND PARTRACE_MUJOCO_INCLUDE_DIR)
    target_include_directories(partrace_tests PRIVATE ${PARTRACE_MUJOCO_INCLUDE_DIR})
    target_link_libraries(partrace_tests PRIVATE ${PARTRACE_MUJOCO_LIBRARY})
    target_compile_definitions(partrace_tests PRIVATE PARTRACE_WITH_MUJOCO PARTRACE_MUJOCO_MODEL_DIR="${partrace_mujoco_model_dir}")
  endif()
endif()
# Makes every Eigen heap allocation countable, in Release too (see eigen_checks.hpp).
target_compile_options(partrace_tests PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/eigen_checks.hpp)
target_include_directories(partrace_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# A CTest test that runs no test case fails: a name CTest cannot pass through whole (a ';' splits
# it) would otherwise select nothing and pass.
doctest_discover_tests(partrace_tests PROPERTIES FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")

# A model or controller with a near-miss hook signature fails to compile with a sentence saying the
# expected signature (the file must not compile; its `// expect:` lines are the sentences).
if(NOT PARTRACE_SANITIZE)
  get_target_property(partrace_eigen_include_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  string(REPLACE ";" "," partrace_compile_fail_includes "${PROJECT_SOURCE_DIR}/include;${partrace_eigen_include_dirs}")
  add_test(NAME near_miss_hooks_fail_to_compile
    COMMAND ${CMAKE_COMMAND}
      -DCOMPILER=${CMAKE_CXX_COMPILER}
      -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/near_miss_hooks.cpp
      -DINCLUDES=${partrace_compile_fail_includes}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/expect_errors.cmake)
endif()

# Installs partrace into a scratch prefix and builds a small project against it with find_package
# (a packaging check, run in the Release tree only).
if(NOT PARTRACE_SANITIZE)
  add_test(NAME consumer_find_package
    COMMAND ${CMAKE_COMMAND}
      -DPARTRACE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DPARTRACE_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
endif()
