// meshes/mesh_io.cpp: mesh files through OpenMesh's readers, validation, normals;
// the generator entry point. See README.md for the rules written down here.
//
// OpenMesh's readers parse into our own importer (a BaseImporter), a face soup, not into
// a halfedge TriMesh. A TriMesh cannot hold non-manifold input: its importer silently
// duplicates the vertices of a "complex edge/vertex" face and drops faces with repeated
// or invalid indices. Reading the soup keeps the file's data as it is, and our checks
// report what is wrong with it instead of OpenMesh altering it.
#include "mesh_io.hpp"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <cmath>
#include <cstring>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "generators.hpp"
#include "mesh_errors.hpp"
#include "prescan.hpp"

namespace sb {
namespace {

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
namespace omio = OpenMesh::IO;

[[noreturn]] void fail(const std::string &path, const std::string &what)
{
    throw InputError(path + ": " + what);
}

// The file as OpenMesh's reader delivered it.
struct Soup {
    std::vector<double> positions;        // 3 per vertex
    std::vector<float> vertex_normals;    // 3 per vertex, or empty
    size_t vertex_normal_count = 0;       // vertices given a normal
    std::vector<uint32_t> corners;        // polygon corners, in file order
    std::vector<uint32_t> face_start;     // empty while every face is a triangle
    std::vector<float> corner_normals;    // OBJ per-corner normals (NaN = none), or empty
    size_t faces = 0;
    uint64_t index_sum = 0;
};

class SoupImporter : public omio::BaseImporter {
public:
    SoupImporter(Soup &s, const std::string &path, const PreScan &scan, bool corner_normals)
        : s_(s), path_(path), corner_mode_(corner_normals),
          // Upper bounds: OpenMesh's STL reader merges vertices, so never more than 3/face.
          max_vertices_(scan.exact ? scan.vertices : std::max(scan.vertices, 3 * scan.faces) + 3),
          max_faces_(scan.faces + 1) {}

    VertexHandle add_vertex(const OpenMesh::Vec3f &p) override { return add(p[0], p[1], p[2]); }
    VertexHandle add_vertex(const OpenMesh::Vec3d &p) override { return add(p[0], p[1], p[2]); }
    VertexHandle add_vertex() override { return add(0, 0, 0); }

    FaceHandle add_face(const VHandles &v) override
    {
        const size_t f = s_.faces;
        if (f >= max_faces_)
            fail(path_, "OpenMesh's reader delivered more faces than the file declares (" + std::to_string(f) + ")");
        if (v.size() < 3)
            fail(path_, "face " + std::to_string(f) + " has " + std::to_string(v.size()) + " vertices");
        const size_t n = s_.positions.size() / 3;
        for (VertexHandle h : v)
            if (h.idx() < 0 || size_t(h.idx()) >= n)
                fail(path_, "face " + std::to_string(f) + " has vertex index " + std::to_string(h.idx()) +
                                " out of range (" + std::to_string(n) + " vertices)");
        if (v.size() != 3 && s_.face_start.empty()) {
            s_.face_start.reserve(f + 2);
            for (size_t i = 0; i <= f; ++i)
                s_.face_start.push_back(uint32_t(3 * i));
        }
        if (s_.corners.size() + v.size() > UINT32_MAX)
            fail(path_, "more than 2^32 face corners");
        for (VertexHandle h : v) {
            s_.corners.push_back(uint32_t(h.idx()));
            s_.index_sum += uint64_t(h.idx());
        }
        if (!s_.face_start.empty())
            s_.face_start.push_back(uint32_t(s_.corners.size()));
        if (corner_mode_ && !pending_.empty()) {
            if (s_.corner_normals.empty())
                s_.corner_normals.assign(3 * (s_.corners.size() - v.size()), NAN);
            s_.corner_normals.resize(3 * s_.corners.size(), NAN);
            for (size_t k = 0; k < v.size(); ++k)
                for (auto &pn : pending_)
                    if (pn.first == v[k].idx())
                        std::copy(pn.second.begin(), pn.second.end(),
                                  s_.corner_normals.end() - 3 * (v.size() - k));
            pending_.clear();
        } else if (!s_.corner_normals.empty()) {
            s_.corner_normals.resize(3 * s_.corners.size(), NAN);
        }
        ++s_.faces;
        return FaceHandle(int(f));
    }

