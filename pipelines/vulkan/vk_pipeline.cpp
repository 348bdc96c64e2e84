// pipelines/vulkan/vk_pipeline.cpp: shader modules, the descriptor set, the pipeline layout
// and the graphics pipeline of one interpolant.
#include "vk_pipeline.hpp"

#include "shared.h"
#include "vk_check.hpp"
#include "vk_resources.hpp"
#include "vk_shaders.hpp"

namespace sb::vk {

namespace {

VkShaderModule make_module(VkDevice d, const SpirvModule &m) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = m.size_bytes;
    ci.pCode = m.words;
    VkShaderModule mod = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(d, &ci, nullptr, &mod));
    return mod;
}

} // namespace

bool has_interpolant(sb_interp interp) {
    return interp == SB_INTERP_GOURAUD || interp == SB_INTERP_PHONG || interp == SB_INTERP_EA ||
           interp == SB_INTERP_TAYLOR || interp == SB_INTERP_QUADRATIC;
}

const char *pipeline_name(Pipeline p) {
    switch (p) {
    case Pipeline::gouraud: return "gouraud";
    case Pipeline::phong: return "phong";
    case Pipeline::ea: return "ea";
    case Pipeline::taylor: return "taylor";
    case Pipeline::quadratic: return "quadratic";
    case Pipeline::bare: return "bare";
    }
    return "?";
}

namespace {

// One axis: the largest power of two <= max_dim whose span, centred on the image, stays in
// the bounds range, if it covers the image; else the image.
double viewport_span(double image, double max_dim, const float bounds[2]) {
    double span = 1;
    while (2 * span <= max_dim && image / 2 - span >= bounds[0] && image / 2 + span <= bounds[1]) span *= 2;
    return span >= image ? span : image;
}

} // namespace

int fb_origin(const VkPhysicalDeviceLimits &l, int width, int height) {
    const VkExtent2D max = max_target_extent(l);
    // Both axes or neither: a margin in one only leaves the fault in the other.
    bool room = uint64_t(width) + kFbOriginTile <= max.width && uint64_t(height) + kFbOriginTile <= max.height;
    return room ? kFbOriginTile : 0;
}

void place_image(Viewport &v, int origin) {
    v.x += float(origin - v.ox);
    v.y += float(origin - v.oy);
    v.ox = v.oy = origin;
}

Viewport make_viewport(const VkPhysicalDeviceLimits &l, int width, int height, bool guard_band) {
    double pw = guard_band ? viewport_span(width, l.maxViewportDimensions[0], l.viewportBoundsRange) : width;
    double ph = guard_band ? viewport_span(height, l.maxViewportDimensions[1], l.viewportBoundsRange) : height;
    return viewport_of_span(width, height, pw, ph);
}

Viewport viewport_of_span(int width, int height, double pw, double ph) {
    Viewport v;
    // Vulkan maps x_w = x_ndc width/2 + x + width/2, and the same in y. Upright (SPEC §1) by
    // height = -ph, with y = H/2 + ph/2: then s = (pw/2, -ph/2) and t = (W/2, H/2).
    v.x = float(0.5 * width - 0.5 * pw);
    v.y = float(0.5 * height + 0.5 * ph);
    v.width = float(pw);
    v.height = float(-ph);
    v.sx = 0.5 * pw;
    v.sy = -0.5 * ph;
    v.tx = 0.5 * width;
    v.ty = 0.5 * height;
    v.x0 = v.tx - 0.5 * pw;
    v.x1 = v.tx + 0.5 * pw;
    v.y0 = v.ty - 0.5 * ph;
    v.y1 = v.ty + 0.5 * ph;
    return v;
}

