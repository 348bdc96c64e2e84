// pipelines/vulkan/vk_context.cpp: instance, device selection, validation messenger.
#include "vk_context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "vk_check.hpp"

namespace sb::vk {

Failure::Failure(int code, const std::string &msg) : std::runtime_error(msg), exit_code(code) {}

// llvmpipe, lavapipe's rasterizer, mallocs each frame's binned scene (about 6 MB for the
// 70k-triangle bunny, in blocks below glibc's 128 KiB mmap threshold) and frees it when
// the frame is rasterized. At glibc's default trim threshold (128 KiB) free() then gives
// the heap's top back to the kernel, and the next frame faults every page in again: 1,484
// page faults and 2.5-3 ms of a 6.5-ms bunny frame at 256² (issue 15). glmark2, on the
// same Mesa, escapes by glibc's dynamic threshold, which a process raises only by freeing
// a large mmapped block first. A benchmark should time the driver, not the kernel's page
// faults, so the heap keeps its top: 1 GiB of slack at most, on machines of gigabytes.
// Variant::heap_trim puts the default back for one renderer's frames, to measure it.
constexpr int kKeptTop = 1 << 30;
constexpr int kGlibcDefaultTrim = 128 * 1024;

void set_heap_trim(bool trim) {
#ifdef __GLIBC__
    mallopt(M_TRIM_THRESHOLD, trim ? kGlibcDefaultTrim : kKeptTop);
#else
    (void)trim;
#endif
}

void keep_heap_top() { set_heap_trim(false); }

const char *result_name(VkResult r) {
    switch (r) {
// Laid out by hand: a table of names, not statements.
// clang-format off
#define SB_CASE(x) case x: return #x;
        SB_CASE(VK_SUCCESS) SB_CASE(VK_NOT_READY) SB_CASE(VK_TIMEOUT) SB_CASE(VK_INCOMPLETE)
        SB_CASE(VK_ERROR_OUT_OF_HOST_MEMORY) SB_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        SB_CASE(VK_ERROR_INITIALIZATION_FAILED) SB_CASE(VK_ERROR_DEVICE_LOST)
        SB_CASE(VK_ERROR_MEMORY_MAP_FAILED) SB_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        SB_CASE(VK_ERROR_EXTENSION_NOT_PRESENT) SB_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        SB_CASE(VK_ERROR_INCOMPATIBLE_DRIVER) SB_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        SB_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED) SB_CASE(VK_ERROR_FRAGMENTED_POOL)
        SB_CASE(VK_ERROR_OUT_OF_POOL_MEMORY) SB_CASE(VK_ERROR_UNKNOWN)
#undef SB_CASE
            // clang-format on
            default : return "VkResult(?)";
    }
}

void throw_vk(VkResult r, const char *call, const char *file, int line) {
    const char *what = "";
    if (r == VK_ERROR_DEVICE_LOST) what = " (device lost)";
    else if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY) what = " (out of device memory)";
    else if (r == VK_ERROR_OUT_OF_HOST_MEMORY) what = " (out of host memory)";
    const char *base = std::strrchr(file, '/');
    char msg[512];
    std::snprintf(msg, sizeof msg, "vulkan: %s failed: %s%s [%s:%d]", call, result_name(r), what,
                  base ? base + 1 : file, line);
    throw Failure(1, msg);
}

void throw_injected(VkResult r, const char *call) { throw_vk(r, call, "SB_VK_FAULT (injected)", 0); }

int find_memory_type(const Context::State &c, uint32_t type_bits, VkMemoryPropertyFlags want) {
    for (uint32_t i = 0; i < c.memory.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (c.memory.memoryTypes[i].propertyFlags & want) == want) return int(i);
    return -1;
}

