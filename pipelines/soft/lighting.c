/* Lighting, SPEC §2: shade(N) = ka + kd max(0, N.L) + ks max(0, N.H)^shininess. */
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
}

double sb_shade_ref(const sb_scene *scene, const double n[3]) {
    const sb_material *m = &scene->material;
    double v = m->ka;
    if (m->kd != 0.0) {
        double nl = n[0] * scene->light_eye[0] + n[1] * scene->light_eye[1] +
                    n[2] * scene->light_eye[2];
        v += m->kd * (nl > 0.0 ? nl : 0.0);
    }
    if (m->ks != 0.0) {
        double nh = n[0] * scene->half_eye[0] + n[1] * scene->half_eye[1] +
                    n[2] * scene->half_eye[2];
        if (nh > 0.0) v += m->ks * pow(nh, m->shininess);
    }
    return v;
}
