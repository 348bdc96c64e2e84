# Vulkan backend tests (issue 3): lavapipe, twice: plain, and under the Khronos validation
# layer (SB_VK_VALIDATION=1), where any validation error or warning fails the test.
add_executable(vk_tests
  vk_fixture.cpp
  vk_device_tests.cpp
  vk_frame_tests.cpp
  vk_agreement_tests.cpp
  vk_poly_tests.cpp
  vk_failure_tests.cpp
  vk_far_tests.cpp
  vk_transform_tests.cpp)
target_include_directories(vk_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The expected host transform rounds as stages.c does: no fused multiply-adds.
set_source_files_properties(vk_transform_tests.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(vk_tests PRIVATE sb_vulkan sb_soft sb_meshes sb_bench sb_spirv GTest::gtest_main) # sb_bench: read_npy; sb_spirv: shared.h for vk_scene.hpp
target_compile_definitions(vk_tests PRIVATE
  SB_VECTORS_DIR="${SB_VECTORS_DIR}" SB_SCENES_DIR="${SB_SCENES_DIR}")
# Only lavapipe: CI has no GPU, and the tests name lavapipe.
set(sb_vk_env VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
add_test(NAME vulkan.lavapipe COMMAND vk_tests)
# The host transform's tests alone (no device), for the mutation list: quick to run.
add_test(NAME vulkan.host_transform COMMAND vk_tests --gtest_filter=HostTransform.*)
set_tests_properties(vulkan.host_transform PROPERTIES LABELS vulkan)
add_test(NAME vulkan.lavapipe.validation COMMAND vk_tests)
set_tests_properties(vulkan.lavapipe PROPERTIES ENVIRONMENT "${sb_vk_env}" TIMEOUT 900 LABELS vulkan COST 70)
set_tests_properties(vulkan.lavapipe.validation PROPERTIES
  ENVIRONMENT "${sb_vk_env};SB_VK_VALIDATION=1" TIMEOUT 1800 LABELS vulkan COST 80)

# Timestamp ticks to ms with periods other than lavapipe's (no device).
add_executable(vk_timestamp_tests vk_timestamp_tests.cpp)
target_include_directories(vk_timestamp_tests PRIVATE ${CMAKE_SOURCE_DIR}/pipelines/vulkan)
target_link_libraries(vk_timestamp_tests PRIVATE GTest::gtest_main)
add_test(NAME vulkan.timestamps COMMAND vk_timestamp_tests)

# pipelines/vulkan and spirv/ include only what their READMEs allow; the second run holds
# the check to this folder's tests, which include gtest and the soft path, so it must fail.
set(sb_includes_cmd ${CMAKE_COMMAND} -DSB_SPIRV_DIR=${CMAKE_SOURCE_DIR}/spirv
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME vulkan.dependencies
  COMMAND ${CMAKE_COMMAND} -DSB_VULKAN_DIR=${CMAKE_SOURCE_DIR}/pipelines/vulkan ${sb_includes_cmd})
add_test(NAME vulkan.dependencies.catches
  COMMAND ${CMAKE_COMMAND} -DSB_VULKAN_DIR=${CMAKE_CURRENT_SOURCE_DIR} ${sb_includes_cmd})
set_tests_properties(vulkan.dependencies PROPERTIES LABELS vulkan)
set_tests_properties(vulkan.dependencies.catches PROPERTIES LABELS vulkan
  PASS_REGULAR_EXPRESSION "vk_fixture.hpp: #include <gtest/gtest.h>")

# The cost budget of issue 3 (not a test: run it by hand, see pipelines/vulkan/README.md).
add_executable(vk_costbench vk_costbench.cpp)
target_include_directories(vk_costbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vk_costbench PRIVATE sb_vulkan sb_bench) # sb_bench: vk_test_util.hpp includes image_io.hpp

# Each of the backend's choices measured on its own (issues 15 and 17; not a test: see
# pipelines/vulkan/README.md for the commands and the tables).
add_executable(vk_variants vk_variants.cpp)
target_link_libraries(vk_variants PRIVATE sb_vulkan sb_meshes)

# The peer comparison (issue 15) in CI: one short cell of scripts/peer_glmark2.sh (glmark2
# and shadebench alternately, peer.csv). Exit 77 (skipped) where glmark2 or xvfb-run is
# missing; scripts/setup.sh installs them.
add_test(NAME vulkan.peer_smoke
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/peer_glmark2.sh --smoke --out ${CMAKE_BINARY_DIR}/peer-smoke)
set_tests_properties(vulkan.peer_smoke PROPERTIES LABELS vulkan TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "${sb_vk_env};SB_SHADEBENCH=$<TARGET_FILE:shadebench>")
