/* pipelines/soft/span_phong.h: phong's span (SPEC §3): the linear normal, N.L, N.H and
 * |n|^2 stepped about kc, the span point nearest the minimum of |n|^2 (sb_phong_span in
 * span.h; raster.c sets it up in double per row), then normalized by rsqrt and shaded. */

static inline __attribute__((always_inline)) void phong_loop(const sb_light_f *lt, const sb_span_out *o,
                                                             const sb_phong_span *ps, const int kd, const int ks,
                                                             const int slow) {
    int n = o->i1 - o->i0;
    vf k = viota(), K = vset1(ps->K), eight = vset1(8.0f);
    vf z0 = vset1(o->z0), dz = vset1(o->dz);
    vf nlc = vset1(ps->nlc), dnl = vset1(ps->dnl), nhc = vset1(ps->nhc), dnh = vset1(ps->dnh);
    vf m = vset1(ps->m), cc = vset1(ps->c), f = vset1(ps->f), g2 = vset1(ps->g2);
    shade_c sc = shade_setup(lt);
    for (int c = 0; c < n; c += 8, k = vadd(k, eight)) {
        SB_GATE_SLOW(SOFT_PHONG, 1);           /* gate-power builds only (gate_slowdown.h) */
        vf u = vsub(vsub(k, K), f);            /* k - K is exact: both lie in [0, 16384] */
        vf len2 = vfma(vfma(cc, u, g2), u, m); /* sb_phong_span: every term >= 0 */
        vf inv = vrsqrt(len2);
        vf nl = kd ? vmul(vfma(u, dnl, nlc), inv) : nlc;
        vf nh = ks ? vmul(vfma(u, dnh, nhc), inv) : nhc;
        vf sh = shade_v(&sc, nl, nh, kd, ks);
        vf z = vfma(k, dz, z0);
        int tail = n - c;
        int tiny = vbits(vand(vlt(len2, vset1(1e-12f)), vtail(tail < 8 ? tail : 8)));
        if (!slow && !tiny) {
            put_fast(o, o->i0 + c, tail, z, sh);
            continue;
        }
        /* The normals, the skip bits, and the project rule where |n|^2 < 1e-12: the
         * normal of the vertex with the largest barycentric weight (SPEC §3). */
        vf nrm[3];
        for (int q = 0; q < 3; ++q) nrm[q] = vmul(vfma(u, vset1(ps->dn[q]), vset1(ps->nc[q])), inv);
        if (tiny) {
            float s8[8], nn[3][8];
            vstore(s8, sh);
            for (int q = 0; q < 3; ++q) vstore(nn[q], nrm[q]);
            for (int l = 0; l < 8; ++l) {
                if (!((tiny >> l) & 1)) continue;
                float nv[3];
                ps->nearest(ps->nearest_ctx, o->i0 + c + l, nv);
                float a = nv[0] * lt->l[0] + nv[1] * lt->l[1] + nv[2] * lt->l[2];
                float b = nv[0] * lt->h[0] + nv[1] * lt->h[1] + nv[2] * lt->h[2];
                s8[l] = sb_shade_terms(lt, a, b);
                for (int q = 0; q < 3; ++q) nn[q][l] = nv[q];
            }
            sh = vload(s8);
            for (int q = 0; q < 3; ++q) nrm[q] = vload(nn[q]);
        }
        put_slow(o, o->i0 + c, tail, z, sh, nrm, vbits(vlt(len2, vset1(1e-6f))));
    }
}

/* Each case calls the loop with constant flags, so that the compiler drops the unused
 * terms from it. k_taylor (span_taylor.h) dispatches alike on purpose: each interpolant's
 * kernel stays in its own file (STYLE.md 2), and the two loops differ. */
static void k_phong(const sb_light_f *lt, const sb_span_out *o, const sb_phong_span *ps) {
    if (SB_SLOW(o)) phong_loop(lt, o, ps, lt->use_kd, lt->use_ks, 1);
    else if (lt->use_kd && !lt->use_ks) phong_loop(lt, o, ps, 1, 0, 0);
    else if (!lt->use_kd && lt->use_ks) phong_loop(lt, o, ps, 0, 1, 0);
    else if (lt->use_kd && lt->use_ks) phong_loop(lt, o, ps, 1, 1, 0);
    else phong_loop(lt, o, ps, 0, 0, 0);
}

/* ------------------------------------------------ a triangle's rows at once (issue 15) */

/* The lanes of the packed pixels: x and y offsets from the origin pixel, the index k in
 * the row's span and the row's depth z0 (one array each), and the pixel's index. */
#define SB_PHONG_PACK 64
typedef struct phong_pack {
    float dx[SB_PHONG_PACK + 8], dy[SB_PHONG_PACK + 8], k[SB_PHONG_PACK + 8], z0[SB_PHONG_PACK + 8];
    int32_t at[SB_PHONG_PACK + 8];
} phong_pack;

static inline vf chan_at(const float f[3], vf dx, vf dy) {
    return vfma(dy, vset1(f[2]), vfma(dx, vset1(f[1]), vset1(f[0])));
}

