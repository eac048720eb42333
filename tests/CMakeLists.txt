include(GoogleTest)
# Each folder mirrors a source layer and builds one test executable.
foreach(dir storage engine integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
