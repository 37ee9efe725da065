file(GLOB partrace_benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${partrace_benchmark_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE partrace::compiled partrace_project_options)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endforeach()

# rtf loads its MJCF scenes (benchmarks/mujoco/*.xml, and MuJoCo's humanoid samples from the
# libmujoco-samples package) into partrace when the MJCF layer is built, and runs every scene in
# MuJoCo too when it is installed.
target_compile_definitions(rtf PRIVATE PARTRACE_BENCHMARK_MJCF="${CMAKE_CURRENT_SOURCE_DIR}/mujoco")
if(TARGET partrace::mjcf)
  target_link_libraries(rtf PRIVATE partrace::mjcf)
  target_compile_definitions(rtf PRIVATE PARTRACE_WITH_MJCF PARTRACE_MUJOCO_MODEL_DIR="${partrace_mujoco_model_dir}")
endif()
find_package(mujoco QUIET)
if(mujoco_FOUND)
  # Debian's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r among its include directories, which
  # only libqhull-dev provides and <mujoco/mujoco.h> does not need; keep the directories that exist.
  get_target_property(mujoco_include_dirs mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(mujoco_existing_include_dirs "")
  foreach(dir IN LISTS mujoco_include_dirs)
    if(EXISTS "${dir}")
      list(APPEND mujoco_existing_include_dirs "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_include_dirs}")
  target_link_libraries(rtf PRIVATE mujoco::mujoco)
  target_compile_definitions(rtf PRIVATE PARTRACE_WITH_MUJOCO)
endif()
