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

/* The same with the skip mask and normals (not the timed path): near_bits are the
 * lanes that also get SB_SKIP_NEAR_OPPOSITE. */
static void put_slow(const sb_span_out *o, int p, int n, vf z, vf sh, const vf *nrm, int near_bits) {
    float zz[8], ss[8], nn[3][8];
    vstore(zz, z);
    vstore(ss, sh);
    if (nrm)
        for (int q = 0; q < 3; ++q) vstore(nn[q], nrm[q]);
    for (int l = 0; l < n && l < 8; ++l) {
        int i = p + l;
        float old = o->depth[i];
        if (zz[l] < old) {
            if (o->skip) {
                uint8_t b = (uint8_t)(o->bits | ((near_bits >> l) & 1 ? SB_SKIP_NEAR_OPPOSITE : 0));
                if (old < 1.0f && old - zz[l] < SB_DEPTH_TIE) b |= SB_SKIP_DEPTH_TIE;
                o->skip[i] = b;
            }
            o->depth[i] = zz[l];
            o->shade[i] = ss[l];
            if (o->normals && nrm)
                for (int q = 0; q < 3; ++q) o->normals[3 * (size_t)i + q] = nn[q][l];
        } else if (o->skip && zz[l] - old < SB_DEPTH_TIE) {
            o->skip[i] |= SB_SKIP_DEPTH_TIE;
        }
    }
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
