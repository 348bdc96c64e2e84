// The EA recurrence error table (see stability_table.hpp; SPEC §3, issue 6).
#include "stability_table.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "soft.h"

namespace sb {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kAnchor = 64; // SB_EA_SPAN_ANCHOR of pipelines/soft/raster.c

// kd = 1 and one light, tilted out of the normals' plane so that N.L sweeps the span
// without being symmetric in it.
sb_scene lit_scene() {
    sb_scene s{};
    s.material = {0.0, 1.0, 0.0, 32.0};
    double l[3] = {std::sin(0.4) * std::cos(0.2), std::sin(0.2), std::cos(0.4) * std::cos(0.2)};
    double h[3] = {l[0], l[1], l[2] + 1.0};
    double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    for (int i = 0; i < 3; ++i) {
        s.light_eye[i] = l[i];
        s.half_eye[i] = h[i] / hl;
    }
    s.cull = SB_CULL_NONE;
    return s;
}

// End normals at the angle theta, symmetric about +z, rotated 0.3 rad about x so that no
// component is identically zero; rounded to float32 as the span kernel receives them.
void end_normals(double theta, float a[3], float b[3]) {
    double c = std::cos(0.3), s = std::sin(0.3);
    for (int side = 0; side < 2; ++side) {
        double x = (side ? 1 : -1) * std::sin(0.5 * theta), z = std::cos(0.5 * theta);
        float *out = side ? b : a;
        out[0] = float(x);
        out[1] = float(-s * z);
        out[2] = float(c * z);
    }
}

// The slerp weights of SPEC §3 in double (as pipelines/soft/slerp.c).
struct Weights {
    double theta, inv_sin;
    int mode; // 0 sin, 1 lerp, 2 nearest
    Weights(const double a[3], const double b[3]) : theta(sb_angle_ref(a, b)), inv_sin(0), mode(0) {
        if (theta > kPi - 1e-3) mode = 2;
        else if (theta < 1e-9) mode = 1;
        else inv_sin = 1.0 / std::sin(theta);
    }
    void at(double t, double *wa, double *wb) const {
        if (mode == 2) {
            *wa = t < 0.5 ? 1.0 : 0.0;
            *wb = 1.0 - *wa;
        } else if (mode == 1) {
            *wa = 1.0 - t;
            *wb = t;
        } else {
            *wa = std::sin((1.0 - t) * theta) * inv_sin;
            *wb = std::sin(t * theta) * inv_sin;
        }
    }
};

// The four sinusoids a span carries: N.L and the normal's three components, with their
// exact values at pixel i of a span of n pixels.
struct Span {
    double a[3], b[3], l[3];
    int n;
    double omega; // the angle step per pixel
    void exact(const Weights &w, int i, double f[4]) const {
        double wa, wb;
        w.at((i + 0.5) / n, &wa, &wb);
        for (int q = 0; q < 3; ++q) f[1 + q] = wa * a[q] + wb * b[q];
        f[0] = f[1] * l[0] + f[2] * l[1] + f[3] * l[2];
    }
};

// Shipped algorithm (Reinsch form with restarts) or the plain two-term recurrence, in T.
template <class T> void run_recurrence(bool shipped, const Span &sp, const Weights &w, T *nl, T *nn) {
    T d[4] = {}, e[4] = {}, prev[4] = {};
    double h = std::sin(0.5 * sp.omega);
    T k = T(4.0 * h * h), c2 = T(2.0 * std::cos(sp.omega));
    for (int i = 0; i < sp.n; ++i) {
        if (shipped ? i % kAnchor == 0 : i < 2) {
            double f0[4], f1[4];
            sp.exact(w, i, f0);
            sp.exact(w, i + 1, f1);
            for (int p = 0; p < 4; ++p) {
                if (shipped) {
                    d[p] = T(f0[p]);
                    e[p] = T(f1[p] - f0[p]);
                } else {
                    prev[p] = i == 0 ? T(0) : d[p];
                    d[p] = T(f0[p]);
                }
            }
        } else if (!shipped) {
            for (int p = 0; p < 4; ++p) {
                T next = c2 * d[p] - prev[p];
                prev[p] = d[p];
                d[p] = next;
            }
        }
        nl[i] = d[0];
        for (int q = 0; q < 3; ++q) nn[3 * i + q] = d[1 + q];
        if (shipped)
            for (int p = 0; p < 4; ++p) {
                d[p] += e[p];
                e[p] -= k * d[p];
            }
    }
}

} // namespace

const std::vector<int> &stability_spans() {
    static const std::vector<int> v{16, 64, 256, 1024, 4096, 16384};
    return v;
}

