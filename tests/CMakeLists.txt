# Tests per area, one folder each; every folder adds its own gtest executables.
include(GoogleTest)
set(SB_VECTORS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/vectors)
set(SB_SCENES_DIR ${CMAKE_SOURCE_DIR}/meshes/scenes)
foreach(area soft meshes vulkan bench hard)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
