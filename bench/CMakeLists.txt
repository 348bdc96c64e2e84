# The shadebench executable: command line, runs, tables. Renders nothing itself.
add_library(sb_bench STATIC
  args.cpp
  image_io.cpp
  runner.cpp
  cmd_render.cpp
  cmd_sweep.cpp
  cmd_stability.cpp
  stability_table.cpp
  cmd_info.cpp)
target_include_directories(sb_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sb_bench PUBLIC sb_soft sb_meshes PNG::PNG nlohmann_json::nlohmann_json)
if(TARGET sb_vulkan)
  target_link_libraries(sb_bench PUBLIC sb_vulkan)
  target_compile_definitions(sb_bench PUBLIC SB_HAVE_VULKAN=1)
endif()
add_executable(shadebench main.cpp)
set_target_properties(shadebench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(shadebench PRIVATE sb_bench)