    // OpenMesh's PLY reader adds a vertex and sets its point afterwards.
    void set_point(VertexHandle h, const OpenMesh::Vec3f &p) override
    {
        if (h.idx() < 0 || size_t(h.idx()) >= s_.positions.size() / 3)
            return;
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            fail(path_, "vertex " + std::to_string(h.idx()) + " has a non-finite coordinate");
        std::copy(p.data(), p.data() + 3, &s_.positions[3 * size_t(h.idx())]);
    }
    void set_normal(VertexHandle h, const OpenMesh::Vec3f &n) override { normal(h, n[0], n[1], n[2]); }
    void set_normal(VertexHandle h, const OpenMesh::Vec3d &n) override { normal(h, n[0], n[1], n[2]); }

    void reserve(unsigned int nv, unsigned int, unsigned int nf) override
    {
        // Declared counts are checked against the file size by the pre-scan; still clamp.
        s_.positions.reserve(3 * std::min<size_t>(nv, max_vertices_));
        s_.corners.reserve(3 * std::min<size_t>(nf, max_faces_));
    }

    // The rest of the interface carries data we do not use.
    HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
    FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f> &) override {}
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f> &) override {}
    void set_face_texindex(FaceHandle, int) override {}
    void set_halfedge(VertexHandle, HalfedgeHandle) override {}
    void set_color(VertexHandle, const OpenMesh::Vec3uc &) override {}
    void set_color(VertexHandle, const OpenMesh::Vec4uc &) override {}
    void set_color(VertexHandle, const OpenMesh::Vec3f &) override {}
    void set_color(VertexHandle, const OpenMesh::Vec4f &) override {}
    void set_texcoord(VertexHandle, const OpenMesh::Vec2f &) override {}
    void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_next(HalfedgeHandle, HalfedgeHandle) override {}
    void set_face(HalfedgeHandle, FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f &) override {}
    void set_texcoord(VertexHandle, const OpenMesh::Vec3f &) override {}
    void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f &) override {}
    void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f &) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_normal(FaceHandle, const OpenMesh::Vec3f &) override {}
    void set_normal(FaceHandle, const OpenMesh::Vec3d &) override {}
    void set_color(FaceHandle, const OpenMesh::Vec3uc &) override {}
    void set_color(FaceHandle, const OpenMesh::Vec4uc &) override {}
    void set_color(FaceHandle, const OpenMesh::Vec3f &) override {}
    void set_color(FaceHandle, const OpenMesh::Vec4f &) override {}
    void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void add_texture_information(int, std::string) override {}
    size_t n_vertices() const override { return s_.positions.size() / 3; }
    size_t n_faces() const override { return s_.faces; }
    size_t n_edges() const override { return 0; }

private:
    VertexHandle add(double x, double y, double z)
    {
        const size_t i = s_.positions.size() / 3;
        if (i >= max_vertices_)
            fail(path_, "OpenMesh's reader delivered more vertices than the file declares (" + std::to_string(i) + ")");
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            fail(path_, "vertex " + std::to_string(i) + " has a non-finite coordinate");
        s_.positions.insert(s_.positions.end(), {x, y, z});
        return VertexHandle(int(i));
    }

    void normal(VertexHandle h, double x, double y, double z)
    {
        const size_t n = s_.positions.size() / 3;
        if (h.idx() < 0 || size_t(h.idx()) >= n)
            return; // a reader's bookkeeping error; the face check reports bad indices
        const double len2 = x * x + y * y + z * z;
        if (!std::isfinite(len2))
            fail(path_, "vertex " + std::to_string(h.idx()) + " has a non-finite normal");
        if (!(len2 > 1e-24))
            fail(path_, "vertex " + std::to_string(h.idx()) + " has a zero-length normal");
        if (corner_mode_) {
            pending_.push_back({h.idx(), {float(x), float(y), float(z)}});
            return;
        }
        if (s_.vertex_normals.empty())
            s_.vertex_normals.assign(3 * std::max(n, s_.positions.capacity() / 3), NAN);
        if (s_.vertex_normals.size() < 3 * n)
            s_.vertex_normals.resize(3 * n, NAN);
        float *dst = &s_.vertex_normals[3 * size_t(h.idx())];
        if (std::isnan(dst[0]))
            ++s_.vertex_normal_count;
        dst[0] = float(x), dst[1] = float(y), dst[2] = float(z);
    }

    Soup &s_;
    const std::string &path_;
    bool corner_mode_;
    size_t max_vertices_, max_faces_;
    std::vector<std::pair<int, std::array<float, 3>>> pending_; // OBJ: normals of the next face's corners
};

