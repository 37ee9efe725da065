file(GLOB partrace_example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TARGET partrace::mjcf)
  list(FILTER partrace_example_sources EXCLUDE REGEX "mjcf_particles\\.cpp$")
endif()
foreach(source ${partrace_example_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE partrace::compiled partrace_project_options)
endforeach()
if(TARGET partrace::mjcf)
  target_link_libraries(mjcf_particles PRIVATE partrace::mjcf)
  target_compile_definitions(mjcf_particles PRIVATE PARTRACE_MUJOCO_MODEL_DIR="${partrace_mujoco_model_dir}")
endif()

if(PARTRACE_BUILD_TESTS)
  add_test(NAME custom_particle_interrupt_resume_and_merge
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../tests/interrupt_resume.sh $<TARGET_FILE:custom_particle> $<TARGET_FILE:partrace_merge>
            $<TARGET_FILE:partrace_report> ${CMAKE_CURRENT_BINARY_DIR}/interrupt_resume)
  set_tests_properties(custom_particle_interrupt_resume_and_merge PROPERTIES TIMEOUT 300)
  # The same for a --search: Ctrl-C keeps its evaluations in search_journal.tsv, --resume finishes it.
  add_test(NAME custom_particle_search_interrupt_resume
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../tests/search_interrupt_resume.sh $<TARGET_FILE:custom_particle>
            ${CMAKE_CURRENT_BINARY_DIR}/search_interrupt_resume)
  set_tests_properties(custom_particle_search_interrupt_resume PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  # walker_stability_map --boundary on a 3 x 3 map: column edges between their cells, normals toward falling.
  add_test(NAME walker_stability_map_column_boundary
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../tests/walker_boundary.sh $<TARGET_FILE:walker_stability_map>
            ${CMAKE_CURRENT_BINARY_DIR}/walker_boundary)
  set_tests_properties(walker_stability_map_column_boundary PROPERTIES TIMEOUT 300)
  # report.html opened in headless Chromium (skipped, exit 77, when no browser is installed).
  set(partrace_browser_test_mjcf none)
  if(TARGET mjcf_particles)
    set(partrace_browser_test_mjcf $<TARGET_FILE:mjcf_particles>)
  endif()
  add_test(NAME report_html_in_headless_chromium
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../tests/report_in_browser.sh $<TARGET_FILE:custom_particle>
            $<TARGET_FILE:walker_particles> $<TARGET_FILE:partrace_report> $<TARGET_FILE:arm_pick> $<TARGET_FILE:quadruped_curb>
            ${partrace_browser_test_mjcf} ${CMAKE_CURRENT_BINARY_DIR}/report_in_browser)
  set_tests_properties(report_html_in_headless_chromium PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# Distributed runs: the tutorial built against MPI, and a test that 2 ranks give the same bits as
# 1 process.
if(PARTRACE_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_FOUND)
    add_executable(custom_particle_mpi custom_particle.cpp)
    target_link_libraries(custom_particle_mpi PRIVATE partrace::compiled partrace_project_options MPI::MPI_CXX)
    target_compile_definitions(custom_particle_mpi PRIVATE PARTRACE_WITH_MPI)
    if(PARTRACE_BUILD_TESTS)
      add_test(NAME custom_particle_two_mpi_ranks_match_one_process
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../tests/mpi_matches_serial.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:custom_particle_mpi>
                $<TARGET_FILE:custom_particle> ${CMAKE_CURRENT_BINARY_DIR}/mpi_matches_serial)
      set_tests_properties(custom_particle_two_mpi_ranks_match_one_process PROPERTIES TIMEOUT 300)
    endif()
  endif()
endif()
