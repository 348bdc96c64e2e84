/* Lighting, SPEC §2, in the form the span loops use: float coefficients and vectors, and
 * which terms run (a term whose coefficient is 0 is not computed). The double form,
 * sb_shade_ref, is in ../shading.c. */
#include <math.h>

#include "soft_internal.h"

void sb_light_setup(const sb_scene *scene, sb_light_f *out) {
    const sb_material *m = &scene->material;
    out->ka = (float)m->ka;
    out->kd = (float)m->kd;
    out->ks = (float)m->ks;
    out->shininess = (float)m->shininess;
    for (int i = 0; i < 3; ++i) {
        out->l[i] = (float)scene->light_eye[i];
        out->h[i] = (float)scene->half_eye[i];
    }
    out->use_kd = m->kd != 0.0;
    out->use_ks = m->ks != 0.0;
    sb_pow_plan(out->shininess, &out->pow_n, &out->pow_x0);
}

/* Binary powering takes bitlength(n) - 1 squarings and popcount(n) - 1 products, two
 * double multiplications each per 8 lanes: at most 36 for n <= 1024 (n = 1023), and 8
 * conversions and selects, against about 45 operations for exp2(s log2 x). Its error is
 * the final rounding to float (the double products add a relative n 2^-53 at most), so it
 * is within 1 ulp of powf. */
void sb_pow_plan(float s, unsigned *n, float *x0) {
    *n = 0;
    *x0 = 0.0f;
    if (!(s >= 1.0f && s <= (float)SB_POW_INT_MAX && s == floorf(s))) return;
    *n = (unsigned)s;
    double t = exp2(-150.0 / (double)*n);
    float f = (float)t;
    if ((double)f > t) f = nextafterf(f, 0.0f);
    *x0 = f;
}
