// pipelines/vulkan/vk_backend.hpp: the Vulkan backend (SPEC §1-§3, issue 3).
//
// A headless instance and device (no window, no surface), one pipeline per interpolant,
// offscreen float targets, readback to host memory. Knows nothing of scene files or
// sweeps: it takes the C scene of pipelines/scene.h.
//
// Every failure is a sb::vk::Failure: a one-line message and the exit code SPEC §5 gives
// it (1 run failure: no device, missing ICD, device lost, out of memory; 2 bad input:
// an image over the device limits, an interpolant Vulkan does not have).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../scene.h"

namespace sb::vk {

struct DeviceOptions {
    bool lavapipe = true;    // false: --backend vulkan
    std::string device;      // NAME substring or INDEX, for --backend vulkan ("" = first usable)
    int threads = 0;         // > 0: setenv LP_NUM_THREADS before the instance is created
    bool validation = false; // or env SB_VK_VALIDATION=1: VK_LAYER_KHRONOS_validation
};

struct Failure : std::runtime_error {
    int exit_code; // 1 run failure, 2 bad input
    Failure(int code, const std::string &msg);
};

struct DeviceInfo {
    std::string name, driver_name, driver_info, api_version;
    uint32_t vendor_id = 0, device_id = 0;
    uint32_t driver_id = 0;         // VkDriverId, 0 when the device does not report it
    std::string driver_version;     // decoded VkPhysicalDeviceProperties::driverVersion
    std::string type;               // "cpu", "integrated-gpu", "discrete-gpu", ...
    int index = -1;                 // in vkEnumeratePhysicalDevices order
    double timestamp_period_ns = 0; // 0: no timestamps on the graphics queue
    uint32_t timestamp_valid_bits = 0;
    std::string rejected; // list_devices(): why the backend cannot use it ("" = usable)
};

// Instance + device + queue + command pool. Complete here so that unique_ptr<Context>
// can be destroyed anywhere; its Vulkan state lives in vk_context.hpp.
class Context {
public:
    struct State;
    explicit Context(std::unique_ptr<State> state);
    Context(const Context &) = delete;
    Context &operator=(const Context &) = delete;
    ~Context();
    State &state() { return *s_; }
    const State &state() const { return *s_; }

private:
    std::unique_ptr<State> s_;
};

// Creates the instance and picks the device: lavapipe by VkDriverId MESA_LLVMPIPE, else
// options.device. Throws Failure listing the devices seen and why each was rejected.
// Sets MESA_SHADER_CACHE_DISABLE=true unless the environment already fixes the cache.
std::unique_ptr<Context> create_context(const DeviceOptions &options);
DeviceInfo device_info(const Context &ctx);
// Every device the loader reports, with the reason it would be rejected. Throws Failure
// when there is no Vulkan driver at all.
std::vector<DeviceInfo> list_devices();
// Validation-layer errors and warnings seen so far (performance hints excluded); 0
// without validation.
int validation_messages(const Context &ctx);
bool validation_enabled(const Context &ctx);
// The Mesa shader-cache setting in effect, e.g. "MESA_SHADER_CACHE_DISABLE=true".
std::string shader_cache_state();
// The device features and extensions the backend relies on, for `shadebench info`.
std::vector<std::string> features_used();
// The SPIR-V target and the glslang that compiled the embedded shaders.
std::string spirv_target();

struct Readback {
    int width = 0, height = 0;
    std::vector<float> shade;     // W*H, unclamped; 0 where uncovered
    std::vector<uint8_t> covered; // W*H, 1 or 0
    std::vector<float> normals;   // 3*W*H when the renderer was made with want_normals
};

struct FrameTiming {
    double host_ms;          // steady_clock around the host transform, submit and wait
    double gpu_ms;           // timestamps around the render pass (clear + draws); NaN without timestamps
    double transform_ms = 0; // the host transform's part of host_ms (0 with option B)
};

// The pipelines the backend has: the five interpolants (SPEC §3; taylor and quadratic, issue
// 13), and a bare pipeline of the same geometry writing a constant colour (the cost baseline
// of issue 3).
enum class Pipeline { gouraud, phong, ea, bare, taylor, quadratic };
const char *pipeline_name(Pipeline p);
// Whether Vulkan has a pipeline for the interpolant (the sweep makes no Vulkan cell for the
// others: the double references, which are soft-only).
bool has_interpolant(sb_interp interp);

// Alternatives to the backend's own choices, for the benchmarks that measure each choice on
// its own (issues 15 and 17; tests/vulkan/vk_variants.cpp, pipelines/vulkan/README.md). The
// defaults are what shadebench runs and what the tests hold to the contract; the other
// values are measured alternatives, not supported modes.
struct Variant {
    // true: the host transforms every vertex in double every frame, inside draw()'s timed
    // region, and uploads snapped window positions (issue 17's chosen option). false:
    // option B, the vertex shader's float MVP on camera-relative object positions, whose
    // attribute planes come from unsnapped positions.
    bool host_transform = true;
    // The shade target: R32F with coverage from the depth buffer (no colour clear), RG32F
    // (shade, coverage) or RGBA32F (shade, -, -, coverage), both cleared to 0.
    enum class Target { r32f_depth, rg32f, rgba32f } target = Target::r32f_depth;
    bool clear_colour = false; // r32f_depth: clear the shade target anyway
    bool guard_band = true;    // false: the viewport is the image (lavapipe clips at its border)
    // The image one 64-px tile into the framebuffer (vk_pipeline.hpp, place_image()): where
    // a triangle could trip llvmpipe's single-tile overflow (automatic), always, or never
    // (shows the fault: the hard cases corner-far-* then fail).
    enum class FbMargin { automatic, always, never } fb_margin = FbMargin::automatic;
    bool interleaved = false;                                     // one vertex stream (position, normal) instead of two
    enum class Indices { u32, u16, none } indices = Indices::u32; // u16 where it fits; none: a triangle soup
    bool force_exact_fallback = false; // compile fallback.glsl's exact path in even where the
                                       // host shows it cannot fire (as before issue 15)
    bool timestamps = true;            // false: no timestamp queries (gpu_ms is NaN)
    bool transform_every_frame = true; // false: the host transform once, in the constructor
                                       // (measures its per-frame cost; not SPEC-fair timing)
    bool primid_route = false;         // taylor without its GS: the fragment work of the gl_PrimitiveID
                                       // route (spirv/taylor_pid.frag; wrong images: cost only, issue 13)
    bool heap_trim = false;            // true: glibc's default trim threshold during this renderer's
                                       // frames, as before issue 15 (keep_heap_top() in vk_context.cpp)
};

class Renderer {
public:
    // Pipelines, buffers, images and the frame's command buffer are made here, once.
    // Throws Failure: 2 for an interpolant Vulkan lacks (the double references: ea-direct,
    // phong-f64, ...) or an image over the device limits; 1 for out of memory, device loss,
    // or taylor/quadratic on a device without shaderFloat64 (their GS setup is in double).
    Renderer(Context &ctx, const sb_scene &scene, sb_interp interp, int width, int height, bool want_normals);
    Renderer(Context &ctx, const sb_scene &scene, Pipeline pipeline, int width, int height, bool want_normals,
             const Variant &variant = Variant());
    Renderer(const Renderer &) = delete;
    Renderer &operator=(const Renderer &) = delete;
    ~Renderer();

    // One frame: the host transform (with Variant::host_transform, the default), then the
    // recorded command buffer (clear, draws, timestamps) submitted and waited for; host_ms
    // covers both, gpu_ms the command buffer only.
    FrameTiming draw();
    void read(Readback &out); // copy the targets to the host (not timed)
    size_t triangles() const;
    // What the host decided (vk_scene.cpp), for tests and benchmarks: whether the exact
    // fallback of spirv/fallback.glsl is compiled in, and how many triangles reach the GPU
    // in clip form (crossing the near plane, or reaching 2^15 px from the image centre).
    bool exact_fallback() const;
    size_t clip_form_triangles() const;

    struct State;

private:
    std::unique_ptr<State> s_;
};

} // namespace sb::vk
