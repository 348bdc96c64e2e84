// tests/vulkan/vk_device_tests.cpp: choosing the device, and the validation messenger.
#include <vulkan/vulkan.h>

#include <cstdlib>
#include <string>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "vk_context.hpp"
#include "vk_fixture.hpp"

using sbt::Vk;

TEST_F(Vk, ContextIsLavapipe) {
    sb::vk::DeviceInfo d = sb::vk::device_info(sbt::shared_context());
    EXPECT_EQ(d.driver_id, uint32_t(VK_DRIVER_ID_MESA_LLVMPIPE));
    EXPECT_NE(d.name.find("llvmpipe"), std::string::npos) << d.name;
    EXPECT_GT(d.timestamp_period_ns, 0.0);
    EXPECT_NE(sb::vk::shader_cache_state().find("CACHE_DISABLE"), std::string::npos);
    EXPECT_EQ(sb::vk::validation_enabled(sbt::shared_context()),
              std::getenv("SB_VK_VALIDATION") != nullptr && std::string(std::getenv("SB_VK_VALIDATION")) == "1");
}

#ifdef __GLIBC__
// How much of the heap's top free() left in place after 8 MB of 64 KiB blocks (llvmpipe's
// per-frame scene memory is blocks of that kind) were allocated and freed.
static size_t kept_after_scene_sized_free() {
    std::vector<void *> blocks;
    for (int i = 0; i < 128; ++i) blocks.push_back(std::malloc(64 * 1024));
    for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
    return mallinfo2().keepcost;
}

// Issue 15: a context makes the heap keep its top, so that lavapipe's per-frame scene memory
// is not given back to the kernel and faulted in again every frame. With glibc's default
// threshold (set_heap_trim(true)) the same frees do give it back: the check can see it.
TEST_F(Vk, ContextKeepsTheHeapTop) {
    sb::vk::set_heap_trim(true);
    EXPECT_LT(kept_after_scene_sized_free(), size_t(1) << 20);
    auto ctx = sb::vk::create_context({});
    EXPECT_GE(kept_after_scene_sized_free(), size_t(6) << 20);
}
#endif

TEST_F(Vk, ListDevicesIncludesLavapipe) {
    bool found = false;
    for (const sb::vk::DeviceInfo &d : sb::vk::list_devices())
        if (d.driver_id == VK_DRIVER_ID_MESA_LLVMPIPE && d.rejected.empty()) found = true;
    EXPECT_TRUE(found);
}

TEST_F(Vk, FaultNoDeviceListsWhatWasSeen) {
    sbt::FaultEnv env("no_device");
    sbt::expect_failure(1, {"no lavapipe"}, [] { sb::vk::create_context({}); });
}

TEST_F(Vk, UnknownDeviceListsWhatWasSeen) {
    sb::vk::DeviceOptions o;
    o.lavapipe = false;
    o.device = "no-such-gpu";
    sbt::expect_failure(1, {"saw: [0]", "llvmpipe"}, [&] { sb::vk::create_context(o); });
}

TEST_F(Vk, VulkanBackendByIndexAndName) {
    sb::vk::DeviceOptions o;
    o.lavapipe = false;
    o.device = "llvmpipe";
    auto by_name = sb::vk::create_context(o);
    EXPECT_EQ(sb::vk::device_info(*by_name).driver_id, uint32_t(VK_DRIVER_ID_MESA_LLVMPIPE));
    o.device = std::to_string(sb::vk::device_info(*by_name).index);
    auto by_index = sb::vk::create_context(o);
    EXPECT_EQ(sb::vk::device_info(*by_index).name, sb::vk::device_info(*by_name).name);
}

// The messenger counts validation errors and warnings, and lets performance hints pass.
TEST_F(Vk, ValidationMessengerCounts) {
    sb::vk::DeviceOptions o;
    o.validation = true;
    auto ctx = sb::vk::create_context(o);
    ASSERT_TRUE(sb::vk::validation_enabled(*ctx));
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 0);
    sb::vk::emit_debug_message(*ctx, VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT,
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT);
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 0);
    sb::vk::emit_debug_message(*ctx, VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT,
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    sb::vk::emit_debug_message(*ctx, VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 2);
}