double now_s()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

MeshFormat format_of(const std::string &path)
{
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        fail(path, "no file extension to tell the mesh format (.off, .obj, .ply, .stl)");
    std::string ext = path.substr(dot + 1);
    for (char &c : ext)
        c = char(std::tolower((unsigned char)c));
    if (ext == "off") return MeshFormat::off;
    if (ext == "obj") return MeshFormat::obj;
    if (ext == "ply") return MeshFormat::ply;
    if (ext == "stl" || ext == "stla" || ext == "stlb") return MeshFormat::stl;
    fail(path, "unknown mesh format '." + ext + "' (OFF, OBJ, PLY and STL are read)");
}

struct V3 {
    double x, y, z;
};
V3 sub(const double *a, const double *b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }

// The interior angle at corner k of triangle t (atan2 form: stable for thin triangles).
double corner_angle(const double *p, const uint32_t *t, int k)
{
    const double *a = p + 3 * size_t(t[k]), *b = p + 3 * size_t(t[(k + 1) % 3]), *c = p + 3 * size_t(t[(k + 2) % 3]);
    const V3 u = sub(b, a), v = sub(c, a);
    return std::atan2(norm(cross(u, v)), dot(u, v));
}

// Unit face normal, or {0,0,0} for a zero-area triangle.
V3 face_normal(const double *p, const uint32_t *t)
{
    const V3 n = cross(sub(p + 3 * size_t(t[1]), p + 3 * size_t(t[0])), sub(p + 3 * size_t(t[2]), p + 3 * size_t(t[0])));
    const double len = norm(n);
    if (!(len > 0) || !std::isfinite(len))
        return {0, 0, 0};
    return {n.x / len, n.y / len, n.z / len};
}

std::string count_msg(size_t n, const char *what, size_t first_face, const char *suffix)
{
    return std::to_string(n) + " " + what + " (first: face " + std::to_string(first_face) + ")" + suffix;
}