const std::vector<double> &stability_angles() {
    static const std::vector<double> v{1e-6, 1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 3.0, 179.0 * kPi / 180.0};
    return v;
}

StabilityRow stability_cell(const std::string &method, const std::string &precision, int span_px,
                            double angle_rad) {
    if (method != "shipped" && method != "two-term") throw std::invalid_argument("method " + method);
    if (precision != "float32" && precision != "float64") throw std::invalid_argument("precision " + precision);
    if (span_px < 2) throw std::invalid_argument("span_px < 2");
    sb_scene scene = lit_scene();
    float af[3], bf[3];
    end_normals(angle_rad, af, bf);
    Span sp;
    for (int q = 0; q < 3; ++q) {
        sp.a[q] = af[q];
        sp.b[q] = bf[q];
        sp.l[q] = scene.light_eye[q];
    }
    sp.n = span_px;
    Weights w(sp.a, sp.b);
    sp.omega = w.mode == 0 ? w.theta / span_px : 0.0;

    const size_t n = size_t(span_px);
    std::vector<double> shade(n), normal(3 * n);
    bool shipped = method == "shipped";
    if (precision == "float32") {
        std::vector<float> nl(n), nn(3 * n), depth(n);
        if (shipped) {
            // The real kernel: it writes the shade, not N.L; kd = 1, ka = ks = 0.
            sb_soft_ea_span(&scene, af, bf, 0.0, double(span_px), 0, span_px, nl.data(), nn.data(),
                            depth.data());
            for (size_t i = 0; i < n; ++i) shade[i] = nl[i];
        } else {
            run_recurrence<float>(false, sp, w, nl.data(), nn.data());
            for (size_t i = 0; i < n; ++i) shade[i] = std::max(0.0f, nl[i]);
        }
        for (size_t i = 0; i < 3 * n; ++i) normal[i] = nn[i];
    } else {
        std::vector<double> nl(n);
        run_recurrence<double>(shipped, sp, w, nl.data(), normal.data());
        for (size_t i = 0; i < n; ++i) shade[i] = std::max(0.0, nl[i]);
    }

    StabilityRow r;
    r.method = method;
    r.precision = precision;
    r.span_px = span_px;
    r.angle_rad = angle_rad;
    r.restart_px = shipped ? kAnchor : 0;
    double sum = 0, sum_n = 0;
    for (int i = 0; i < span_px; ++i) {
        double ref[3];
        sb_slerp_ref(sp.a, sp.b, (i + 0.5) / span_px, ref);
        double es = std::fabs(shade[i] - sb_shade_ref(&scene, ref)), en = 0;
        for (int q = 0; q < 3; ++q) en += (normal[3 * i + q] - ref[q]) * (normal[3 * i + q] - ref[q]);
        en = std::sqrt(en);
        if (!std::isfinite(es)) es = INFINITY;
        if (!std::isfinite(en)) en = INFINITY;
        r.max_err = std::max(r.max_err, es);
        r.max_normal_err = std::max(r.max_normal_err, en);
        sum += es * es;
        sum_n += en * en;
    }
    r.rms_err = std::sqrt(sum / span_px);
    r.rms_normal_err = std::sqrt(sum_n / span_px);
    return r;
}

std::vector<StabilityRow> stability_table() {
    std::vector<StabilityRow> rows;
    for (const char *method : {"shipped", "two-term"})
        for (const char *precision : {"float32", "float64"})
            for (int span : stability_spans())
                for (double angle : stability_angles())
                    rows.push_back(stability_cell(method, precision, span, angle));
    return rows;
}

void write_stability_csv(const std::string &path, const std::vector<StabilityRow> &rows) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << "schema_version,method,precision,span_px,angle_rad,angle_deg,restart_px,"
           "max_err,rms_err,max_normal_err,rms_normal_err,error_measure,simd\n";
    char buf[512];
    for (const StabilityRow &r : rows) {
        std::snprintf(buf, sizeof buf, "%d,%s,%s,%d,%.17g,%.10g,%d,%.6e,%.6e,%.6e,%.6e,%s,%s\n",
                      kStabilitySchema, r.method.c_str(), r.precision.c_str(), r.span_px, r.angle_rad,
                      r.angle_rad * 180.0 / kPi, r.restart_px, r.max_err, r.rms_err, r.max_normal_err,
                      r.rms_normal_err, "shade_kd1;normal_l2",
                      r.method == "shipped" && r.precision == "float32" ? sb_soft_simd_level() : "-");
        out << buf;
    }
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed");
}

} // namespace sb