void create_layout(VkDevice d, PipelineObjects &p, VkBuffer frame, VkBuffer indices, VkBuffer positions,
                   VkBuffer normals, VkBuffer clipped) {
    const VkShaderStageFlags stages = kShaderStages;
    VkDescriptorSetLayoutBinding b[5]{};
    b[0] = {SB_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, stages, nullptr};
    b[1] = {SB_BINDING_INDICES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr};
    b[2] = {SB_BINDING_POSITIONS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr};
    b[3] = {SB_BINDING_NORMALS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr};
    b[4] = {SB_BINDING_CLIPPED, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr};
    VkDescriptorSetLayoutCreateInfo sli{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sli.bindingCount = 5;
    sli.pBindings = b;
    VK_CHECK(vkCreateDescriptorSetLayout(d, &sli, nullptr, &p.set_layout));
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 2;
    dpi.pPoolSizes = sizes;
    VK_CHECK(vkCreateDescriptorPool(d, &dpi, nullptr, &p.descriptor_pool));
    VkDescriptorSetAllocateInfo dsa{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dsa.descriptorPool = p.descriptor_pool;
    dsa.descriptorSetCount = 1;
    dsa.pSetLayouts = &p.set_layout;
    VK_CHECK(vkAllocateDescriptorSets(d, &dsa, &p.set));
    VkDescriptorBufferInfo infos[5] = {{frame, 0, VK_WHOLE_SIZE},
                                       {indices, 0, VK_WHOLE_SIZE},
                                       {positions, 0, VK_WHOLE_SIZE},
                                       {normals, 0, VK_WHOLE_SIZE},
                                       {clipped, 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet writes[5]{};
    for (uint32_t i = 0; i < 5; ++i) {
        writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[i].dstSet = p.set;
        writes[i].dstBinding = b[i].binding;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = b[i].descriptorType;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(d, 5, writes, 0, nullptr);

    VkPushConstantRange pcr{stages, 0, sizeof(gpu::DrawPush)};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &p.set_layout;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &pcr;
    VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &p.layout));
}

void create_pipeline(VkDevice d, PipelineObjects &p, const PipelineDesc &desc, VkRenderPass render_pass) {
    // SPEC §2: a lighting term whose coefficient is 0 is compiled out.
    // The fallback's view of the vertex streams: floats per position, per normal, and the
    // normal's offset (one interleaved stream, or two).
    const uint32_t interleaved_stride = SB_POSITION_FLOATS + SB_NORMAL_FLOATS;
    uint32_t spec_values[9] = {desc.has_ka,
                               desc.has_kd,
                               desc.has_ks,
                               desc.host_transform,
                               desc.interleaved ? interleaved_stride : SB_POSITION_FLOATS,
                               desc.interleaved ? interleaved_stride : SB_NORMAL_FLOATS,
                               desc.interleaved ? uint32_t(SB_POSITION_FLOATS) : 0u,
                               uint32_t(desc.viewport.ox),
                               uint32_t(desc.viewport.oy)};
    const uint32_t ids[9] = {SB_SPEC_HAS_KA,         SB_SPEC_HAS_KD,      SB_SPEC_HAS_KS,
                             SB_SPEC_HOST_TRANSFORM, SB_SPEC_POS_STRIDE,  SB_SPEC_NRM_STRIDE,
                             SB_SPEC_NRM_OFFSET,     SB_SPEC_FB_ORIGIN_X, SB_SPEC_FB_ORIGIN_Y};
    VkSpecializationMapEntry entries[9];
    for (uint32_t i = 0; i < 9; ++i) entries[i] = {ids[i], 4 * i, sizeof(uint32_t)};
    VkSpecializationInfo spec{9, entries, sizeof spec_values, spec_values};

    PipelineShaders sh = shaders_for(desc.pipeline, desc.normals, desc.exact_fallback, desc.primid_route);
    VkShaderModule modules[3] = {};
    VkPipelineShaderStageCreateInfo st[3]{};
    uint32_t n_stages = 0;
    struct {
        const SpirvModule *m;
        VkShaderStageFlagBits stage;
    } list[3] = {{&sh.vert, VK_SHADER_STAGE_VERTEX_BIT},
                 {&sh.geom, VK_SHADER_STAGE_GEOMETRY_BIT},
                 {&sh.frag, VK_SHADER_STAGE_FRAGMENT_BIT}};
    VkResult result = VK_SUCCESS;
    try {
        for (auto &e : list) {
            if (!e.m->words) continue;
            modules[n_stages] = make_module(d, *e.m);
            st[n_stages].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            st[n_stages].stage = e.stage;
            st[n_stages].module = modules[n_stages];
            st[n_stages].pName = "main";
            st[n_stages].pSpecializationInfo = &spec;
            ++n_stages;
        }

        // Two streams (positions rewritten every frame by the host transform, normals
        // written once), or one interleaved (Variant::interleaved).
        VkVertexInputBindingDescription vb[2] = {{0, SB_POSITION_FLOATS * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
                                                 {1, SB_NORMAL_FLOATS * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX}};
        VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
                                                   {1, 1, VK_FORMAT_R32G32B32_SFLOAT, 0}};
        if (desc.interleaved) {
            vb[0].stride = interleaved_stride * sizeof(float);
            va[1] = {1, 0, VK_FORMAT_R32G32B32_SFLOAT, SB_POSITION_FLOATS * sizeof(float)};
        }
        VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        vi.vertexBindingDescriptionCount = desc.interleaved ? 1 : 2;
        vi.pVertexBindingDescriptions = vb;
        vi.vertexAttributeDescriptionCount = 2;
        vi.pVertexAttributeDescriptions = va;
        VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        // The upright image (SPEC §1) by a negative viewport height: y_w = (1 - y_ndc) H/2,
        // row 0 on top, so the rasterizer's top-left rule is the SPEC's, in y-down window
        // coordinates. Never by flipping pixels after readback.
        //
        // The viewport is also far larger than the image, centred on it (make_viewport()),
        // and the scissor is the image: lavapipe's clipper does not clip at the image border.
        // That avoids its re-snapped border pixels (SPEC §1) and the NaN attributes it makes
        // for triangles clipped at an image corner (fallback.glsl).
        const Viewport &v = desc.viewport;
        VkViewport viewport{v.x, v.y, v.width, v.height, 0.0f, 1.0f};
        VkRect2D scissor{{v.ox, v.oy}, {uint32_t(desc.width), uint32_t(desc.height)}};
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
        rs.cullMode = desc.cull == SB_CULL_BACK ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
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
            bl.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                                VK_COLOR_COMPONENT_A_BIT;
        VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        cb.attachmentCount = desc.normals ? 2 : 1;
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
        gpi.layout = p.layout;
        gpi.renderPass = render_pass;
        result = vkCreateGraphicsPipelines(d, VK_NULL_HANDLE, 1, &gpi, nullptr, &p.pso);
    } catch (...) {
        for (VkShaderModule m : modules)
            if (m) vkDestroyShaderModule(d, m, nullptr);
        throw;
    }
    for (VkShaderModule m : modules)
        if (m) vkDestroyShaderModule(d, m, nullptr);
    VK_CHECK(result);
}

void destroy_pipeline_objects(VkDevice d, PipelineObjects &p) {
    if (p.pso) vkDestroyPipeline(d, p.pso, nullptr);
    if (p.layout) vkDestroyPipelineLayout(d, p.layout, nullptr);
    if (p.descriptor_pool) vkDestroyDescriptorPool(d, p.descriptor_pool, nullptr);
    if (p.set_layout) vkDestroyDescriptorSetLayout(d, p.set_layout, nullptr);
    p = {};
}

} // namespace sb::vk
