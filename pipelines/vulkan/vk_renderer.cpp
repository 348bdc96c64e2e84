// pipelines/vulkan/vk_renderer.cpp: one interpolant, one scene, one image size: the frame.
//
// Everything is made once in the constructor: buffers, targets, the pipeline, and the
// frame's command buffer, which draw() resubmits unchanged (issue 3). What runs per frame
// besides it is the host transform into the position stream (issue 17), as the soft path
// transforms every frame.
// This file records, submits, times and reads back; the objects it uses are made by
// vk_resources.cpp (buffers, images, targets), vk_pipeline.cpp (descriptors, pipeline) and
// vk_scene.cpp (matrices, packed meshes, the frame block).
#include <chrono>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "vk_check.hpp"
#include "vk_context.hpp"
#include "vk_pipeline.hpp"
#include "vk_resources.hpp"
#include "vk_scene.hpp"
#include "vk_timestamps.hpp"

namespace sb::vk {

namespace {

constexpr uint64_t kFrameTimeoutNs = 300ull * 1000 * 1000 * 1000;

} // namespace

struct Renderer::State {
    Context::State &c;
    Pipeline pipeline;
    int width, height;
    bool want_normals;
    Variant variant;
    bool drawn = false;
    bool timestamps = false;
    bool exact_fallback = false; // the SB_EXACT_FALLBACK fragment shader
    SceneGeometry geo;
    // The vertex streams: positions (rewritten by every frame's host transform) and normals
    // in two buffers, or both in `positions` (Variant::interleaved). `indices` is the u32
    // list the fallback reads; `draw_indices` a u16 copy (Variant::Indices::u16).
    Buffer positions, normals, indices, draw_indices, clipped, frame;
    size_t pos_stride = SB_POSITION_FLOATS, nrm_stride = SB_NORMAL_FLOATS, nrm_offset = 0;
    bool soup = false, u16 = false; // Variant::Indices::none, ::u16
    std::vector<float> scratch;     // soup: the stream before it is gathered per corner
    Targets targets;
    PipelineObjects po;
    VkQueryPool queries = VK_NULL_HANDLE;
    VkCommandBuffer cmd_frame = VK_NULL_HANDLE, cmd_read = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;

    State(Context::State &ctx, Pipeline p, int w, int h, bool n, const Variant &v)
        : c(ctx), pipeline(p), width(w), height(h), want_normals(n), variant(v) {}
    ~State() {
        VkDevice d = c.device;
        if (!c.lost) vkDeviceWaitIdle(d);
        if (fence) vkDestroyFence(d, fence, nullptr);
        VkCommandBuffer cmds[] = {cmd_frame, cmd_read};
        for (VkCommandBuffer cb : cmds)
            if (cb) vkFreeCommandBuffers(d, c.pool, 1, &cb);
        if (queries) vkDestroyQueryPool(d, queries, nullptr);
        destroy_pipeline_objects(d, po);
        destroy_targets(d, targets);
        for (Buffer *b : {&positions, &normals, &indices, &draw_indices, &clipped, &frame}) destroy_buffer(d, *b);
    }