// Zero-area and duplicate faces, non-manifold edges, inconsistent orientation: warnings,
// with counts and the first face (file numbering). The mesh is kept as it is.
void check_topology(const std::vector<uint32_t> &tris, const std::vector<double> &pos,
                    const std::vector<uint32_t> &tri_face, std::vector<std::string> &warnings)
{
    const size_t nt = tris.size() / 3;
    auto face_of = [&](size_t t) { return tri_face.empty() ? t : size_t(tri_face[t]); };
    size_t zero = 0, first_zero = 0;
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t *v = &tris[3 * t];
        const V3 n = cross(sub(&pos[3 * size_t(v[1])], &pos[3 * size_t(v[0])]), sub(&pos[3 * size_t(v[2])], &pos[3 * size_t(v[0])]));
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || !(norm(n) > 0))
            if (zero++ == 0)
                first_zero = face_of(t);
    }
    if (zero)
        warnings.push_back(count_msg(zero, "zero-area triangles", first_zero, "; kept (the rasterizer drops them)"));

    {   // Duplicates: the same three vertices, in any order or orientation.
        std::vector<std::array<uint32_t, 4>> keys(nt);
        for (size_t t = 0; t < nt; ++t) {
            std::array<uint32_t, 3> v = {tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]};
            std::sort(v.begin(), v.end());
            keys[t] = {v[0], v[1], v[2], uint32_t(t)};
        }
        std::sort(keys.begin(), keys.end());
        size_t dup = 0, first = SIZE_MAX;
        for (size_t i = 1; i < nt; ++i)
            if (keys[i][0] == keys[i - 1][0] && keys[i][1] == keys[i - 1][1] && keys[i][2] == keys[i - 1][2])
                ++dup, first = std::min(first, face_of(keys[i][3]));
        if (dup)
            warnings.push_back(count_msg(dup, "duplicate triangles", first, "; kept"));
    }

    // Directed edges a->b, sorted: an undirected edge with more than two uses is
    // non-manifold; one used twice in the same direction has inconsistent orientation.
    std::vector<uint64_t> he;
    he.reserve(3 * nt);
    for (size_t t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = tris[3 * t + k], b = tris[3 * t + (k + 1) % 3];
            if (a != b)
                he.push_back(uint64_t(a) << 32 | b);
        }
    std::sort(he.begin(), he.end());
    size_t nonmanifold = 0, flipped = 0, boundary = 0;
    auto uses = [&](uint64_t key) {
        auto r = std::equal_range(he.begin(), he.end(), key);
        return size_t(r.second - r.first);
    };
    for (size_t i = 0; i < he.size();) {
        size_t j = i;
        while (j < he.size() && he[j] == he[i])
            ++j;
        const uint32_t a = uint32_t(he[i] >> 32), b = uint32_t(he[i]);
        const size_t ab = j - i, ba = uses(uint64_t(b) << 32 | a);
        if (a < b || ba == 0) { // count each undirected edge once
            if (ab + ba > 2)
                ++nonmanifold;
            else if (ab == 2 || ba == 2)
                ++flipped;
            else if (ab + ba == 1)
                ++boundary;
        }
        i = j;
    }
    if (nonmanifold)
        warnings.push_back(std::to_string(nonmanifold) + " non-manifold edges (used by more than two triangles); kept");
    if (flipped)
        warnings.push_back(std::to_string(flipped) +
                           " edges with inconsistent orientation (both triangles run the same way); kept as in the file, "
                           "so back-face culling may drop some of them");
    (void)boundary; // open meshes (holes) are legitimate: not a warning
}

// The corners (indices into tris) of each vertex, in CSR form: vertex v's corners are
// corners[start[v] .. start[v+1]).
void corners_by_vertex(const std::vector<uint32_t> &tris, size_t nv, std::vector<uint32_t> &start,
                       std::vector<uint32_t> &corners)
{
    start.assign(nv + 1, 0);
    corners.assign(tris.size(), 0);
    for (uint32_t v : tris)
        ++start[v + 1];
    for (size_t i = 0; i < nv; ++i)
        start[i + 1] += start[i];
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t c = 0; c < tris.size(); ++c)
        corners[fill[tris[c]]++] = uint32_t(c);
}

// Per-corner normals -> MeshData vertices: one output vertex per distinct (vertex, normal).
void emit(MeshData &m, const std::vector<double> &pos, size_t nv, const std::vector<uint32_t> &tris,
          const std::vector<double> &cn)
{
    // Corners grouped by vertex, so duplicates are searched among a vertex's own corners.
    std::vector<uint32_t> start, order;
    corners_by_vertex(tris, nv, start, order);
    m.indices.assign(tris.size(), 0);
    m.positions.reserve(3 * nv);
    m.normals.reserve(3 * nv);
    for (size_t v = 0; v < nv; ++v) {
        const size_t first_out = m.positions.size() / 3;
        for (uint32_t k = start[v]; k < start[v + 1]; ++k) {
            const uint32_t c = order[k];
            const double *n = &cn[3 * size_t(c)];
            size_t out = SIZE_MAX;
            for (size_t o = first_out; o < m.positions.size() / 3; ++o)
                if (std::memcmp(&m.normals[3 * o], n, 3 * sizeof(double)) == 0) {
                    out = o;
                    break;
                }
            if (out == SIZE_MAX) {
                out = m.positions.size() / 3;
                m.positions.insert(m.positions.end(), &pos[3 * v], &pos[3 * v] + 3);
                m.normals.insert(m.normals.end(), n, n + 3);
            }
            m.indices[c] = uint32_t(out);
        }
    }
}

