cmake_minimum_required(VERSION 3.25)

# The version lives in include/partrace/version.hpp; read it from there so it is written once.
file(READ "${CMAKE_CURRENT_LIST_DIR}/include/partrace/version.hpp" partrace_version_header)
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define PARTRACE_VERSION_${part} ([0-9]+)" _ "${partrace_version_header}")
  set(partrace_version_${part} "${CMAKE_MATCH_1}")
endforeach()

project(partrace
  VERSION ${partrace_version_MAJOR}.${partrace_version_MINOR}.${partrace_version_PATCH}
  DESCRIPTION "Particle traces: find where a robot's plan or design is brittle"
  LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" partrace_is_top_level)
option(PARTRACE_BUILD_TESTS "Build the doctest suites" ${partrace_is_top_level})
option(PARTRACE_BUILD_EXAMPLES "Build the example experiments" ${partrace_is_top_level})
option(PARTRACE_BUILD_BENCHMARKS "Build the benchmark executables" ${partrace_is_top_level})
option(PARTRACE_WITH_MPI "Build the MPI variants of the examples and their tests when MPI is found" ON)
option(PARTRACE_SANITIZE "Build tests and examples with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.65 REQUIRED)
find_package(ccd REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(partrace INTERFACE)
add_library(partrace::partrace ALIAS partrace)
target_compile_features(partrace INTERFACE cxx_std_20)
target_include_directories(partrace INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(partrace INTERFACE Eigen3::Eigen Boost::headers ccd nlohmann_json::nlohmann_json)

# report.html inlines three.js and its orbit controls from Debian's libjs-three; without it the
# report is a summary with no 3D replay (io/html_report.hpp).
find_path(PARTRACE_THREE_JS_DIR NAMES build/three.min.js PATHS /usr/share/javascript/three
          DOC "libjs-three folder (build/three.min.js, examples/js/controls/OrbitControls.js) for report.html")
if(PARTRACE_THREE_JS_DIR AND EXISTS "${PARTRACE_THREE_JS_DIR}/examples/js/controls/OrbitControls.js")
  target_compile_definitions(partrace INTERFACE PARTRACE_THREE_JS_DIR="${PARTRACE_THREE_JS_DIR}")
else()
  message(STATUS "partrace: three.js (libjs-three) not found; report.html will have no 3D replay")
endif()

# partrace::compiled: the same library with the bodies of its non-template functions compiled
# once, into a static library, instead of in every translation unit (include/partrace/
# compilation.hpp). The shipped examples and benchmarks use it; the tests compile the same sources
# into their executable with their own flags. One translation unit per layer, each including the
# layer's impl/all.ipp, which must list every .ipp of the layer.
set(partrace_compiled_layers analysis contact geometry io multibody particle sampling search sim)
set(partrace_compiled_sources "")
foreach(layer IN LISTS partrace_compiled_layers)
  set(layer_listing_file "${CMAKE_CURRENT_SOURCE_DIR}/include/partrace/${layer}/impl/all.ipp")
  file(READ "${layer_listing_file}" layer_listing)
  file(GLOB_RECURSE layer_definitions RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/include" CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/include/partrace/${layer}/*.ipp")
  foreach(definitions IN LISTS layer_definitions)
    string(FIND "${layer_listing}" "#include <${definitions}>" listed)
    if(listed EQUAL -1 AND NOT definitions MATCHES "/all\\.ipp$")
      message(FATAL_ERROR "partrace: ${definitions} is not included by ${layer_listing_file}; partrace::compiled would miss its functions")
    endif()
  endforeach()
  set(layer_source "${CMAKE_CURRENT_BINARY_DIR}/partrace_compiled/${layer}.cpp")
  file(CONFIGURE OUTPUT "${layer_source}" CONTENT "#include <partrace/${layer}/impl/all.ipp>\n")
  list(APPEND partrace_compiled_sources "${layer_source}")
endforeach()
add_library(partrace_compiled STATIC ${partrace_compiled_sources})
add_library(partrace::compiled ALIAS partrace_compiled)
target_compile_definitions(partrace_compiled PUBLIC PARTRACE_SEPARATE_COMPILATION)
target_link_libraries(partrace_compiled PUBLIC partrace PRIVATE $<BUILD_INTERFACE:partrace_project_options>)

install(DIRECTORY include/partrace DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS partrace EXPORT partraceTargets)

# partrace::mjcf: the MJCF loader (include/partrace/mjcf.hpp), for those who load model files; it
# alone needs an XML parser (tinyxml2, MuJoCo's own). Consumers ask for it with
# find_package(partrace COMPONENTS mjcf).
find_package(tinyxml2 QUIET)
set(partrace_with_mjcf FALSE)
if(tinyxml2_FOUND)
  set(partrace_with_mjcf TRUE)
  add_library(partrace_mjcf INTERFACE)
  add_library(partrace::mjcf ALIAS partrace_mjcf)
  set_target_properties(partrace_mjcf PROPERTIES EXPORT_NAME mjcf)
  target_link_libraries(partrace_mjcf INTERFACE partrace tinyxml2::tinyxml2)
  install(TARGETS partrace_mjcf EXPORT partraceTargets)
  # MuJoCo's sample models (libmujoco-samples), found through the package: the MJCF tests compare
  # with them and examples/mjcf_particles runs humanoid.xml by default.
  set(partrace_mujoco_model_dir "")
  execute_process(COMMAND dpkg -L libmujoco-samples OUTPUT_VARIABLE mujoco_sample_files ERROR_QUIET RESULT_VARIABLE dpkg_status)
  if(dpkg_status EQUAL 0)
    string(REGEX MATCH "[^\n]*/model\n" partrace_mujoco_model_dir "${mujoco_sample_files}")
    string(STRIP "${partrace_mujoco_model_dir}" partrace_mujoco_model_dir)
  endif()
  if(NOT partrace_mujoco_model_dir)
    message(STATUS "partrace: libmujoco-samples is not installed; the MJCF tests skip MuJoCo's sample models")
  endif()
else()
  message(STATUS "partrace: tinyxml2 not found, so no partrace::mjcf (the MJCF loader) and no MJCF tests or example")
endif()
set(partrace_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/partrace)
install(EXPORT partraceTargets NAMESPACE partrace:: DESTINATION ${partrace_cmake_dir})
configure_package_config_file(cmake/partraceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/partraceConfig.cmake
  INSTALL_DESTINATION ${partrace_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/partraceConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/partraceConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/partraceConfigVersion.cmake
  DESTINATION ${partrace_cmake_dir})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/partrace)

# Flags for the project's own executables (not propagated to consumers).
add_library(partrace_project_options INTERFACE)
# Designated initializers that leave defaulted members out are the intended style, not a slip.
target_compile_options(partrace_project_options INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(PARTRACE_SANITIZE)
  # -O1 (after the build type's -O3, so it wins) halves the sanitized compile, whose -O3 builds
  # took most of CI's time.
  target_compile_options(partrace_project_options INTERFACE
    -O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(partrace_project_options INTERFACE -fsanitize=address,undefined)
endif()

if(PARTRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PARTRACE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PARTRACE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