namespace {

bool env_true(const char *name) {
    const char *v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") && std::strcmp(v, "false");
}

Fault fault_from_env() {
    const char *v = std::getenv("SB_VK_FAULT");
    if (!v || !*v) return Fault::none;
    if (!std::strcmp(v, "device_lost")) return Fault::device_lost;
    if (!std::strcmp(v, "oom_image")) return Fault::oom_image;
    if (!std::strcmp(v, "oom_buffer")) return Fault::oom_buffer;
    if (!std::strcmp(v, "no_device")) return Fault::no_device;
    throw Failure(2,
                  std::string("SB_VK_FAULT='") + v + "' is not one of device_lost, oom_image, oom_buffer, no_device");
}

const char kValidationLayer[] = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                          VkDebugUtilsMessageTypeFlagsEXT type,
                                          const VkDebugUtilsMessengerCallbackDataEXT *data, void *user) {
    // Issue 3: fail on every validation error or warning except performance hints.
    if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
    bool perf_only = (type & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) &&
                     !(type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    if (perf_only) return VK_FALSE;
    if (user) ++static_cast<Context::State *>(user)->validation_count;
    std::fprintf(stderr, "[validation %s] %s\n",
                 severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning",
                 data && data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
}

bool layer_available(const char *name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto &l : layers)
        if (!std::strcmp(l.layerName, name)) return true;
    return false;
}

std::string version_string(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

const char *type_name(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
    }
}

struct Instance {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
};

// Vulkan 1.1 is the floor: negative viewport heights (the upright image, SPEC §1) are
// core there. Vulkan 1.2 is asked for so that VkPhysicalDeviceDriverProperties is core.
Instance make_instance(bool validation, Context::State *user) {
    keep_heap_top();
    if (validation && !layer_available(kValidationLayer))
        throw Failure(1, "vulkan: validation requested but VK_LAYER_KHRONOS_validation is not "
                         "installed (Debian: vulkan-validationlayers)");
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "shadebench";
    app.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    const char *layers[] = {kValidationLayer};
    const char *exts[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
    VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mci.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                      VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mci.pfnUserCallback = on_message;
    mci.pUserData = user;
    if (validation) {
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = layers;
        ci.enabledExtensionCount = 1;
        ci.ppEnabledExtensionNames = exts;
        ci.pNext = &mci; // also reports on vkCreateInstance / vkDestroyInstance
    }
    Instance out;
    VkResult r = vkCreateInstance(&ci, nullptr, &out.instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED) {
        const char *files = std::getenv("VK_DRIVER_FILES");
        if (!files) files = std::getenv("VK_ICD_FILENAMES");
        throw Failure(1, std::string("vulkan: no Vulkan driver (ICD) found: vkCreateInstance "
                                     "returned ") +
                             result_name(r) +
                             (files ? std::string("; VK_DRIVER_FILES=") + files
                                    : std::string("; is mesa-vulkan-drivers installed?")));
    }
    VK_CHECK(r);
    if (validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(out.instance, "vkCreateDebugUtilsMessengerEXT"));
        if (create) VK_CHECK(create(out.instance, &mci, nullptr, &out.messenger));
    }
    return out;
}

void destroy_instance(Instance &inst) {
    if (inst.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(inst.instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(inst.instance, inst.messenger, nullptr);
    }
    if (inst.instance) vkDestroyInstance(inst.instance, nullptr);
    inst = {};
}

// The graphics queue family, or UINT32_MAX.
uint32_t graphics_family(VkPhysicalDevice pd) {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> fams(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fams.data());
    for (uint32_t i = 0; i < n; ++i)
        if (fams[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) return i;
    return UINT32_MAX;
}

bool format_has(VkPhysicalDevice pd, VkFormat f, VkFormatFeatureFlags want) {
    VkFormatProperties p{};
    vkGetPhysicalDeviceFormatProperties(pd, f, &p);
    return (p.optimalTilingFeatures & want) == want;
}

DeviceInfo describe(VkPhysicalDevice pd, int index) {
    VkPhysicalDeviceProperties props{};
    vkGetPhysicalDeviceProperties(pd, &props);
    DeviceInfo d;
    d.index = index;
    d.name = props.deviceName;
    d.vendor_id = props.vendorID;
    d.device_id = props.deviceID;
    d.api_version = version_string(props.apiVersion);
    d.type = type_name(props.deviceType);
    d.driver_version = version_string(props.driverVersion);
    if (props.apiVersion >= VK_API_VERSION_1_2) {
        VkPhysicalDeviceDriverProperties drv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &drv;
        vkGetPhysicalDeviceProperties2(pd, &p2);
        d.driver_id = drv.driverID;
        d.driver_name = drv.driverName;
        d.driver_info = drv.driverInfo;
    }
    uint32_t fam = graphics_family(pd);
    if (fam != UINT32_MAX) {
        uint32_t n = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
        std::vector<VkQueueFamilyProperties> fams(n);
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fams.data());
        d.timestamp_valid_bits = fams[fam].timestampValidBits;
        if (d.timestamp_valid_bits) d.timestamp_period_ns = props.limits.timestampPeriod;
    }
    // What the backend needs (see features_used()).
    VkPhysicalDeviceFeatures f{};
    vkGetPhysicalDeviceFeatures(pd, &f);
    if (props.apiVersion < VK_API_VERSION_1_1) d.rejected = "Vulkan " + d.api_version + " < 1.1";
    else if (fam == UINT32_MAX) d.rejected = "no graphics queue";
    else if (!f.geometryShader) d.rejected = "no geometryShader feature (the ea pipeline needs it)";
    else if (!format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT))
        d.rejected = "R32G32B32A32_SFLOAT is not a colour attachment format";
    else if (!format_has(pd, VK_FORMAT_D32_SFLOAT, VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT))
        d.rejected = "D32_SFLOAT is not a depth attachment format";
    return d;
}

std::vector<VkPhysicalDevice> enumerate(VkInstance inst, Fault fault) {
    uint32_t n = 0;
    VK_CHECK(vkEnumeratePhysicalDevices(inst, &n, nullptr));
    std::vector<VkPhysicalDevice> out(n);
    if (n) VK_CHECK(vkEnumeratePhysicalDevices(inst, &n, out.data()));
    out.resize(n);
    if (fault == Fault::no_device) out.clear();
    return out;
}

std::string lower(std::string s) {
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

} // namespace

Context::Context(std::unique_ptr<State> state) : s_(std::move(state)) {}

Context::~Context() {
    State &c = *s_;
    if (c.device) {
        vkDeviceWaitIdle(c.device);
        if (c.pool) vkDestroyCommandPool(c.device, c.pool, nullptr);
        vkDestroyDevice(c.device, nullptr);
    }
    Instance inst{c.instance, c.messenger};
    destroy_instance(inst);
}

std::string shader_cache_state() {
    std::string out;
    for (const char *name : {"MESA_SHADER_CACHE_DISABLE", "MESA_GLSL_CACHE_DISABLE"}) {
        const char *v = std::getenv(name);
        if (!v) continue;
        if (!out.empty()) out += " ";
        out += std::string(name) + "=" + v;
    }
    return out.empty() ? "unset (Mesa default: cache enabled)" : out;
}

std::unique_ptr<Context> create_context(const DeviceOptions &options) {
    // Both must be in the environment before the driver is loaded.
    if (options.threads > 0) setenv("LP_NUM_THREADS", std::to_string(options.threads).c_str(), 1);
    if (!std::getenv("MESA_SHADER_CACHE_DISABLE") && !std::getenv("MESA_GLSL_CACHE_DISABLE"))
        setenv("MESA_SHADER_CACHE_DISABLE", "true", 1); // a fixed, recorded cache state (issue 3)

    auto state = std::make_unique<Context::State>();
    Context::State &c = *state;
    c.fault = fault_from_env();
    c.validation = options.validation || env_true("SB_VK_VALIDATION");
    auto ctx = std::make_unique<Context>(std::move(state)); // cleans up on a throw below

    Instance inst = make_instance(c.validation, &c);
    c.instance = inst.instance;
    c.messenger = inst.messenger;

    std::vector<VkPhysicalDevice> devices = enumerate(c.instance, c.fault);
    std::string seen;
    int chosen = -1;
    bool by_index = !options.device.empty() && std::all_of(options.device.begin(), options.device.end(), [](char ch) {
        return std::isdigit(static_cast<unsigned char>(ch));
    });
    for (size_t i = 0; i < devices.size(); ++i) {
        DeviceInfo d = describe(devices[i], int(i));
        std::string why = d.rejected;
        if (why.empty()) {
            if (options.lavapipe && d.driver_id != VK_DRIVER_ID_MESA_LLVMPIPE)
                why = "not lavapipe (driverID " + std::to_string(d.driver_id) + ")";
            else if (!options.lavapipe && by_index && std::stoi(options.device) != int(i))
                why = "not device " + options.device;
            else if (!options.lavapipe && !by_index && !options.device.empty() &&
                     lower(d.name).find(lower(options.device)) == std::string::npos)
                why = "name does not contain '" + options.device + "'";
        }
        seen += (seen.empty() ? "" : "; ") + std::string("[") + std::to_string(i) + "] " + d.name + " (" +
                (d.driver_name.empty() ? "driver ?" : d.driver_name) + ")" + (why.empty() ? "" : ": " + why);
        if (why.empty() && chosen < 0) {
            chosen = int(i);
            c.info = d;
        }
    }
    if (chosen < 0) {
        std::string want = options.lavapipe         ? std::string("lavapipe (VK_DRIVER_ID_MESA_LLVMPIPE)")
                           : options.device.empty() ? std::string("a usable Vulkan device")
                                                    : "device '" + options.device + "'";
        throw Failure(1, "vulkan: no " + want + " found; saw: " + (seen.empty() ? std::string("no devices") : seen));
    }
    c.physical = devices[size_t(chosen)];
    vkGetPhysicalDeviceProperties(c.physical, &c.props);
    vkGetPhysicalDeviceMemoryProperties(c.physical, &c.memory);
    c.queue_family = graphics_family(c.physical);

    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = c.queue_family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures features{};
    features.geometryShader = VK_TRUE; // ea's per-triangle data; gl_PrimitiveID in fragments
    // taylor's and quadratic's per-triangle setup in double (spirv/poly.glsl), where the
    // device has it; without it those two pipelines fail with a message (vk_renderer.cpp).
    VkPhysicalDeviceFeatures have{};
    vkGetPhysicalDeviceFeatures(c.physical, &have);
    features.shaderFloat64 = have.shaderFloat64;
    c.float64 = have.shaderFloat64 == VK_TRUE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.pEnabledFeatures = &features;
    VK_CHECK(vkCreateDevice(c.physical, &dci, nullptr, &c.device));
    vkGetDeviceQueue(c.device, c.queue_family, 0, &c.queue);

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.queueFamilyIndex = c.queue_family;
    VK_CHECK(vkCreateCommandPool(c.device, &pci, nullptr, &c.pool));
    return ctx;
}

DeviceInfo device_info(const Context &ctx) { return ctx.state().info; }
int validation_messages(const Context &ctx) { return ctx.state().validation_count.load(); }
bool validation_enabled(const Context &ctx) { return ctx.state().validation; }

std::vector<DeviceInfo> list_devices() {
    Instance inst = make_instance(false, nullptr);
    std::vector<DeviceInfo> out;
    try {
        std::vector<VkPhysicalDevice> devices = enumerate(inst.instance, fault_from_env());
        for (size_t i = 0; i < devices.size(); ++i) out.push_back(describe(devices[i], int(i)));
    } catch (...) {
        destroy_instance(inst);
        throw;
    }
    destroy_instance(inst);
    return out;
}

std::vector<std::string> features_used() {
    return {"Vulkan 1.1 (negative viewport height: upright image)",
            "geometryShader (ea, taylor, quadratic per-triangle data; gl_PrimitiveID for the phong fallback)",
            "shaderFloat64 (taylor and quadratic: the per-triangle setup in double)",
            "R32G32B32A32_SFLOAT colour attachment",
            "D32_SFLOAT depth attachment",
            "timestamp queries (timestampPeriod)",
            "specialization constants (lighting terms)",
            "noperspective interpolation"};
}

} // namespace sb::vk

namespace sb::vk {
void emit_debug_message(Context &ctx, VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                        VkDebugUtilsMessageTypeFlagsEXT type) {
    Context::State &c = ctx.state();
    if (!c.messenger) return;
    auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
        vkGetInstanceProcAddr(c.instance, "vkSubmitDebugUtilsMessageEXT"));
    if (!submit) return;
    VkDebugUtilsMessengerCallbackDataEXT data{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT};
    data.pMessage = "shadebench self-test message (expected)";
    submit(c.instance, severity, type, &data);
}
} // namespace sb::vk
