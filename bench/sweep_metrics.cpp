#include "sweep_metrics.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <thread>

#include "analytic.hpp"
#include "soft.h"

namespace sb {
namespace {

// 4x4 column-major (m[col * 4 + row]), as pipelines/scene.h.
void mat_mul(double out[16], const double a[16], const double b[16]) {
    double r[16];
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    for (int i = 0; i < 16; ++i) out[i] = r[i];
}

// General inverse by cofactors; false when singular.
bool mat_inverse(double inv[16], const double m[16]) {
    double t[16];
    t[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    t[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    t[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    t[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    t[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    t[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    t[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    t[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    t[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] + m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    t[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    t[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    t[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    t[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    t[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] + m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    t[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] - m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    t[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
    double det = m[0] * t[0] + m[1] * t[4] + m[2] * t[8] + m[3] * t[12];
    if (det == 0 || !std::isfinite(det)) return false;
    for (int i = 0; i < 16; ++i) inv[i] = t[i] / det;
    return true;
}

void transform_point(const double m[16], const double p[4], double out[3]) {
    double r[4];
    for (int row = 0; row < 4; ++row)
        r[row] = m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row] * p[3];
    for (int i = 0; i < 3; ++i) out[i] = r[i] / r[3];
}

struct MeshCast {
    const AnalyticShape *shape;
    double clip_to_object[16]; // inverse of proj · view · model
    double normal_to_eye[9];   // inverse transpose of the 3x3 of view · model, row-major
};

void parallel_rows(int height, const std::function<void(int, int)> &fn) {
    unsigned n = std::thread::hardware_concurrency();
    n = n ? n : 1;
    if (n == 1 || height < 64) return fn(0, height);
    std::vector<std::thread> pool;
    for (unsigned k = 0; k < n; ++k) {
        int a = int(int64_t(height) * k / n), b = int(int64_t(height) * (k + 1) / n);
        pool.emplace_back(fn, a, b);
    }
    for (std::thread &t : pool) t.join();
}

} // namespace

bool has_exact_reference(const Scene &scene) {
    if (scene.desc.camera.kind != SB_CAMERA_PERSPECTIVE || scene.meshes.empty()) return false;
    for (const MeshData &m : scene.meshes)
        if (m.shape.kind.empty()) return false;
    return true;
}

Image render_exact(const Scene &scene, int w, int h) {
    const sb_camera &cam = scene.desc.camera;
    std::vector<MeshCast> casts;
    for (const MeshData &m : scene.meshes) {
        MeshCast c;
        c.shape = &m.shape;
        double mv[16], pmv[16], inv_mv[16];
        mat_mul(mv, cam.view, m.model.data());
        mat_mul(pmv, cam.proj, mv);
        if (!mat_inverse(c.clip_to_object, pmv) || !mat_inverse(inv_mv, mv))
            throw std::runtime_error(scene.path + ": singular model-view-projection in the exact reference");
        // (M^-1)^T as a row-major 3x3: row r, column k = inv_mv[r * 4 + k] (column-major transposed).
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) c.normal_to_eye[r * 3 + k] = inv_mv[r * 4 + k];
        casts.push_back(c);
    }
    Image img;
    img.width = w;
    img.height = h;
    size_t n = size_t(w) * h;
    img.shade.assign(n, 0.0f);
    img.covered.assign(n, 0);
    img.normals.assign(3 * n, 0.0f);
    parallel_rows(h, [&](int j0, int j1) {
        for (int j = j0; j < j1; ++j)
            for (int i = 0; i < w; ++i) {
                double xn = 2.0 * (i + 0.5) / w - 1.0, yn = 1.0 - 2.0 * (j + 0.5) / h;
                double best = std::numeric_limits<double>::infinity(), best_n[3] = {0, 0, 0};
                for (const MeshCast &c : casts) {
                    // Near (z_ndc = -1) to far (+1): t in [0, 1] is shared by all meshes
                    // because the model transforms are affine.
                    double pn[4] = {xn, yn, -1.0, 1.0}, pf[4] = {xn, yn, 1.0, 1.0}, a[3], b[3];
                    transform_point(c.clip_to_object, pn, a);
                    transform_point(c.clip_to_object, pf, b);
                    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, t, no[3];
                    if (!intersect(*c.shape, a, d, &t, no, 0.0) || t > 1.0 || t >= best) continue;
                    best = t;
                    for (int r = 0; r < 3; ++r)
                        best_n[r] = c.normal_to_eye[r * 3] * no[0] + c.normal_to_eye[r * 3 + 1] * no[1] +
                                    c.normal_to_eye[r * 3 + 2] * no[2];
                }
                if (!std::isfinite(best)) continue;
                double len = std::sqrt(best_n[0] * best_n[0] + best_n[1] * best_n[1] + best_n[2] * best_n[2]);
                for (double &v : best_n) v /= len;
                size_t p = size_t(j) * w + i;
                img.covered[p] = 1;
                img.shade[p] = float(sb_shade_ref(&scene.desc, best_n));
                for (int k = 0; k < 3; ++k) img.normals[3 * p + k] = float(best_n[k]);
            }
    });
    return img;
}

Image render_soft_reference(const Scene &scene, sb_interp interp, int w, int h) {
    sb_soft *ctx = sb_soft_create();
    if (!ctx) throw std::runtime_error("soft reference: out of memory");
    sb_soft_set_threads(ctx, 0);
    sb_status s = sb_soft_render(ctx, &scene.desc, interp, w, h, unsigned(SB_SOFT_NORMALS) | unsigned(SB_SOFT_SKIP));
    if (s != SB_OK) {
        sb_soft_destroy(ctx);
        throw std::runtime_error(std::string("soft reference ") + sb_interp_name(interp) + " failed (status " +
                                 std::to_string(int(s)) + ")");
    }
    sb_soft_frame f;
    sb_soft_get_frame(ctx, &f);
    Image img = image_from_soft(f);
    sb_soft_destroy(ctx);
    return img;
}

Metrics compare_images(const Image &cell, const Image &ref, bool want_angles, std::vector<float> *diff) {
    if (cell.width != ref.width || cell.height != ref.height)
        throw std::runtime_error("image sizes differ from the reference's");
    size_t n = size_t(cell.width) * cell.height;
    bool angles = want_angles && cell.normals.size() == 3 * n && ref.normals.size() == 3 * n;
    if (diff) diff->assign(n, 0.0f);
    const unsigned skip_bits = SB_SKIP_DEPTH_TIE | SB_SKIP_NEAR_OPPOSITE;
    Metrics m;
    double sum2 = 0, sum_angle = 0, max_angle = 0;
    long over = 0;
    for (size_t i = 0; i < n; ++i) {
        bool a = cell.covered[i], b = ref.covered[i];
        if (!a || !b) {
            m.coverage_mismatch_px += a != b;
            continue;
        }
        unsigned bits = (cell.skip.empty() ? 0u : cell.skip[i]) | (ref.skip.empty() ? 0u : ref.skip[i]);
        if (bits & skip_bits) {
            ++m.skipped_px;
            continue;
        }
        if (!std::isfinite(cell.shade[i])) {
            ++m.nonfinite_px;
            continue;
        }
        double d = double(cell.shade[i]) - double(ref.shade[i]);
        if (diff) (*diff)[i] = float(d);
        ++m.covered_px;
        sum2 += d * d;
        m.max_abs = std::fmax(m.max_abs, std::fabs(d));
        over += std::fabs(d) > 1.0 / 255.0;
        if (angles) {
            double u[3], v[3], lu = 0, lv = 0;
            for (int k = 0; k < 3; ++k) {
                u[k] = cell.normals[3 * i + k];
                v[k] = ref.normals[3 * i + k];
                lu += u[k] * u[k];
                lv += v[k] * v[k];
            }
            lu = std::sqrt(lu);
            lv = std::sqrt(lv);
            if (lu > 0 && lv > 0) {
                for (int k = 0; k < 3; ++k) {
                    u[k] /= lu;
                    v[k] /= lv;
                }
                double ang = sb_angle_ref(u, v) * 180.0 / M_PI;
                sum_angle += ang;
                max_angle = std::fmax(max_angle, ang);
            }
        }
    }
    if (m.covered_px > 0) {
        double mse = sum2 / double(m.covered_px);
        m.rmse = std::sqrt(mse);
        m.psnr_db = mse == 0 ? std::numeric_limits<double>::infinity() : -10.0 * std::log10(mse);
        m.over_1lsb_pct = 100.0 * double(over) / double(m.covered_px);
        if (angles) {
            m.mean_angle_deg = sum_angle / double(m.covered_px);
            m.max_angle_deg = max_angle;
        }
    }
    return m;
}

} // namespace sb
