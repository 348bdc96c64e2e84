// pipelines/vulkan/vk_resources.hpp: buffers, images and their memory, and the frame's
// render targets (internal to the backend).
//
// Plain structs of Vulkan handles, each with a create and a matching destroy. A create
// stores every handle as soon as it exists, so a destroy after a create that threw (out
// of memory, an injected fault) frees exactly what was made.
#pragma once

#include <vulkan/vulkan.h>

#include "vk_context.hpp"
#include "vk_backend.hpp"

namespace sb::vk {

constexpr VkFormat kNormalFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
// The shade target's format and bytes per pixel for a Variant::Target.
VkFormat shade_format(Variant::Target t);
uint32_t shade_bytes(Variant::Target t);

// A buffer in host-visible, coherent memory, mapped for its whole life.
struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void *mapped = nullptr;
    VkDeviceSize size = 0;
};

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
};

// readback: prefer HOST_CACHED memory (the host reads it), else DEVICE_LOCAL.
void create_buffer(Context::State &c, Buffer &b, VkDeviceSize size, VkBufferUsageFlags usage, bool readback);
void destroy_buffer(VkDevice d, Buffer &b);
void create_image(Context::State &c, Image &img, int w, int h, VkFormat format, VkImageUsageFlags usage,
                  VkImageAspectFlags aspect);
void destroy_image(VkDevice d, Image &img);

// What a frame renders into and is read back from. By default (Variant::Target::r32f_depth)
// an R32F shade target and D32 depth, whose value < 1.0 is the coverage (the depth test is
// LESS against 1.0, SPEC §1): only the depth is cleared, and both are read back. The other
// targets (RG32F shade and coverage, RGBA32F shade and coverage in alpha) are cleared to 0
// and read alone. With `normals`, an RGBA32F target for the normal (not cleared: read
// where covered). The render pass leaves what is read back in TRANSFER_SRC; one host
// buffer per target read.
struct Targets {
    Variant::Target kind = Variant::Target::r32f_depth;
    Image colour, normal, depth;
    Buffer read_colour, read_normal, read_depth;
    VkRenderPass render_pass = VK_NULL_HANDLE;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    bool depth_read() const { return kind == Variant::Target::r32f_depth; }
};

// The largest render target the device takes: image, framebuffer and viewport limits.
VkExtent2D max_target_extent(const VkPhysicalDeviceLimits &l);
// Throws Failure(2) for an image the device cannot render (SPEC §5: bad input).
void check_target_size(const Context::State &c, int width, int height, Variant::Target kind);
// The attachments are the image plus the margin (ox, oy) of fb_origin() (vk_pipeline.hpp);
// the read buffers hold the image only.
void create_targets(Context::State &c, Targets &t, int width, int height, int ox, int oy, bool normals,
                    Variant::Target kind, bool clear_colour);
void destroy_targets(VkDevice d, Targets &t);

} // namespace sb::vk
