// pipelines/vulkan/vk_renderer.cpp: one interpolant, one scene, one image size.
//
// Everything is made once in the constructor: buffers, targets, the pipeline, and the
// frame's command buffer, which draw() resubmits unchanged (issue 3: nothing per frame).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "shared.h"
#include "stages.h"
#include "vk_check.hpp"
#include "vk_context.hpp"
#include "vk_shaders.hpp"

namespace sb::vk {

namespace {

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

struct DrawCall {
    gpu::DrawPush push{};
    uint32_t index_count = 0;
};

constexpr VkFormat kColourFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr uint64_t kFrameTimeoutNs = 300ull * 1000 * 1000 * 1000;

[[noreturn]] void throw_injected(VkResult r, const char *call) {
    throw_vk(r, call, "SB_VK_FAULT (injected)", 0);
}

VkDeviceMemory allocate(Context::State &c, const VkMemoryRequirements &req,
                        VkMemoryPropertyFlags prefer, VkMemoryPropertyFlags require, bool is_image) {
    int type = find_memory_type(c, req.memoryTypeBits, prefer);
    if (type < 0) type = find_memory_type(c, req.memoryTypeBits, require);
    if (type < 0) throw Failure(1, "vulkan: no memory type for a " +
                                       std::string(is_image ? "render target" : "buffer"));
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

// Host-visible buffers throughout: on lavapipe all memory is host memory, and on a GPU
// DEVICE_LOCAL|HOST_VISIBLE is preferred where the device has it.
void create_buffer(Context::State &c, Buffer &b, VkDeviceSize size, VkBufferUsageFlags usage,
                   bool readback) {
    b.size = size < 16 ? 16 : size;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = b.size;
    bi.usage = usage;
    VK_CHECK(vkCreateBuffer(c.device, &bi, nullptr, &b.buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(c.device, b.buffer, &req);
    VkMemoryPropertyFlags require = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryPropertyFlags prefer = require | (readback ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT
                                                       : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    b.memory = allocate(c, req, prefer, require, false);
    VK_CHECK(vkBindBufferMemory(c.device, b.buffer, b.memory, 0));
    VK_CHECK(vkMapMemory(c.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
}

void destroy_buffer(VkDevice d, Buffer &b) {
    if (b.buffer) vkDestroyBuffer(d, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(d, b.memory, nullptr); // unmaps implicitly
    b = {};
}

void create_image(Context::State &c, Image &img, int w, int h, VkFormat format,
                  VkImageUsageFlags usage, VkImageAspectFlags aspect) {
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

VkShaderModule make_module(VkDevice d, const SpirvModule &m) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = m.size_bytes;
    ci.pCode = m.words;
    VkShaderModule mod = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(d, &ci, nullptr, &mod));
    return mod;
}

// Object -> Vulkan clip for one mesh, and the eye-space normal matrix (SPEC §1).
void mesh_matrices(const sb_scene &scene, const sb_mesh &mesh, int width, int height,
                   double k_ext, size_t mesh_index, gpu::DrawPush &push) {
    double to_clip[16], mv[16], mvp[16];
    if (scene.camera.kind == SB_CAMERA_SCREEN) {
        // Window pixels (y down) and depth in [0,1] -> GL clip, which the viewport below
        // maps back: x_w = (x_ndc + 1) W/2, y_w = (1 - y_ndc) H/2, z_w = (z_ndc + 1)/2.
        sb_mat_identity(to_clip);
        to_clip[0] = 2.0 / width;
        to_clip[12] = -1.0;
        to_clip[5] = -2.0 / height;
        to_clip[13] = 1.0;
        to_clip[10] = 2.0;
        to_clip[14] = -1.0;
        std::memcpy(mv, mesh.model, sizeof mv); // view is the identity
    } else {
        std::memcpy(to_clip, scene.camera.proj, sizeof to_clip);
        sb_mat_mul(mv, scene.camera.view, mesh.model);
    }
    sb_mat_mul(mvp, to_clip, mv);
    // GL clip z in [-w, w] -> Vulkan's [0, w]: z' = (z + w)/2, folded into the matrix in
    // double. The near plane z = -w stays the clip plane z' = 0.
    // Clip x, y scaled by 1/K for the extended viewport (K a power of two, so exact).
    for (int col = 0; col < 4; ++col) {
        mvp[col * 4 + 2] = 0.5 * (mvp[col * 4 + 2] + mvp[col * 4 + 3]);
        mvp[col * 4 + 0] /= k_ext;
        mvp[col * 4 + 1] /= k_ext;
    }
    for (int i = 0; i < 16; ++i) push.mvp[i] = float(mvp[i]);
    double n3[9];
    if (sb_mat_normal(n3, mv) != 0)
        throw Failure(2, "vulkan: mesh " + std::to_string(mesh_index) +
                             " has a singular model-view matrix");
    for (int col = 0; col < 3; ++col) {
        for (int r = 0; r < 3; ++r) push.normal[col * 4 + r] = float(n3[col * 3 + r]);
        push.normal[col * 4 + 3] = 0.0f;
    }
}

// True when some triangle has two vertex normals more than 90 degrees apart (in eye space).
// Otherwise every pair has n_i.n_j >= 0, so |sum b_i n_i|^2 >= sum b_i^2 >= 1/3 and the
// Phong rule (|n| < 1e-6) cannot trigger: the exact fallback is left out (shared.h).
bool may_need_phong_rule(const sb_mesh &mesh, const float normal3[12]) {
    std::vector<float> eye(3 * mesh.vertex_count);
    for (size_t v = 0; v < mesh.vertex_count; ++v) {
        const double *n = mesh.normals + 3 * v;
        for (int r = 0; r < 3; ++r)
            eye[3 * v + r] = float(normal3[r] * n[0] + normal3[4 + r] * n[1] + normal3[8 + r] * n[2]);
    }
    auto dot = [&](uint32_t a, uint32_t b) {
        return eye[3 * a] * eye[3 * b] + eye[3 * a + 1] * eye[3 * b + 1] + eye[3 * a + 2] * eye[3 * b + 2];
    };
    for (size_t t = 0; t < mesh.triangle_count; ++t) {
        const uint32_t *ix = mesh.indices + 3 * t;
        if (dot(ix[0], ix[1]) < 0 || dot(ix[1], ix[2]) < 0 || dot(ix[0], ix[2]) < 0) return true;
    }
    return false;
}

} // namespace

const char *pipeline_name(Pipeline p) {
    switch (p) {
    case Pipeline::gouraud: return "gouraud";
    case Pipeline::phong: return "phong";
    case Pipeline::ea: return "ea";
    case Pipeline::bare: return "bare";
    }
    return "?";
}

struct Renderer::State {
    Context::State &c;
    Pipeline pipeline;
    int width, height;
    bool want_normals;
    size_t triangles = 0;
    bool drawn = false;
    bool timestamps = false;
    bool exact_fallback = false; // SB_SPEC_EXACT_FALLBACK
    double k_ext = 1.0;          // viewport extension, see make_pipeline()
    Buffer vertices, indices, frame, read_colour, read_normal;
    Image colour, normal, depth;
    VkRenderPass render_pass = VK_NULL_HANDLE;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pso = VK_NULL_HANDLE;
    VkQueryPool queries = VK_NULL_HANDLE;
    VkCommandBuffer cmd_frame = VK_NULL_HANDLE, cmd_read = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    std::vector<DrawCall> draws;

    State(Context::State &ctx, Pipeline p, int w, int h, bool n)
        : c(ctx), pipeline(p), width(w), height(h), want_normals(n) {}
    ~State() {
        VkDevice d = c.device;
        if (!c.lost) vkDeviceWaitIdle(d);
        if (fence) vkDestroyFence(d, fence, nullptr);
        VkCommandBuffer cmds[] = {cmd_frame, cmd_read};
        for (VkCommandBuffer cb : cmds)
            if (cb) vkFreeCommandBuffers(d, c.pool, 1, &cb);
        if (queries) vkDestroyQueryPool(d, queries, nullptr);
        if (pso) vkDestroyPipeline(d, pso, nullptr);
        if (layout) vkDestroyPipelineLayout(d, layout, nullptr);
        if (descriptor_pool) vkDestroyDescriptorPool(d, descriptor_pool, nullptr);
        if (set_layout) vkDestroyDescriptorSetLayout(d, set_layout, nullptr);
        if (framebuffer) vkDestroyFramebuffer(d, framebuffer, nullptr);
        if (render_pass) vkDestroyRenderPass(d, render_pass, nullptr);
        for (Image *img : {&colour, &normal, &depth}) destroy_image(d, *img);
        for (Buffer *b : {&vertices, &indices, &frame, &read_colour, &read_normal}) destroy_buffer(d, *b);
    }

    void check_size();
    void upload(const sb_scene &scene);
    void make_targets();
    void make_pipeline(const sb_scene &scene);
    void record();
    void submit_and_wait(VkCommandBuffer cb, const char *what);
};

void Renderer::State::check_size() {
    const VkPhysicalDeviceLimits &l = c.props.limits;
    uint32_t max_w = std::min({l.maxImageDimension2D, l.maxFramebufferWidth, l.maxViewportDimensions[0]});
    uint32_t max_h = std::min({l.maxImageDimension2D, l.maxFramebufferHeight, l.maxViewportDimensions[1]});
    std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1)
        throw Failure(2, "vulkan: image size " + size + " must be at least 1x1");
    if (uint32_t(width) > max_w || uint32_t(height) > max_h)
        throw Failure(2, "vulkan: image " + size + " exceeds the device limit of " +
                             std::to_string(max_w) + "x" + std::to_string(max_h) + " (" +
                             c.info.name + ")");
    VkImageFormatProperties fp{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        c.physical, kColourFormat, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, 0, &fp);
    if (r == VK_ERROR_FORMAT_NOT_SUPPORTED)
        throw Failure(1, "vulkan: R32G32B32A32_SFLOAT render targets are not supported");
    VK_CHECK(r);
    VkDeviceSize bytes = VkDeviceSize(width) * VkDeviceSize(height) * 16;
    if (uint32_t(width) > fp.maxExtent.width || uint32_t(height) > fp.maxExtent.height ||
        bytes > fp.maxResourceSize)
        throw Failure(2, "vulkan: a " + size + " R32G32B32A32_SFLOAT target (" +
                             std::to_string(bytes >> 20) + " MiB) exceeds the device limits (" +
                             std::to_string(fp.maxExtent.width) + "x" +
                             std::to_string(fp.maxExtent.height) + ", " +
                             std::to_string(fp.maxResourceSize >> 20) + " MiB)");
}

void Renderer::State::upload(const sb_scene &scene) {
    size_t nv = 0, ni = 0;
    for (size_t m = 0; m < scene.mesh_count; ++m) {
        nv += scene.meshes[m].vertex_count;
        ni += 3 * scene.meshes[m].triangle_count;
    }
    if (nv > size_t(INT32_MAX) || ni > size_t(UINT32_MAX))
        throw Failure(2, "vulkan: the scene has too many vertices or triangles for 32-bit indices");
    // The viewport extension K: the largest power of two up to 64 whose K*W x K*H viewport,
    // centred on the image, the device allows (see make_pipeline()).
    const VkPhysicalDeviceLimits &l = c.props.limits;
    for (double k = 64; k > 1; k /= 2) {
        double vw = k * width, vh = k * height;
        if (vw <= l.maxViewportDimensions[0] && vh <= l.maxViewportDimensions[1] &&
            (1 - k) * width / 2 >= l.viewportBoundsRange[0] && (1 + k) * width / 2 <= l.viewportBoundsRange[1] &&
            (1 - k) * height / 2 >= l.viewportBoundsRange[0] && (1 + k) * height / 2 <= l.viewportBoundsRange[1]) {
            k_ext = k;
            break;
        }
    }
    create_buffer(c, vertices, nv * SB_VERTEX_FLOATS * sizeof(float),
                  VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
    create_buffer(c, indices, ni * sizeof(uint32_t),
                  VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
    create_buffer(c, frame, sizeof(gpu::Frame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, false);

    // All meshes in one vertex and one index buffer, one draw each, in file order (SPEC §1:
    // the first of two equal-depth fragments stays).
    float *v = static_cast<float *>(vertices.mapped);
    uint32_t *ix = static_cast<uint32_t *>(indices.mapped);
    size_t v_at = 0, i_at = 0;
    for (size_t m = 0; m < scene.mesh_count; ++m) {
        const sb_mesh &mesh = scene.meshes[m];
        for (size_t k = 0; k < mesh.vertex_count; ++k)
            for (int j = 0; j < 3; ++j) {
                v[(v_at + k) * SB_VERTEX_FLOATS + j] = float(mesh.positions[3 * k + j]);
                v[(v_at + k) * SB_VERTEX_FLOATS + 3 + j] = float(mesh.normals[3 * k + j]);
            }
        std::memcpy(ix + i_at, mesh.indices, 3 * mesh.triangle_count * sizeof(uint32_t));
        DrawCall dc;
        mesh_matrices(scene, mesh, width, height, k_ext, m, dc.push);
        if (!exact_fallback && (pipeline == Pipeline::gouraud || pipeline == Pipeline::phong))
            exact_fallback = may_need_phong_rule(mesh, dc.push.normal);
        dc.push.first_index = int32_t(i_at);
        dc.push.vertex_offset = int32_t(v_at);
        dc.index_count = uint32_t(3 * mesh.triangle_count);
        if (dc.index_count) draws.push_back(dc);
        v_at += mesh.vertex_count;
        i_at += 3 * mesh.triangle_count;
        triangles += mesh.triangle_count;
    }

    gpu::Frame f{};
    for (int j = 0; j < 3; ++j) {
        f.light[j] = float(scene.light_eye[j]);
        f.half_vec[j] = float(scene.half_eye[j]);
    }
    f.material[0] = float(scene.material.ka);
    f.material[1] = float(scene.material.kd);
    f.material[2] = float(scene.material.ks);
    f.material[3] = float(scene.material.shininess);
    f.viewport[0] = float(width);
    f.viewport[1] = float(height);
    f.viewport[2] = float(k_ext);
    std::memcpy(frame.mapped, &f, sizeof f);
}

void Renderer::State::make_targets() {
    const VkImageUsageFlags colour_usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    create_image(c, colour, width, height, kColourFormat, colour_usage, VK_IMAGE_ASPECT_COLOR_BIT);
    if (want_normals)
        create_image(c, normal, width, height, kColourFormat, colour_usage, VK_IMAGE_ASPECT_COLOR_BIT);
    create_image(c, depth, width, height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                 VK_IMAGE_ASPECT_DEPTH_BIT);
    VkDeviceSize bytes = VkDeviceSize(width) * VkDeviceSize(height) * 16;
    create_buffer(c, read_colour, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    if (want_normals) create_buffer(c, read_normal, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

    // Colour targets are cleared to 0 (alpha = coverage), depth to 1.0 (SPEC §1), and left
    // in TRANSFER_SRC for the readback.
    VkAttachmentDescription att[3]{};
    uint32_t n_colour = want_normals ? 2 : 1;
    for (uint32_t i = 0; i < n_colour; ++i) {
        att[i].format = kColourFormat;
        att[i].samples = VK_SAMPLE_COUNT_1_BIT;
        att[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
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
    da.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    da.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    da.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    da.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    da.finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    VkAttachmentReference colour_refs[2] = {{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
                                            {1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL}};
    VkAttachmentReference depth_ref{n_colour, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = n_colour;
    sub.pColorAttachments = colour_refs;
    sub.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency deps[2]{};
    // The previous frame's readback and depth writes before this frame's clears.
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                           VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                           VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    // This frame's colour writes before the readback copy.
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = n_colour + 1;
    rpi.pAttachments = att;
    rpi.subpassCount = 1;
    rpi.pSubpasses = &sub;
    rpi.dependencyCount = 2;
    rpi.pDependencies = deps;
    VK_CHECK(vkCreateRenderPass(c.device, &rpi, nullptr, &render_pass));

    VkImageView views[3] = {colour.view, want_normals ? normal.view : depth.view, depth.view};
    VkFramebufferCreateInfo fbi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fbi.renderPass = render_pass;
    fbi.attachmentCount = n_colour + 1;
    fbi.pAttachments = views;
    fbi.width = uint32_t(width);
    fbi.height = uint32_t(height);
    fbi.layers = 1;
    VK_CHECK(vkCreateFramebuffer(c.device, &fbi, nullptr, &framebuffer));
}

void Renderer::State::make_pipeline(const sb_scene &scene) {
    const VkShaderStageFlags stages =
        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    VkDescriptorSetLayoutBinding b[3]{};
    b[0] = {SB_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, stages, nullptr};
    b[1] = {SB_BINDING_INDICES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr};
    b[2] = {SB_BINDING_VERTICES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr};
    VkDescriptorSetLayoutCreateInfo sli{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sli.bindingCount = 3;
    sli.pBindings = b;
    VK_CHECK(vkCreateDescriptorSetLayout(c.device, &sli, nullptr, &set_layout));
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 2;
    dpi.pPoolSizes = sizes;
    VK_CHECK(vkCreateDescriptorPool(c.device, &dpi, nullptr, &descriptor_pool));
    VkDescriptorSetAllocateInfo dsa{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dsa.descriptorPool = descriptor_pool;
    dsa.descriptorSetCount = 1;
    dsa.pSetLayouts = &set_layout;
    VK_CHECK(vkAllocateDescriptorSets(c.device, &dsa, &set));
    VkDescriptorBufferInfo infos[3] = {{frame.buffer, 0, VK_WHOLE_SIZE},
                                       {indices.buffer, 0, VK_WHOLE_SIZE},
                                       {vertices.buffer, 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet writes[3]{};
    for (uint32_t i = 0; i < 3; ++i) {
        writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[i].dstSet = set;
        writes[i].dstBinding = b[i].binding;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = b[i].descriptorType;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(c.device, 3, writes, 0, nullptr);

    VkPushConstantRange pcr{stages, 0, sizeof(gpu::DrawPush)};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &pcr;
    VK_CHECK(vkCreatePipelineLayout(c.device, &pli, nullptr, &layout));

    // SPEC §2: a lighting term whose coefficient is 0 is compiled out.
    VkBool32 spec_values[4] = {scene.material.ka != 0.0, scene.material.kd != 0.0,
                               scene.material.ks != 0.0, exact_fallback};
    VkSpecializationMapEntry entries[4] = {{SB_SPEC_HAS_KA, 0, sizeof(VkBool32)},
                                           {SB_SPEC_HAS_KD, 4, sizeof(VkBool32)},
                                           {SB_SPEC_HAS_KS, 8, sizeof(VkBool32)},
                                           {SB_SPEC_EXACT_FALLBACK, 12, sizeof(VkBool32)}};
    VkSpecializationInfo spec{4, entries, sizeof spec_values, spec_values};

    PipelineShaders sh = shaders_for(pipeline, want_normals);
    VkShaderModule modules[3] = {};
    VkPipelineShaderStageCreateInfo st[3]{};
    uint32_t n_stages = 0;
    struct { const SpirvModule *m; VkShaderStageFlagBits stage; } list[3] = {
        {&sh.vert, VK_SHADER_STAGE_VERTEX_BIT},
        {&sh.geom, VK_SHADER_STAGE_GEOMETRY_BIT},
        {&sh.frag, VK_SHADER_STAGE_FRAGMENT_BIT}};
    VkResult result = VK_SUCCESS;
    try {
        for (auto &e : list) {
            if (!e.m->words) continue;
            modules[n_stages] = make_module(c.device, *e.m);
            st[n_stages].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            st[n_stages].stage = e.stage;
            st[n_stages].module = modules[n_stages];
            st[n_stages].pName = "main";
            st[n_stages].pSpecializationInfo = &spec;
            ++n_stages;
        }

        VkVertexInputBindingDescription vb{0, SB_VERTEX_FLOATS * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX};
        VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                   {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
        VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &vb;
        vi.vertexAttributeDescriptionCount = 2;
        vi.pVertexAttributeDescriptions = va;
        VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        // The upright image (SPEC §1) by a negative viewport height: y_w = (1 - y_ndc) H/2,
        // row 0 on top, so the rasterizer's top-left rule is the SPEC's, in y-down window
        // coordinates. Never by flipping pixels after readback.
        //
        // The viewport is also K times the image, centred on it, with clip x, y scaled by
        // 1/K (mesh_matrices()), and the scissor is the image: the same window coordinates
        // bit for bit (K is a power of two), but lavapipe's clipper no longer clips at the
        // image border. That avoids its re-snapped border pixels (SPEC §1) and the NaN
        // attributes it makes for triangles clipped at an image corner (fallback.glsl).
        const float k = float(k_ext), w = float(width), h = float(height);
        VkViewport viewport{(1.0f - k) * w / 2, (1.0f + k) * h / 2, k * w, -k * h, 0.0f, 1.0f};
        VkRect2D scissor{{0, 0}, {uint32_t(width), uint32_t(height)}};
        VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
        vp.viewportCount = 1;
        vp.pViewports = &viewport;
        vp.scissorCount = 1;
        vp.pScissors = &scissor;
        VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        // Vulkan decides facing from framebuffer (y-down) coordinates after the viewport, so
        // with the flipped viewport COUNTER_CLOCKWISE is CCW in the upright image: front, as
        // in OpenGL (SPEC §1). A mirroring model matrix flips the winding, as it should.
        rs.cullMode = scene.cull == SB_CULL_BACK ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
        ds.depthTestEnable = VK_TRUE;
        ds.depthWriteEnable = VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS;
        VkPipelineColorBlendAttachmentState blend[2]{};
        for (auto &bl : blend)
            bl.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
        VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        cb.attachmentCount = want_normals ? 2 : 1;
        cb.pAttachments = blend;
        VkGraphicsPipelineCreateInfo gpi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
        gpi.stageCount = n_stages;
        gpi.pStages = st;
        gpi.pVertexInputState = &vi;
        gpi.pInputAssemblyState = &ia;
        gpi.pViewportState = &vp;
        gpi.pRasterizationState = &rs;
        gpi.pMultisampleState = &ms;
        gpi.pDepthStencilState = &ds;
        gpi.pColorBlendState = &cb;
        gpi.layout = layout;
        gpi.renderPass = render_pass;
        result = vkCreateGraphicsPipelines(c.device, VK_NULL_HANDLE, 1, &gpi, nullptr, &pso);
    } catch (...) {
        for (VkShaderModule m : modules)
            if (m) vkDestroyShaderModule(c.device, m, nullptr);
        throw;
    }
    for (VkShaderModule m : modules)
        if (m) vkDestroyShaderModule(c.device, m, nullptr);
    VK_CHECK(result);
}

void Renderer::State::record() {
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = c.pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(c.device, &cai, &cmd_frame));
    VK_CHECK(vkAllocateCommandBuffers(c.device, &cai, &cmd_read));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(c.device, &fci, nullptr, &fence));
    timestamps = c.info.timestamp_valid_bits != 0;
    if (timestamps) {
        VkQueryPoolCreateInfo qpi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qpi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qpi.queryCount = 2;
        VK_CHECK(vkCreateQueryPool(c.device, &qpi, nullptr, &queries));
    }

    // The frame: recorded once, resubmitted by every draw().
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    VK_CHECK(vkBeginCommandBuffer(cmd_frame, &bi));
    if (timestamps) {
        vkCmdResetQueryPool(cmd_frame, queries, 0, 2);
        vkCmdWriteTimestamp(cmd_frame, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries, 0);
    }
    VkClearValue clears[3]{};
    uint32_t n_colour = want_normals ? 2 : 1;
    clears[n_colour].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo rpb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rpb.renderPass = render_pass;
    rpb.framebuffer = framebuffer;
    rpb.renderArea = {{0, 0}, {uint32_t(width), uint32_t(height)}};
    rpb.clearValueCount = n_colour + 1;
    rpb.pClearValues = clears;
    vkCmdBeginRenderPass(cmd_frame, &rpb, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cmd_frame, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
    vkCmdBindDescriptorSets(cmd_frame, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
    VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cmd_frame, 0, 1, &vertices.buffer, &zero);
    vkCmdBindIndexBuffer(cmd_frame, indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    for (const DrawCall &dc : draws) {
        vkCmdPushConstants(cmd_frame, layout,
                           VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT |
                               VK_SHADER_STAGE_FRAGMENT_BIT,
                           0, sizeof dc.push, &dc.push);
        vkCmdDrawIndexed(cmd_frame, dc.index_count, 1, uint32_t(dc.push.first_index),
                         dc.push.vertex_offset, 0);
    }
    vkCmdEndRenderPass(cmd_frame);
    if (timestamps) vkCmdWriteTimestamp(cmd_frame, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, 1);
    VK_CHECK(vkEndCommandBuffer(cmd_frame));

    // The readback: targets -> host buffers.
    VK_CHECK(vkBeginCommandBuffer(cmd_read, &bi));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {uint32_t(width), uint32_t(height), 1};
    vkCmdCopyImageToBuffer(cmd_read, colour.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           read_colour.buffer, 1, &region);
    if (want_normals)
        vkCmdCopyImageToBuffer(cmd_read, normal.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               read_normal.buffer, 1, &region);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_read, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &mb, 0, nullptr, 0, nullptr);
    VK_CHECK(vkEndCommandBuffer(cmd_read));
}

void Renderer::State::submit_and_wait(VkCommandBuffer cb, const char *what) {
    if (c.lost) throw Failure(1, std::string("vulkan: ") + what + ": the device was lost earlier");
    VK_CHECK(vkResetFences(c.device, 1, &fence));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    VkResult r = vkQueueSubmit(c.queue, 1, &si, fence);
    if (r == VK_SUCCESS) r = vkWaitForFences(c.device, 1, &fence, VK_TRUE, kFrameTimeoutNs);
    if (r == VK_SUCCESS && c.fault == Fault::device_lost) {
        r = VK_ERROR_DEVICE_LOST; // injected after the real work, as a driver would report it
        c.lost = true;
        throw_injected(r, "vkWaitForFences");
    }
    if (r == VK_ERROR_DEVICE_LOST) c.lost = true;
    if (r == VK_TIMEOUT)
        throw Failure(1, std::string("vulkan: ") + what + " did not finish within 300 s");
    VK_CHECK(r);
}

Renderer::Renderer(Context &ctx, const sb_scene &scene, sb_interp interp, int width, int height,
                   bool want_normals)
    : Renderer(ctx, scene,
               [interp] {
                   switch (interp) {
                   case SB_INTERP_GOURAUD: return Pipeline::gouraud;
                   case SB_INTERP_PHONG: return Pipeline::phong;
                   case SB_INTERP_EA: return Pipeline::ea;
                   default:
                       throw Failure(2, std::string("vulkan: interpolant '") +
                                            (interp < SB_INTERP_COUNT ? sb_interp_name(interp) : "?") +
                                            "' is soft-only (SPEC §3); Vulkan has gouraud, phong, ea");
                   }
               }(),
               width, height, want_normals) {}

Renderer::Renderer(Context &ctx, const sb_scene &scene, Pipeline pipeline, int width, int height,
                   bool want_normals)
    : s_(std::make_unique<State>(ctx.state(), pipeline, width, height, want_normals)) {
    if (s_->c.lost) throw Failure(1, "vulkan: the device was lost earlier");
    s_->check_size();
    s_->upload(scene);
    s_->make_targets();
    s_->make_pipeline(scene);
    s_->record();
}

Renderer::~Renderer() = default;

FrameTiming Renderer::draw() {
    State &s = *s_;
    auto t0 = std::chrono::steady_clock::now();
    s.submit_and_wait(s.cmd_frame, "frame");
    auto t1 = std::chrono::steady_clock::now();
    s.drawn = true;
    FrameTiming out{std::chrono::duration<double, std::milli>(t1 - t0).count(),
                    std::numeric_limits<double>::quiet_NaN()};
    if (s.timestamps) {
        uint64_t ts[2] = {0, 0};
        VK_CHECK(vkGetQueryPoolResults(s.c.device, s.queries, 0, 2, sizeof ts, ts, sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        uint32_t bits = s.c.info.timestamp_valid_bits;
        uint64_t mask = bits >= 64 ? ~0ull : (1ull << bits) - 1;
        uint64_t ticks = (ts[1] - ts[0]) & mask;
        out.gpu_ms = double(ticks) * double(s.c.props.limits.timestampPeriod) * 1e-6;
    }
    return out;
}

void Renderer::read(Readback &out) {
    State &s = *s_;
    if (!s.drawn) draw(); // the targets hold nothing before the first frame
    s.submit_and_wait(s.cmd_read, "readback");
    size_t n = size_t(s.width) * size_t(s.height);
    out.width = s.width;
    out.height = s.height;
    out.shade.assign(n, 0.0f);
    out.covered.assign(n, 0);
    const float *rgba = static_cast<const float *>(s.read_colour.mapped);
    for (size_t i = 0; i < n; ++i)
        if (rgba[4 * i + 3] > 0.5f) {
            out.covered[i] = 1;
            out.shade[i] = rgba[4 * i];
        }
    out.normals.clear();
    if (s.want_normals) {
        out.normals.assign(3 * n, 0.0f);
        const float *nrm = static_cast<const float *>(s.read_normal.mapped);
        for (size_t i = 0; i < n; ++i)
            if (out.covered[i])
                for (int j = 0; j < 3; ++j) out.normals[3 * i + j] = nrm[4 * i + j];
    }
}

size_t Renderer::triangles() const { return s_->triangles; }

} // namespace sb::vk
