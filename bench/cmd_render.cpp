// shadebench render (SPEC §5): one scene, one backend, one interpolant -> PNG + NPY.
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "image_io.hpp"
#include "runner.hpp"
#include "scene.hpp"

namespace {
const char kHelp[] =
    "usage: shadebench render --scene FILE --interp gouraud|phong|ea|ea-direct --out PREFIX\n"
    "                         [--backend soft|lavapipe|vulkan] [--width W] [--height H]\n"
    "                         [--threads N] [--device NAME|INDEX] [--normals]\n"
    "\n"
    "Renders the scene once and writes\n"
    "  PREFIX.png          8-bit gray, floor(255 clamp(shade, 0, 1) + 1/2), linear\n"
    "  PREFIX.npy          float32 (H, W, 2): shade (unclamped), coverage; 0 where uncovered\n"
    "  PREFIX.normals.npy  with --normals: float32 (H, W, 3), the interpolated unit normal\n"
    "\n"
    "Defaults: 512x512, --backend soft, all threads. phong-f64 (Phong in double) is also\n"
    "accepted on the soft backend. Exit codes: 0 success, 1 run failure, 2 bad usage or input.\n";
}

int sb::cmd_render(int argc, char **argv) {
    return run_guarded("render", [&]() -> int {
        if (asks_help(argc, argv)) {
                std::fputs(kHelp, stdout);
                return 0;
        }
        Args args(argc, argv, {"--normals"},
                  {"--scene", "--backend", "--interp", "--width", "--height", "--threads", "--device", "--out"});
        std::string scene_path = args.need("--scene"), out = args.need("--out");
        std::string interp_name = args.need("--interp");
        sb_interp interp = sb_interp_from_name(interp_name.c_str());
        if (interp == SB_INTERP_COUNT)
            throw RunError(2, "render: unknown interpolant '" + interp_name + "' (gouraud, phong, ea, ea-direct)");
        BackendChoice choice;
        choice.backend = args.get("--backend").value_or("soft");
        if (!backend_known(choice.backend))
            throw RunError(2, "render: unknown backend '" + choice.backend + "' (soft, lavapipe or vulkan)");
        choice.device = args.get("--device").value_or("");
        if (!choice.device.empty() && choice.backend != "vulkan")
            throw RunError(2, "render: --device goes with --backend vulkan");
        choice.threads = args.get_int("--threads", 0, 1, 1024);
        int w = args.get_int("--width", 512, 1, 16384), h = args.get_int("--height", 512, 1, 16384);

        SceneOptions so;
        so.width = w;
        so.height = h;
        Scene scene = load_scene(scene_path, so);
        for (const MeshData &m : scene.meshes)
            for (const std::string &warn : m.warnings) std::fprintf(stderr, "%s\n", warn.c_str());
        Backends backends;
        auto runner = backends.make(choice, scene, interp, w, h);
        runner->frame();
        Image img = runner->read(args.has("--normals"));
        write_render_outputs(out, img, args.has("--normals"));
        return 0;
    });
}