bool normalize_into(V3 s, double *out)
{
    const double len = norm(s);
    if (!(len > 0) || !std::isfinite(len))
        return false;
    out[0] = s.x / len, out[1] = s.y / len, out[2] = s.z / len;
    return true;
}

void build_mesh(MeshData &m, Soup &s, const MeshOptions &opt, const std::string &path)
{
    const size_t nv = s.positions.size() / 3;
    // Polygons are fanned from their first corner: (c0, ci, ci+1).
    std::vector<uint32_t> tris, tri_face, tri_corner;
    const bool polygons = !s.face_start.empty();
    if (!polygons) {
        tris = std::move(s.corners);
    } else {
        for (size_t f = 0; f + 1 < s.face_start.size(); ++f)
            for (uint32_t c = s.face_start[f] + 1; c + 1 < s.face_start[f + 1]; ++c) {
                tris.insert(tris.end(), {s.corners[s.face_start[f]], s.corners[c], s.corners[c + 1]});
                tri_face.push_back(uint32_t(f));
                if (!s.corner_normals.empty())
                    tri_corner.insert(tri_corner.end(), {s.face_start[f], c, c + 1});
            }
        if (tris.size() > UINT32_MAX)
            fail(path, "more than 2^32 triangle corners after fanning polygons");
        std::vector<uint32_t>().swap(s.corners);
        m.warnings.push_back(std::to_string(s.faces) + " faces include polygons; fanned into " +
                             std::to_string(tris.size() / 3) + " triangles from each polygon's first corner");
    }
    check_topology(tris, s.positions, tri_face, m.warnings);

    const size_t nt = tris.size() / 3;
    const bool file_vn = !s.vertex_normals.empty() && !opt.crease_deg;
    if (!s.vertex_normals.empty() && s.vertex_normal_count < nv && !opt.crease_deg)
        m.warnings.push_back(std::to_string(nv - s.vertex_normal_count) +
                             " vertices have no normal in the file; computed (angle-weighted)");
    if (!s.vertex_normals.empty() && opt.crease_deg)
        m.warnings.push_back("crease_deg is set: the file's vertex normals are replaced by computed ones");

    // Angle-weighted vertex normals (Thürmer & Wüthrich 1998): each incident triangle's
    // unit normal weighted by its interior angle at the vertex.
    std::vector<double> smooth(3 * nv, 0.0);
    for (size_t t = 0; t < nt; ++t) {
        const V3 n = face_normal(s.positions.data(), &tris[3 * t]);
        for (int k = 0; k < 3; ++k) {
            const double w = corner_angle(s.positions.data(), &tris[3 * t], k);
            double *d = &smooth[3 * size_t(tris[3 * t + k])];
            d[0] += w * n.x, d[1] += w * n.y, d[2] += w * n.z;
        }
    }
    std::vector<bool> used(nv, false);
    for (uint32_t v : tris)
        used[v] = true;
    size_t undefined = 0, first_undefined = 0;
    for (size_t v = 0; v < nv; ++v) {
        double *d = &smooth[3 * v];
        const float *f = file_vn ? &s.vertex_normals[3 * v] : nullptr;
        if (f && !std::isnan(f[0])) {
            normalize_into({f[0], f[1], f[2]}, d); // checked non-zero on import
        } else if (!normalize_into({d[0], d[1], d[2]}, d)) {
            if (used[v] && undefined++ == 0)
                first_undefined = v;
            d[0] = 0, d[1] = 0, d[2] = 1;
        }
    }

    const bool per_corner = opt.crease_deg.has_value() || !s.corner_normals.empty();
    if (!per_corner) {
        // One normal per vertex: keep the file's vertices (and numbering) as they are.
        m.positions = std::move(s.positions);
        m.normals = std::move(smooth);
        m.indices = std::move(tris);
    } else {
        std::vector<double> cn(3 * tris.size());
        if (opt.crease_deg) {
            // A corner averages the incident triangles whose normals are within crease_deg
            // of its own triangle's normal (angle-weighted), so vertices split across
            // sharper edges. Zero-area triangles take the vertex's smooth normal.
            const double cos_crease = std::cos(*opt.crease_deg * 3.14159265358979323846 / 180.0);
            std::vector<uint32_t> start, inc;
            corners_by_vertex(tris, nv, start, inc);
            std::vector<V3> fn(nt);
            for (size_t t = 0; t < nt; ++t)
                fn[t] = face_normal(s.positions.data(), &tris[3 * t]);
            for (size_t c = 0; c < tris.size(); ++c) {
                const uint32_t v = tris[c];
                const V3 own = fn[c / 3];
                V3 sum = {0, 0, 0};
                if (dot(own, own) > 0)
                    for (uint32_t k = start[v]; k < start[v + 1]; ++k) {
                        const uint32_t c2 = inc[k];
                        const V3 other = fn[c2 / 3];
                        if (dot(own, other) >= cos_crease) {
                            const double w = corner_angle(s.positions.data(), &tris[3 * (c2 / 3)], int(c2 % 3));
                            sum.x += w * other.x, sum.y += w * other.y, sum.z += w * other.z;
                        }
                    }
                if (!normalize_into(sum, &cn[3 * c]))
                    std::copy(&smooth[3 * size_t(v)], &smooth[3 * size_t(v)] + 3, &cn[3 * c]);
            }
        } else {
            // OBJ per-corner normals (the file's creases); corners without one take the vertex's.
            for (size_t c = 0; c < tris.size(); ++c) {
                const size_t src = polygons ? tri_corner[c] : c;
                const float *f = &s.corner_normals[3 * src];
                if (std::isnan(f[0]) || !normalize_into({f[0], f[1], f[2]}, &cn[3 * c]))
                    std::copy(&smooth[3 * size_t(tris[c])], &smooth[3 * size_t(tris[c])] + 3, &cn[3 * c]);
            }
        }
        emit(m, s.positions, nv, tris, cn);
    }
    if (undefined)
        m.warnings.push_back(std::to_string(undefined) + " vertices have no defined normal (first: vertex " +
                             std::to_string(first_undefined) +
                             "; only in zero-area triangles); given (0, 0, 1)");
}