    void upload(const sb_scene &scene);
    void write_positions_now();
    void make_pipeline(const sb_scene &scene);
    void record();
    void submit_and_wait(VkCommandBuffer cb, const char *what);
};

void Renderer::State::upload(const sb_scene &scene) {
    Viewport vp = make_viewport(c.props.limits, width, height, variant.guard_band);
    geo = build_geometry(scene, width, height, vp, variant.host_transform);
    using M = Variant::FbMargin;
    if (variant.fb_margin == M::always || (variant.fb_margin == M::automatic && geo.far_corner))
        place_image(geo.vp, fb_origin(c.props.limits, width, height));
    soup = variant.indices == Variant::Indices::none;
    u16 = variant.indices == Variant::Indices::u16 && geo.stream_vertices <= 65535;
    size_t n = soup ? geo.indices.size() : geo.stream_vertices;
    const VkBufferUsageFlags vertex_usage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (variant.interleaved) {
        pos_stride = nrm_stride = SB_POSITION_FLOATS + SB_NORMAL_FLOATS;
        nrm_offset = SB_POSITION_FLOATS;
        create_buffer(c, positions, n * pos_stride * sizeof(float), vertex_usage, false);
    } else {
        create_buffer(c, positions, n * SB_POSITION_FLOATS * sizeof(float), vertex_usage, false);
        create_buffer(c, normals, n * SB_NORMAL_FLOATS * sizeof(float), vertex_usage, false);
    }
    float *nrm = static_cast<float *>((variant.interleaved ? positions : normals).mapped) + nrm_offset;
    size_t ni = geo.indices.size();
    create_buffer(c, indices, ni * sizeof(uint32_t),
                  VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
    uint32_t *ix = static_cast<uint32_t *>(indices.mapped);
    if (soup) { // corner i is stream vertex indices[i]; the fallback reads the identity
        std::vector<float> n3(geo.stream_vertices * SB_NORMAL_FLOATS);
        write_normals(geo, n3.data(), SB_NORMAL_FLOATS);
        for (size_t i = 0; i < ni; ++i) {
            std::memcpy(nrm + i * nrm_stride, &n3[size_t(geo.indices[i]) * SB_NORMAL_FLOATS], 3 * sizeof(float));
            ix[i] = uint32_t(i);
        }
        scratch.resize(geo.stream_vertices * SB_POSITION_FLOATS);
    } else {
        write_normals(geo, nrm, nrm_stride);
        std::memcpy(ix, geo.indices.data(), ni * sizeof(uint32_t));
        if (u16) {
            create_buffer(c, draw_indices, ni * sizeof(uint16_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, false);
            uint16_t *ix16 = static_cast<uint16_t *>(draw_indices.mapped);
            for (size_t i = 0; i < ni; ++i) ix16[i] = uint16_t(geo.indices[i]);
        }
    }
    create_buffer(c, clipped, geo.clipped.size() * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
    std::memcpy(clipped.mapped, geo.clipped.data(), geo.clipped.size() * sizeof(uint32_t));
    write_positions_now(); // option B's only write; the host transform's first
    create_buffer(c, frame, sizeof(gpu::Frame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, false);
    gpu::Frame f = frame_block(scene, vp);
    std::memcpy(frame.mapped, &f, sizeof f);
    // Only gouraud.frag and phong.frag include fallback.glsl; gouraud's shade never needs
    // the Phong rule, only its normal output does (SPEC §5).
    bool rule = pipeline == Pipeline::phong || (pipeline == Pipeline::gouraud && want_normals);
    bool has_fallback = pipeline == Pipeline::phong || pipeline == Pipeline::gouraud;
    exact_fallback = has_fallback && ((rule && geo.phong_rule) || geo.beyond_viewport || variant.force_exact_fallback);
}

// The host transform (vk_scene.cpp), into the mapped position stream.
void Renderer::State::write_positions_now() {
    float *dst = static_cast<float *>(positions.mapped);
    if (!soup) {
        write_positions(geo, dst, pos_stride);
        return;
    }
    write_positions(geo, scratch.data(), SB_POSITION_FLOATS);
    const std::vector<uint32_t> &ix = geo.indices;
    for (size_t i = 0; i < ix.size(); ++i)
        std::memcpy(dst + i * pos_stride, &scratch[size_t(ix[i]) * SB_POSITION_FLOATS],
                    SB_POSITION_FLOATS * sizeof(float));
}

void Renderer::State::make_pipeline(const sb_scene &scene) {
    create_layout(c.device, po, frame.buffer, indices.buffer, positions.buffer,
                  variant.interleaved ? positions.buffer : normals.buffer, clipped.buffer);
    PipelineDesc desc;
    desc.pipeline = pipeline;
    desc.normals = want_normals;
    desc.width = width;
    desc.height = height;
    desc.viewport = geo.vp;
    desc.cull = scene.cull;
    desc.interleaved = variant.interleaved;
    desc.has_ka = scene.material.ka != 0.0;
    desc.has_kd = scene.material.kd != 0.0;
    desc.has_ks = scene.material.ks != 0.0;
    desc.exact_fallback = exact_fallback;
    desc.host_transform = variant.host_transform;
    desc.primid_route = variant.primid_route && pipeline == Pipeline::taylor && !want_normals;
    create_pipeline(c.device, po, desc, targets.render_pass);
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
    timestamps = c.info.timestamp_valid_bits != 0 && variant.timestamps;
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
    rpb.renderPass = targets.render_pass;
    rpb.framebuffer = targets.framebuffer;
    rpb.renderArea = {{geo.vp.ox, geo.vp.oy}, {uint32_t(width), uint32_t(height)}};
    rpb.clearValueCount = n_colour + 1;
    rpb.pClearValues = clears;
    vkCmdBeginRenderPass(cmd_frame, &rpb, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cmd_frame, VK_PIPELINE_BIND_POINT_GRAPHICS, po.pso);
    vkCmdBindDescriptorSets(cmd_frame, VK_PIPELINE_BIND_POINT_GRAPHICS, po.layout, 0, 1, &po.set, 0, nullptr);
    VkBuffer streams[2] = {positions.buffer, normals.buffer};
    VkDeviceSize offsets[2] = {0, 0};
    vkCmdBindVertexBuffers(cmd_frame, 0, variant.interleaved ? 1 : 2, streams, offsets);
    if (!soup)
        vkCmdBindIndexBuffer(cmd_frame, u16 ? draw_indices.buffer : indices.buffer, 0,
                             u16 ? VK_INDEX_TYPE_UINT16 : VK_INDEX_TYPE_UINT32);
    for (const DrawCall &dc : geo.draws) {
        vkCmdPushConstants(cmd_frame, po.layout, kShaderStages, 0, sizeof dc.push, &dc.push);
        if (soup) vkCmdDraw(cmd_frame, dc.index_count, 1, dc.first_index, 0);
        else vkCmdDrawIndexed(cmd_frame, dc.index_count, 1, dc.first_index, 0, 0);
    }
    vkCmdEndRenderPass(cmd_frame);
    if (timestamps) vkCmdWriteTimestamp(cmd_frame, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, 1);
    VK_CHECK(vkEndCommandBuffer(cmd_frame));

    // The readback: targets -> host buffers.
    VK_CHECK(vkBeginCommandBuffer(cmd_read, &bi));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageOffset = {geo.vp.ox, geo.vp.oy, 0};
    region.imageExtent = {uint32_t(width), uint32_t(height), 1};
    vkCmdCopyImageToBuffer(cmd_read, targets.colour.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           targets.read_colour.buffer, 1, &region);
    if (want_normals)
        vkCmdCopyImageToBuffer(cmd_read, targets.normal.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               targets.read_normal.buffer, 1, &region);
    if (targets.depth_read()) {
        VkBufferImageCopy dr = region;
        dr.imageSubresource.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
        vkCmdCopyImageToBuffer(cmd_read, targets.depth.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               targets.read_depth.buffer, 1, &dr);
    }
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_read, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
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
    if (r == VK_TIMEOUT) throw Failure(1, std::string("vulkan: ") + what + " did not finish within 300 s");
    VK_CHECK(r);
}

Renderer::Renderer(Context &ctx, const sb_scene &scene, sb_interp interp, int width, int height, bool want_normals)
    : Renderer(
          ctx, scene,
          [interp] {
              switch (interp) {
              case SB_INTERP_GOURAUD: return Pipeline::gouraud;
              case SB_INTERP_PHONG: return Pipeline::phong;
              case SB_INTERP_EA: return Pipeline::ea;
              case SB_INTERP_TAYLOR: return Pipeline::taylor;
              case SB_INTERP_QUADRATIC: return Pipeline::quadratic;
              default:
                  throw Failure(2, std::string("vulkan: interpolant '") +
                                       (interp < SB_INTERP_COUNT ? sb_interp_name(interp) : "?") +
                                       "' is soft-only (SPEC §3); Vulkan has gouraud, phong, ea, taylor, quadratic");
              }
          }(),
          width, height, want_normals) {}

Renderer::Renderer(Context &ctx, const sb_scene &scene, Pipeline pipeline, int width, int height, bool want_normals,
                   const Variant &variant)
    : s_(std::make_unique<State>(ctx.state(), pipeline, width, height, want_normals, variant)) {
    if (s_->c.lost) throw Failure(1, "vulkan: the device was lost earlier");
    if ((pipeline == Pipeline::taylor || pipeline == Pipeline::quadratic) && !s_->c.float64)
        throw Failure(1, std::string("vulkan: ") + pipeline_name(pipeline) +
                             " needs shaderFloat64 (its geometry "
                             "shader sets the triangle up in double), which device '" +
                             s_->c.info.name + "' lacks");
    check_target_size(s_->c, width, height, variant.target);
    s_->upload(scene);
    create_targets(s_->c, s_->targets, width, height, s_->geo.vp.ox, s_->geo.vp.oy, want_normals, variant.target,
                   variant.clear_colour);
    s_->make_pipeline(scene);
    s_->record();
}

Renderer::~Renderer() = default;

FrameTiming Renderer::draw() {
    State &s = *s_;
    if (s.variant.heap_trim) set_heap_trim(true);
    auto t0 = std::chrono::steady_clock::now();
    // The frame's transform is timed with it: the soft path transforms every frame too
    // (issue 17: the same per-frame work on both backends).
    if (s.variant.host_transform && s.variant.transform_every_frame) s.write_positions_now();
    auto tx = std::chrono::steady_clock::now();
    s.submit_and_wait(s.cmd_frame, "frame");
    auto t1 = std::chrono::steady_clock::now();
    if (s.variant.heap_trim) set_heap_trim(false);
    s.drawn = true;
    FrameTiming out{std::chrono::duration<double, std::milli>(t1 - t0).count(),
                    std::numeric_limits<double>::quiet_NaN(),
                    std::chrono::duration<double, std::milli>(tx - t0).count()};
    if (s.timestamps) {
        uint64_t ts[2] = {0, 0};
        VK_CHECK(vkGetQueryPoolResults(s.c.device, s.queries, 0, 2, sizeof ts, ts, sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        out.gpu_ms = timestamp_ms(ts[0], ts[1], s.c.info.timestamp_valid_bits, s.c.props.limits.timestampPeriod);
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
    const float *shade = static_cast<const float *>(s.targets.read_colour.mapped);
    const float *depth = static_cast<const float *>(s.targets.read_depth.mapped);
    const size_t texel = shade_bytes(s.targets.kind) / sizeof(float);
    for (size_t i = 0; i < n; ++i) {
        // Coverage: depth below its clear value 1.0 (LESS, SPEC §1), or the coverage channel.
        bool covered = depth ? depth[i] < 1.0f : shade[texel * i + texel - 1] > 0.5f;
        if (!covered) continue;
        out.covered[i] = 1;
        out.shade[i] = shade[texel * i];
    }
    out.normals.clear();
    if (s.want_normals) {
        out.normals.assign(3 * n, 0.0f);
        const float *nrm = static_cast<const float *>(s.targets.read_normal.mapped);
        for (size_t i = 0; i < n; ++i)
            if (out.covered[i])
                for (int j = 0; j < 3; ++j) out.normals[3 * i + j] = nrm[4 * i + j];
    }
}

size_t Renderer::triangles() const { return s_->geo.triangles; }
bool Renderer::exact_fallback() const { return s_->exact_fallback; }
size_t Renderer::clip_form_triangles() const { return s_->geo.clip_form_triangles; }

} // namespace sb::vk
