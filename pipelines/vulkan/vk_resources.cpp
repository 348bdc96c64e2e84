// pipelines/vulkan/vk_resources.cpp: buffers, images, their memory, and the render targets.
#include "vk_resources.hpp"

#include <algorithm>
#include <string>

#include "vk_check.hpp"

namespace sb::vk {

namespace {

VkDeviceMemory allocate(Context::State &c, const VkMemoryRequirements &req, VkMemoryPropertyFlags prefer,
                        VkMemoryPropertyFlags require, bool is_image) {
    int type = find_memory_type(c, req.memoryTypeBits, prefer);
    if (type < 0) type = find_memory_type(c, req.memoryTypeBits, require);
    if (type < 0)
        throw Failure(1, "vulkan: no memory type for a " + std::string(is_image ? "render target" : "buffer"));
    if (c.fault == (is_image ? Fault::oom_image : Fault::oom_buffer))
        throw_injected(VK_ERROR_OUT_OF_DEVICE_MEMORY,
                       is_image ? "vkAllocateMemory (image)" : "vkAllocateMemory (buffer)");
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = uint32_t(type);
    VkDeviceMemory mem = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateMemory(c.device, &ai, nullptr, &mem));
    return mem;
}

VkDeviceSize target_bytes(int width, int height, uint32_t texel) {
    return VkDeviceSize(width) * VkDeviceSize(height) * texel;
}

const char *format_name(VkFormat f) {
    switch (f) {
    case VK_FORMAT_R32_SFLOAT: return "R32_SFLOAT";
    case VK_FORMAT_R32G32_SFLOAT: return "R32G32_SFLOAT";
    default: return "R32G32B32A32_SFLOAT";
    }
}

} // namespace

VkFormat shade_format(Variant::Target t) {
    switch (t) {
    case Variant::Target::r32f_depth: return VK_FORMAT_R32_SFLOAT;
    case Variant::Target::rg32f: return VK_FORMAT_R32G32_SFLOAT;
    case Variant::Target::rgba32f: break;
    }
    return VK_FORMAT_R32G32B32A32_SFLOAT;
}

uint32_t shade_bytes(Variant::Target t) {
    return t == Variant::Target::r32f_depth ? 4 : t == Variant::Target::rg32f ? 8 : 16;
}