/* Shades lanes [0, count) of the pack and writes them, 8 at a time. The lanes are distinct
 * pixels of one triangle, so no two of a chunk meet in the depth test. */
static inline __attribute__((always_inline)) void phong_pack_run(const sb_light_f *lt, const sb_phong_tri *p,
                                                                 const phong_pack *pk, int count, const int kd,
                                                                 const int ks, const int slow) {
    shade_c sc = shade_setup(lt);
    vf dz = vset1(p->dz);
    for (int c = 0; c < count; c += 8) {
        vf dx = vload(pk->dx + c), dy = vload(pk->dy + c);
        vf z = vfma(vload(pk->k + c), dz, vload(pk->z0 + c)); /* the span path's depth */
        vf n0 = chan_at(p->f[0], dx, dy), n1 = chan_at(p->f[1], dx, dy), n2 = chan_at(p->f[2], dx, dy);
        vf len2 = vfma(n2, n2, vfma(n1, n1, vmul(n0, n0))); /* >= 1/4: tri_phong_pack */
        vf inv = vrsqrt(len2);
        vf nl = kd ? vmul(chan_at(p->f[3], dx, dy), inv) : len2;
        vf nh = ks ? vmul(chan_at(p->f[4], dx, dy), inv) : len2;
        vf sh = shade_v(&sc, nl, nh, kd, ks);
        float zz[8], ss[8], nn[3][8];
        vstore(zz, z);
        vstore(ss, sh);
        if (slow) { /* |n| >= 1/2: no lane gets SB_SKIP_NEAR_OPPOSITE */
            vstore(nn[0], vmul(n0, inv));
            vstore(nn[1], vmul(n1, inv));
            vstore(nn[2], vmul(n2, inv));
        }
        int m = count - c < 8 ? count - c : 8;
        for (int l = 0; l < m; ++l)
            put_pixel(p->depth, p->shade, slow ? p->normals : NULL, slow ? p->skip : NULL, p->bits,
                      (size_t)pk->at[c + l], zz[l], ss[l], nn, l);
    }
}

/* Packs the rows' pixels (a row's chunk of 8 is stored whole, and the next row's pixels
 * overwrite its lanes past the span's end) and runs each full pack. */
static inline __attribute__((always_inline)) void phong_tri_loop(const sb_light_f *lt, const sb_phong_tri *p,
                                                                 const int kd, const int ks, const int slow) {
    phong_pack pk;
    int count = 0;
    vf iota = viota();
    for (int r = 0; r < p->nrows; ++r) {
        const sb_phong_row *row = &p->rows[r];
        vf dy = vset1((float)(row->j - p->oy)), z0 = vset1(row->z0);
        int32_t base = row->j * p->width;
        for (int i = row->i0; i < row->i1; i += 8) {
            SB_GATE_SLOW(SOFT_PHONG, 1); /* gate-power builds only: the span path's units */
            int len = row->i1 - i < 8 ? row->i1 - i : 8;
            vstore(pk.dx + count, vadd(iota, vset1((float)(i - p->ox))));
            vstore(pk.dy + count, dy);
            vstore(pk.k + count, vadd(iota, vset1((float)(i - row->i0))));
            vstore(pk.z0 + count, z0);
            for (int l = 0; l < 8; ++l) pk.at[count + l] = base + i + l;
            count += len;
            if (count >= SB_PHONG_PACK) {
                int full = count & ~7;
                phong_pack_run(lt, p, &pk, full, kd, ks, slow);
                count -= full; /* at most 7 lanes carry over */
                memmove(pk.dx, pk.dx + full, sizeof(float) * (size_t)count);
                memmove(pk.dy, pk.dy + full, sizeof(float) * (size_t)count);
                memmove(pk.k, pk.k + full, sizeof(float) * (size_t)count);
                memmove(pk.z0, pk.z0 + full, sizeof(float) * (size_t)count);
                memmove(pk.at, pk.at + full, sizeof(int32_t) * (size_t)count);
            }
        }
    }
    if (count) {
        /* The last chunk's lanes past count: the origin's values, so that every lane it
         * computes is defined (none of them is written). */
        vf zero = vset1(0.0f);
        vstore(pk.dx + count, zero);
        vstore(pk.dy + count, zero);
        vstore(pk.k + count, zero);
        vstore(pk.z0 + count, zero);
        phong_pack_run(lt, p, &pk, count, kd, ks, slow);
    }
}

static void k_phong_tri(const sb_light_f *lt, const sb_phong_tri *p) {
    if (p->skip || p->normals) phong_tri_loop(lt, p, lt->use_kd, lt->use_ks, 1);
    else if (lt->use_kd && !lt->use_ks) phong_tri_loop(lt, p, 1, 0, 0);
    else if (!lt->use_kd && lt->use_ks) phong_tri_loop(lt, p, 0, 1, 0);
    else if (lt->use_kd && lt->use_ks) phong_tri_loop(lt, p, 1, 1, 0);
    else phong_tri_loop(lt, p, 0, 0, 0);
}
