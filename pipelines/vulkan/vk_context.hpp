// pipelines/vulkan/vk_context.hpp: the Context's Vulkan state (internal to the backend).
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <string>

#include "vk_backend.hpp"

namespace sb::vk {

// SB_VK_FAULT=device_lost|oom_image|oom_buffer|no_device: lavapipe cannot provoke device
// loss or running out of memory, so these paths are tested by injecting the VkResult a
// real driver would return at the call that would return it.
enum class Fault { none, device_lost, oom_image, oom_buffer, no_device };
// Throws the Failure of a failed `call` that returned r, marked as injected.
[[noreturn]] void throw_injected(VkResult r, const char *call);

struct Context::State {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties props{};
    VkPhysicalDeviceMemoryProperties memory{};
    DeviceInfo info;
    Fault fault = Fault::none;
    bool validation = false;
    bool lost = false;    // set once the device is lost; every later frame fails fast
    bool float64 = false; // shaderFloat64 enabled (taylor's and quadratic's GS setup needs it)
    std::atomic<int> validation_count{0};
};

// The process heap's trim policy (vk_context.cpp): keep_heap_top() before every instance
// is made; set_heap_trim(true) puts glibc's default threshold back (Variant::heap_trim).
void keep_heap_top();
void set_heap_trim(bool trim);

// A memory type with all of `want`, or -1.
int find_memory_type(const Context::State &c, uint32_t type_bits, VkMemoryPropertyFlags want);

} // namespace sb::vk

namespace sb::vk {
// Sends one message of the given type and severity through the validation messenger (a
// no-op without validation), so tests can check that the counter counts what it should.
void emit_debug_message(Context &ctx, VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                        VkDebugUtilsMessageTypeFlagsEXT type);
} // namespace sb::vk