// Host-visible buffers throughout: on lavapipe all memory is host memory, and on a GPU
// DEVICE_LOCAL|HOST_VISIBLE is preferred where the device has it.
void create_buffer(Context::State &c, Buffer &b, VkDeviceSize size, VkBufferUsageFlags usage, bool readback) {
    b.size = size < 16 ? 16 : size;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = b.size;
    bi.usage = usage;
    VK_CHECK(vkCreateBuffer(c.device, &bi, nullptr, &b.buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(c.device, b.buffer, &req);
    VkMemoryPropertyFlags require = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryPropertyFlags prefer =
        require | (readback ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    b.memory = allocate(c, req, prefer, require, false);
    VK_CHECK(vkBindBufferMemory(c.device, b.buffer, b.memory, 0));
    VK_CHECK(vkMapMemory(c.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
}

void destroy_buffer(VkDevice d, Buffer &b) {
    if (b.buffer) vkDestroyBuffer(d, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(d, b.memory, nullptr); // unmaps implicitly
    b = {};
}

void create_image(Context::State &c, Image &img, int w, int h, VkFormat format, VkImageUsageFlags usage,
                  VkImageAspectFlags aspect) {
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = format;
    ii.extent = {uint32_t(w), uint32_t(h), 1};
    ii.mipLevels = 1;
    ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = usage;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(c.device, &ii, nullptr, &img.image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(c.device, img.image, &req);
    img.memory = allocate(c, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0, true);
    VK_CHECK(vkBindImageMemory(c.device, img.image, img.memory, 0));
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(c.device, &vi, nullptr, &img.view));
}

void destroy_image(VkDevice d, Image &img) {
    if (img.view) vkDestroyImageView(d, img.view, nullptr);
    if (img.image) vkDestroyImage(d, img.image, nullptr);
    if (img.memory) vkFreeMemory(d, img.memory, nullptr);
    img = {};
}

VkExtent2D max_target_extent(const VkPhysicalDeviceLimits &l) {
    return {std::min({l.maxImageDimension2D, l.maxFramebufferWidth, l.maxViewportDimensions[0]}),
            std::min({l.maxImageDimension2D, l.maxFramebufferHeight, l.maxViewportDimensions[1]})};
}

void check_target_size(const Context::State &c, int width, int height, Variant::Target kind) {
    const VkExtent2D max = max_target_extent(c.props.limits);
    const uint32_t max_w = max.width, max_h = max.height;
    std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1) throw Failure(2, "vulkan: image size " + size + " must be at least 1x1");
    if (uint32_t(width) > max_w || uint32_t(height) > max_h)
        throw Failure(2, "vulkan: image " + size + " exceeds the device limit of " + std::to_string(max_w) + "x" +
                             std::to_string(max_h) + " (" + c.info.name + ")");
    VkImageFormatProperties fp{};
    VkFormat format = shade_format(kind);
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        c.physical, format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, 0, &fp);
    if (r == VK_ERROR_FORMAT_NOT_SUPPORTED)
        throw Failure(1, std::string("vulkan: ") + format_name(format) + " render targets are not supported");
    VK_CHECK(r);
    VkDeviceSize bytes = target_bytes(width, height, shade_bytes(kind));
    if (uint32_t(width) > fp.maxExtent.width || uint32_t(height) > fp.maxExtent.height || bytes > fp.maxResourceSize)
        throw Failure(2, "vulkan: a " + size + " " + format_name(format) + " target (" + std::to_string(bytes >> 20) +
                             " MiB) exceeds the device limits (" + std::to_string(fp.maxExtent.width) + "x" +
                             std::to_string(fp.maxExtent.height) + ", " + std::to_string(fp.maxResourceSize >> 20) +
                             " MiB)");
}

void create_targets(Context::State &c, Targets &t, int width, int height, int ox, int oy, bool want_normals,
                    Variant::Target kind, bool clear_colour) {
    t.kind = kind;
    const VkImageUsageFlags colour_usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    const VkFormat shade = shade_format(kind);
    const int fw = width + ox, fh = height + oy; // the framebuffer
    create_image(c, t.colour, fw, fh, shade, colour_usage, VK_IMAGE_ASPECT_COLOR_BIT);
    if (want_normals) create_image(c, t.normal, fw, fh, kNormalFormat, colour_usage, VK_IMAGE_ASPECT_COLOR_BIT);
    create_image(c, t.depth, fw, fh, kDepthFormat,
                 VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | (t.depth_read() ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0),
                 VK_IMAGE_ASPECT_DEPTH_BIT);
    create_buffer(c, t.read_colour, target_bytes(width, height, shade_bytes(kind)), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                  true);
    if (want_normals)
        create_buffer(c, t.read_normal, target_bytes(width, height, 16), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    if (t.depth_read())
        create_buffer(c, t.read_depth, target_bytes(width, height, 4), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

    // Depth is cleared to 1.0 (SPEC §1). The shade target is cleared to 0 only where it
    // carries the coverage (RG32F, RGBA32F) or the variant asks; the normal target never
    // (read where covered). What is read back ends in TRANSFER_SRC.
    VkAttachmentDescription att[3]{};
    uint32_t n_colour = want_normals ? 2 : 1;
    for (uint32_t i = 0; i < n_colour; ++i) {
        bool clear = i == 0 && (!t.depth_read() || clear_colour);
        att[i].format = i == 0 ? shade : kNormalFormat;
        att[i].samples = VK_SAMPLE_COUNT_1_BIT;
        att[i].loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        att[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        att[i].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        att[i].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[i].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        att[i].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    }
    VkAttachmentDescription &da = att[n_colour];
    da.format = kDepthFormat;
    da.samples = VK_SAMPLE_COUNT_1_BIT;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = t.depth_read() ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
    da.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    da.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    da.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    da.finalLayout =
        t.depth_read() ? VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL : VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    VkAttachmentReference colour_refs[2] = {{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
                                            {1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL}};
    VkAttachmentReference depth_ref{n_colour, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = n_colour;
    sub.pColorAttachments = colour_refs;
    sub.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency deps[2]{};
    // The previous frame's readback and depth writes before this frame's clears and writes.
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                           VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    // This frame's colour and depth writes before the readback copy.
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = n_colour + 1;
    rpi.pAttachments = att;
    rpi.subpassCount = 1;
    rpi.pSubpasses = &sub;
    rpi.dependencyCount = 2;
    rpi.pDependencies = deps;
    VK_CHECK(vkCreateRenderPass(c.device, &rpi, nullptr, &t.render_pass));

    VkImageView views[3] = {t.colour.view, want_normals ? t.normal.view : t.depth.view, t.depth.view};
    VkFramebufferCreateInfo fbi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fbi.renderPass = t.render_pass;
    fbi.attachmentCount = n_colour + 1;
    fbi.pAttachments = views;
    fbi.width = uint32_t(fw);
    fbi.height = uint32_t(fh);
    fbi.layers = 1;
    VK_CHECK(vkCreateFramebuffer(c.device, &fbi, nullptr, &t.framebuffer));
}

void destroy_targets(VkDevice d, Targets &t) {
    if (t.framebuffer) vkDestroyFramebuffer(d, t.framebuffer, nullptr);
    if (t.render_pass) vkDestroyRenderPass(d, t.render_pass, nullptr);
    for (Image *img : {&t.colour, &t.normal, &t.depth}) destroy_image(d, *img);
    for (Buffer *b : {&t.read_colour, &t.read_normal, &t.read_depth}) destroy_buffer(d, *b);
}

} // namespace sb::vk
