# tests/vulkan/check_includes.cmake: pipelines/vulkan and spirv/ include only what their
# READMEs allow (STYLE.md §1, issue 14). Run as a test:
#   cmake -DSB_VULKAN_DIR=... -DSB_SPIRV_DIR=... -P check_includes.cmake
# and fails, listing each offending line, on any other include.
#
# pipelines/vulkan: its own vk_*.hpp, ../scene.h, the soft path's matrix builders
# (stages.h, nothing else of soft/), spirv/shared.h and the generated sb_spv_*.h; in angle
# brackets only <vulkan/vulkan.h>, glibc's <malloc.h> (mallopt, vk_context.cpp's heap
# policy) and the C++ standard library (names without '.' or '/').
# spirv/: its own shared.h, common.glsl, fallback.glsl and poly.glsl; shared.h's C++ side
# <cstdint>.
set(sb_vulkan_quoted "^(vk_[a-z_]+\\.hpp|\\.\\./scene\\.h|stages\\.h|shared\\.h|sb_spv_[a-z_]+\\.h)$")
set(sb_vulkan_angle "^(vulkan/vulkan\\.h|malloc\\.h|[a-z_]+)$")
set(sb_spirv_quoted "^(shared\\.h|common\\.glsl|fallback\\.glsl|poly\\.glsl)$")
set(sb_spirv_angle "^cstdint$")

set(sb_bad "")
function(sb_check dir globs quoted angle)
  set(files "")
  foreach(g ${globs})
    file(GLOB found "${dir}/${g}")
    list(APPEND files ${found})
  endforeach()
  if(NOT files)
    message(FATAL_ERROR "no sources under ${dir}")
  endif()
  foreach(f ${files})
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      if(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
        set(name "${CMAKE_MATCH_1}")
        set(re "${quoted}")
      elseif(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
        set(name "${CMAKE_MATCH_1}")
        set(re "${angle}")
      else()
        set(name "${line}")
        set(re "^$")
      endif()
      if(NOT name MATCHES "${re}")
        get_filename_component(base "${f}" NAME)
        set(sb_bad "${sb_bad}\n  ${base}: ${line}" PARENT_SCOPE)
        set(sb_bad "${sb_bad}\n  ${base}: ${line}")
      endif()
    endforeach()
  endforeach()
endfunction()

sb_check("${SB_VULKAN_DIR}" "*.cpp;*.hpp;*.h" "${sb_vulkan_quoted}" "${sb_vulkan_angle}")
sb_check("${SB_SPIRV_DIR}" "*.h;*.glsl;*.vert;*.geom;*.frag" "${sb_spirv_quoted}" "${sb_spirv_angle}")
if(sb_bad)
  message(FATAL_ERROR "includes that pipelines/vulkan/README.md or spirv/README.md do not allow:${sb_bad}")
endif()
message(STATUS "pipelines/vulkan and spirv/ include only what their READMEs allow")
