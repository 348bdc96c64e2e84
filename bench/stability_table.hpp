// bench/stability_table.hpp: the EA span recurrence's error against the exact slerp
// (SPEC §3; issue 6), for `shadebench stability` and the hard-case tests.
//
// One cell is one span of span_px pixels (centres i + 1/2 of [0, span_px)) whose end
// normals make the angle angle_rad. The methods:
//   shipped  the C path's kernel: Reinsch's difference form n += e, e -= k n with
//            k = 4 sin^2(w/2), restarted from a double evaluation every 64 px.
//            float32 runs the real kernel through sb_soft_ea_span; float64 is the same
//            algorithm written here in double.
//   two-term the plain Chebyshev recurrence n[k+1] = 2 cos(w) n[k] - n[k-1] (Barrera,
//            Hast and Bengtsson 2004), started from two exact values, no restarts.
// Errors: max_err / rms_err on the shade (kd = 1, one light, so N.L sweeps the span),
// max_normal_err / rms_normal_err on the normal (Euclidean norm of the difference),
// both against sb_slerp_ref / sb_shade_ref in double on the same (float32) end normals.
#pragma once

#include <string>
#include <vector>

namespace sb {

struct StabilityRow {
    std::string method;    // "shipped" or "two-term"
    std::string precision; // "float32" or "float64"
    int span_px = 0;
    double angle_rad = 0;
    int restart_px = 0;    // 0: no restarts
    double max_err = 0, rms_err = 0;               // on the shade
    double max_normal_err = 0, rms_normal_err = 0; // on the unit normal
};

constexpr int kStabilitySchema = 1;
const std::vector<int> &stability_spans();      // 16 ... 16384
const std::vector<double> &stability_angles();  // 1e-6 ... 179 degrees, in rad

StabilityRow stability_cell(const std::string &method, const std::string &precision, int span_px,
                            double angle_rad);
// Every method x precision x span x angle.
std::vector<StabilityRow> stability_table();
// Throws std::runtime_error("PATH: reason").
void write_stability_csv(const std::string &path, const std::vector<StabilityRow> &rows);

} // namespace sb
