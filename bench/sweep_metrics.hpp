// bench/sweep_metrics.hpp: the references of errors.csv and the image metrics (SPEC §6).
#pragma once

#include <optional>
#include <string>

#include "image_io.hpp"
#include "raycast.hpp"
#include "scene.hpp"

namespace sb {

// The `exact` reference (meshes/raycast.hpp) as an Image. No skip mask.
Image render_exact(const Scene &scene, int width, int height);

// A soft reference (SB_INTERP_EA_DIRECT or SB_INTERP_PHONG_F64) with normals and skip mask.
Image render_soft_reference(const Scene &scene, sb_interp interp, int width, int height);

struct Metrics {
    long covered_px = 0;          // compared: covered by both, not skipped
    long skipped_px = 0;          // covered by both, skipped (SB_SKIP_DEPTH_TIE | NEAR_OPPOSITE)
    long coverage_mismatch_px = 0; // covered by exactly one
    long nonfinite_px = 0;        // compared pixels whose cell shade is NaN or Inf (left out)
    double rmse = 0, max_abs = 0, psnr_db = 0; // psnr_db is +inf when identical
    std::optional<double> mean_angle_deg, max_angle_deg; // with normals on both sides
    double over_1lsb_pct = 0;
};

// Compares the unclamped shade of `cell` with `ref` on the pixels both cover, skipping
// pixels whose skip mask (either image's) has SB_SKIP_DEPTH_TIE or SB_SKIP_NEAR_OPPOSITE.
// Angles only when want_angles and both images have normals. diff, when non-null, gets
// cell − ref per pixel (0 where not compared).
Metrics compare_images(const Image &cell, const Image &ref, bool want_angles, std::vector<float> *diff);

} // namespace sb
