file(GLOB partrace_example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${partrace_example_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE partrace::partrace partrace_project_options)
endforeach()

if(PARTRACE_BUILD_TESTS)
  add_test(NAME custom_particle_interrupt_and_resume
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../tests/interrupt_resume.sh $<TARGET_FILE:custom_particle> ${CMAKE_CURRENT_BINARY_DIR}/interrupt_resume)
  set_tests_properties(custom_particle_interrupt_and_resume PROPERTIES TIMEOUT 300)
endif()
