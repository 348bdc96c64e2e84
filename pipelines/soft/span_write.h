/* pipelines/soft/span_write.h: what every span kernel ends with: the depth test LESS and
 * the writes of a chunk of 8 pixels (masked at the span's end), and SPEC §2 per lane. */

#define SB_SLOW(o) ((o)->skip || (o)->normals)

/* Depth test LESS and write of pixels p .. p+n-1 (1 <= n <= 8), no skip or normals. */
static inline void put_fast(const sb_span_out *o, int p, int n, vf z, vf sh) {
    vm m;
    if (n >= 8) {
        m = vlt(z, vload(o->depth + p));
    } else {
        vm t = vtail(n);
        m = vand(vlt(z, vmaskload(o->depth + p, t)), t);
    }
    vmaskstore(o->depth + p, m, z);
    vmaskstore(o->shade + p, m, sh);
}

/* Depth test LESS and write of pixel i of the buffers: depth and shade, and where they are
 * kept (not NULL) the skip bits (bits, plus SB_SKIP_DEPTH_TIE on a near tie, won or lost)
 * and lane l of the normals nn. put_slow's lanes and the packed phong kernel's pixels
 * (span_phong.h) go through it. */
static inline __attribute__((always_inline)) void put_pixel(float *depth, float *shade, float *normals, uint8_t *skip,
                                                            uint8_t bits, size_t i, float z, float s,
                                                            const float (*nn)[8], int l) {
    float old = depth[i];
    if (z < old) {
        if (skip) {
            if (old < 1.0f && old - z < SB_DEPTH_TIE) bits |= SB_SKIP_DEPTH_TIE;
            skip[i] = bits;
        }
        depth[i] = z;
        shade[i] = s;
        if (normals && nn)
            for (int q = 0; q < 3; ++q) normals[3 * i + q] = nn[q][l];
    } else if (skip && z - old < SB_DEPTH_TIE) {
        skip[i] |= SB_SKIP_DEPTH_TIE;
    }
}

/* The same with the skip mask and normals (not the timed path): near_bits are the
 * lanes that also get SB_SKIP_NEAR_OPPOSITE. */
static void put_slow(const sb_span_out *o, int p, int n, vf z, vf sh, const vf *nrm, int near_bits) {
    float zz[8], ss[8], nn[3][8];
    vstore(zz, z);
    vstore(ss, sh);
    if (nrm)
        for (int q = 0; q < 3; ++q) vstore(nn[q], nrm[q]);
    for (int l = 0; l < n && l < 8; ++l)
        put_pixel(o->depth, o->shade, o->normals, o->skip,
                  (uint8_t)(o->bits | ((near_bits >> l) & 1 ? SB_SKIP_NEAR_OPPOSITE : 0)), (size_t)(p + l), zz[l],
                  ss[l], nrm ? nn : NULL, l);
}

/* SPEC §2 per lane; the terms whose coefficient is 0 are compiled out (kd, ks are
 * constants after inlining). The coefficients are broadcast once per span into locals:
 * read through the light pointer they would be reloaded after every store (a float
 * store may alias them). The specular power is spec_pow, in the lanes. */
typedef struct shade_c {
    vf ka, kd, ks, zero, shininess, pow_x0;
    unsigned pow_n;
} shade_c;

static inline shade_c shade_setup(const sb_light_f *lt) {
    shade_c c = {vset1(lt->ka),        vset1(lt->kd),     vset1(lt->ks), vset1(0.0f),
                 vset1(lt->shininess), vset1(lt->pow_x0), lt->pow_n};
    return c;
}

/* x^s for the light's shininess, by its plan (sb_light_f): vpowi for an integer
 * shininess up to SB_POW_INT_MAX, else exp2(s log2 x), fused (vpow01) or, for kernels
 * whose images must be the same bits in both builds (taylor), rounded (vpow01r). */
static inline __attribute__((always_inline)) vf spec_pow(vf x, vf s, vf x0, unsigned n, const int fused) {
    return n ? vpowi(x, x0, n) : fused ? vpow01(x, s) : vpow01r(x, s);
}

static inline __attribute__((always_inline)) vf shade_v(const shade_c *sc, vf nl, vf nh, const int kd, const int ks) {
    vf v = sc->ka;
    if (kd) v = vfma(sc->kd, vmax(nl, sc->zero), v);
    if (ks) v = vfma(sc->ks, spec_pow(vmax(nh, sc->zero), sc->shininess, sc->pow_x0, sc->pow_n, 1), v);
    return v;
}
