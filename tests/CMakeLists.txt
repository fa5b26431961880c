find_package(GTest REQUIRED)
include(GoogleTest)

# Physics and plugin tests live beside each other, one folder per model.
foreach(dir numerics beam aero_smith aero_ag solvers typical_section mistuning framework determinism python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
