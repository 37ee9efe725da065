# Installs partrace from its build tree into a scratch prefix, then configures, builds and runs a
# consumer that only knows `find_package(partrace REQUIRED)`.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${PARTRACE_BINARY_DIR}" --prefix "${prefix}"
  RESULT_VARIABLE status)
if(status)
  message(FATAL_ERROR "installing partrace into ${prefix} failed (${status})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${PARTRACE_SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
  RESULT_VARIABLE status)
if(status)
  message(FATAL_ERROR "configuring the consumer against ${prefix} failed (${status})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/build" RESULT_VARIABLE status)
if(status)
  message(FATAL_ERROR "building the consumer failed (${status})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE status)
if(status)
  message(FATAL_ERROR "the consumer ran and failed (${status})")
endif()
