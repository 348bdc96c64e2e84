// tests/soft/test_support.hpp: helpers shared by the soft path's tests.
#pragma once

#include <string>
#include <vector>

#include "image_io.hpp"
#include "scene.hpp"
#include "soft.h"

namespace sbt {

// Renders with the soft path; flags as sb_soft_render.
sb::Image render(const sb::Scene &scene, sb_interp interp, int w, int h, unsigned flags = SB_SOFT_SKIP,
                 int threads = 1);
sb::Scene load(const std::string &path, int w = 512, int h = 512);
// A scene from TOML text, written to a temporary file.
sb::Scene scene_from_text(const std::string &toml, int w = 512, int h = 512);
std::string write_temp(const std::string &name, const std::string &text);

// Runs a shell command; returns the exit status and captures stderr.
int run(const std::string &cmd, std::string *err = nullptr);

} // namespace sbt