void check_against_scan(const Soup &s, const PreScan &scan, const std::string &path, MeshData &m)
{
    const size_t nv = s.positions.size() / 3;
    if (s.faces == 0)
        fail(path, "no faces");
    if (scan.exact && (nv != scan.vertices || s.faces != scan.faces || s.index_sum != scan.index_sum))
        fail(path, "OpenMesh's reader delivered " + std::to_string(nv) + " vertices and " + std::to_string(s.faces) +
                       " faces, but the file holds " + std::to_string(scan.vertices) + " and " +
                       std::to_string(scan.faces) + " (a layout its reader misreads)");
    if (!scan.exact && scan.faces && s.faces != scan.faces)
        m.warnings.push_back("OpenMesh's reader delivered " + std::to_string(s.faces) + " faces, the file declares " +
                             std::to_string(scan.faces) + "; " +
                             std::to_string(s.faces < scan.faces ? scan.faces - s.faces : 0) + " missing");
    if (!scan.exact && scan.vertices && nv != scan.vertices && !scan.binary)
        m.warnings.push_back("OpenMesh's reader delivered " + std::to_string(nv) + " vertices, the file declares " +
                             std::to_string(scan.vertices));
}

} // namespace

MeshData load_mesh_file(const std::string &path, const MeshOptions &options)
{
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) {
        std::string hint = path.find("meshes/cache/") != std::string::npos
                               ? "; run scripts/fetch_models.sh to extract it from its Debian package"
                               : "";
        throw MissingModel(path + ": mesh file not found" + hint +
                               (options.context.empty() ? "" : " (named by " + options.context + ")"),
                           path);
    }
    if (!S_ISREG(st.st_mode))
        fail(path, "not a regular file");
    if (options.crease_deg && !(*options.crease_deg >= 0 && *options.crease_deg <= 180))
        fail(path, "crease_deg must be in [0, 180]");
    const MeshFormat format = format_of(path);
    const double t_scan = now_s();
    const PreScan scan = prescan_mesh(path, format);

    static const bool quiet = [] { // OpenMesh's reader chatter goes to std::cerr otherwise
        omerr().disable();
        omlog().disable();
        omout().disable();
        return true;
    }();
    (void)quiet;

    const double t_read = now_s();
    MeshData m;
    Soup soup;
    SoupImporter importer(soup, path, scan, format == MeshFormat::obj);
    omio::Options read_options = omio::Options::VertexNormal;
    if (format == MeshFormat::ply && scan.binary)
        read_options += omio::Options::Binary;
    bool read_ok;
    if (format == MeshFormat::off && !scan.openmesh_clean) {
        // Through a temporary file: IOManager's stream overload skips the OFF reader's
        // header check, where it sets its format flags, and so misreads the faces.
        const std::string text = canonical_off(path);
        const char *tmpdir = std::getenv("TMPDIR");
        std::string tmp = std::string(tmpdir && *tmpdir ? tmpdir : "/tmp") + "/sb_mesh_XXXXXX.off";
        const int fd = ::mkstemps(&tmp[0], 4);
        if (fd < 0)
            fail(path, "cannot create a temporary file for the cleaned copy");
        const bool written = ::write(fd, text.data(), text.size()) == ssize_t(text.size());
        ::close(fd);
        struct Unlink {
            const std::string &p;
            ~Unlink() { ::unlink(p.c_str()); }
        } unlink_tmp{tmp};
        if (!written)
            fail(path, "cannot write a temporary file for the cleaned copy");
        read_ok = omio::IOManager().read(tmp, importer, read_options);
        m.warnings.push_back("comments, face colours or counts on the OFF line: "
                             "OpenMesh read a cleaned copy (same vertices and faces)");
    } else {
        read_ok = omio::IOManager().read(path, importer, read_options);
    }
    if (!read_ok)
        fail(path, "OpenMesh could not read the file");
    check_against_scan(soup, scan, path, m);
    if (soup.positions.size() / 3 > UINT32_MAX)
        fail(path, "more than 2^32 vertices");
    const double t_build = now_s();
    build_mesh(m, soup, options, path);
    m.source = path;
    if (std::getenv("SB_MESH_TIMING"))
        std::fprintf(stderr, "%s: timing: pre-scan %.3f s, OpenMesh read %.3f s, validation+normals %.3f s\n",
                     path.c_str(), t_read - t_scan, t_build - t_read, now_s() - t_build);
    return m;
}

MeshData generate_mesh(const std::string &generator, int level, const MeshOptions &options)
{
    const std::string where = options.context.empty() ? generator : options.context;
    if (!is_generator(generator))
        fail(where, "unknown generator '" + generator + "' (icosphere, uvsphere, torus)");
    if (level < 0 || level > kMaxGeneratorLevel)
        fail(where, "generator level " + std::to_string(level) + " out of range (0.." +
                        std::to_string(kMaxGeneratorLevel) + ")");
    MeshData m;
    if (generator == "icosphere")
        build_icosphere(level, m);
    else if (generator == "uvsphere")
        build_uvsphere(level, m);
    else
        build_torus(level, m);
    m.source = generator;
    m.level = level;
    if (generator == "torus")
        m.shape = {"torus", kTorusMajor, kTorusMinor};
    else
        m.shape = {"sphere", 1.0, 0.0};
    if (options.crease_deg)
        m.warnings.push_back("crease_deg has no effect on generator meshes (their normals are analytic)");
    return m;
}

} // namespace sb
