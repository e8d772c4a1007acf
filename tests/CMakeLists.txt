# One folder per area; each test file tests one model.
foreach(area config models cpu fpu gdb harris stereo ekf world platform scenarios replay)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
