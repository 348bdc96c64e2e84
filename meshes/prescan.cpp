// meshes/prescan.cpp: see prescan.hpp. Formats as OpenMesh 9 reads them.
#include "prescan.hpp"

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "scene.hpp"

namespace sb {
namespace {

constexpr size_t kMaxLine = size_t(16) << 20;   // longer lines are not mesh text
constexpr long long kMaxValence = 1 << 16;      // vertices of one polygon
constexpr size_t kMaxElements = size_t(1) << 31; // uint32 indices, with room for fans

[[noreturn]] void fail(const std::string &path, const std::string &what)
{
    throw InputError(path + ": " + what);
}

struct FileCloser {
    void operator()(FILE *f) const { std::fclose(f); }
};
using File = std::unique_ptr<FILE, FileCloser>;

File open_file(const std::string &path, size_t *size)
{
    File f(std::fopen(path.c_str(), "rb"));
    if (!f)
        fail(path, std::string("cannot open: ") + std::strerror(errno));
    if (std::fseek(f.get(), 0, SEEK_END) != 0)
        fail(path, "cannot seek (not a regular file?)");
    const long end = std::ftell(f.get());
    if (end < 0)
        fail(path, "cannot determine the file size");
    std::rewind(f.get());
    *size = size_t(end);
    return f;
}

// Lines from a file through a bounded buffer; each line is NUL-terminated in place.
class LineReader {
public:
    LineReader(FILE *f, const std::string &path) : f_(f), path_(path), buf_(1 << 16) {}

    bool next(char *&line)
    {
        for (;;) {
            char *nl = static_cast<char *>(std::memchr(buf_.data() + begin_, '\n', end_ - begin_));
            if (nl || (eof_ && begin_ < end_)) {
                const size_t len = nl ? size_t(nl - (buf_.data() + begin_)) : end_ - begin_;
                line = buf_.data() + begin_;
                line[len] = '\0'; // room for it: end_ < buf_.size() always
                size_t text = len;
                if (len > 0 && line[len - 1] == '\r')
                    line[--text] = '\0';
                begin_ += nl ? len + 1 : len;
                ++number;
                if (std::strlen(line) != text)
                    fail(path_, "line " + std::to_string(number) + " contains a NUL byte (binary data in a text file?)");
                return true;
            }
            if (eof_)
                return false;
            std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
            end_ -= begin_;
            begin_ = 0;
            if (end_ + 1 >= buf_.size()) {
                if (buf_.size() >= kMaxLine)
                    fail(path_, "line " + std::to_string(number + 1) + " is longer than 16 MiB");
                buf_.resize(buf_.size() * 2);
            }
            const size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - 1 - end_, f_);
            end_ += got;
            if (got == 0)
                eof_ = true;
        }
    }

    size_t number = 0;

private:
    FILE *f_;
    const std::string &path_;
    std::vector<char> buf_;
    size_t begin_ = 0, end_ = 0;
    bool eof_ = false;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

char *skip_space(char *p)
{
    while (is_space(*p))
        ++p;
    return p;
}

bool blank(char *line) { return *skip_space(line) == '\0'; }

// A number token ending at whitespace or the end of the line.
bool parse_double(char *&p, double &v)
{
    p = skip_space(p);
    if (!*p)
        return false;
    char *e;
    v = std::strtod(p, &e);
    if (e == p || (*e && !is_space(*e) && *e != '/'))
        return false;
    p = e;
    return true;
}

bool parse_int(char *&p, long long &v)
{
    p = skip_space(p);
    if (!*p)
        return false;
    char *e;
    errno = 0;
    v = std::strtoll(p, &e, 10);
    if (e == p || errno == ERANGE || (*e && !is_space(*e) && *e != '/'))
        return false;
    p = e;
    return true;
}

// Positions become float32 on the GPU, and OpenMesh reads most formats as float.
bool float_finite(double v) { return std::isfinite(v) && std::fabs(v) <= FLT_MAX; }

std::string at_line(size_t line) { return " (line " + std::to_string(line) + ")"; }

void check_count(const std::string &path, const char *what, long long n, size_t min_bytes,
                 size_t file_size)
{
    if (n < 0 || size_t(n) > kMaxElements)
        fail(path, std::string("declared ") + what + " count " + std::to_string(n) + " is out of range");
    // Multiplication cannot overflow: n < 2^31 and min_bytes is small.
    if (size_t(n) * min_bytes > file_size)
        fail(path, std::string("declares ") + std::to_string(n) + " " + what + ", more than its " +
                       std::to_string(file_size) + " bytes can hold (truncated or corrupt header?)");
}

// ---- OFF -------------------------------------------------------------------------

void scan_off_binary(FILE *f, const std::string &path, PreScan &s, bool normals)
{
    auto read_u32 = [&](uint32_t &v) { return std::fread(&v, 4, 1, f) == 1; }; // little-endian hosts
    uint32_t nv, nf, ne;
    if (!read_u32(nv) || !read_u32(nf) || !read_u32(ne))
        fail(path, "binary OFF header is truncated");
    const size_t per_vertex = normals ? 24 : 12;
    check_count(path, "vertices", nv, per_vertex, s.file_size);
    check_count(path, "faces", nf, 16, s.file_size);
    s.vertices = nv, s.faces = nf;
    std::vector<float> v(per_vertex / 4);
    for (uint32_t i = 0; i < nv; ++i) {
        if (std::fread(v.data(), 4, v.size(), f) != v.size())
            fail(path, "file ends in vertex " + std::to_string(i) + " of " + std::to_string(nv) + " (truncated?)");
        for (size_t k = 0; k < 3; ++k)
            if (!float_finite(v[k]))
                fail(path, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    std::vector<uint32_t> idx;
    for (uint32_t i = 0; i < nf; ++i) {
        uint32_t n;
        if (!read_u32(n))
            fail(path, "file ends after " + std::to_string(i) + " of " + std::to_string(nf) + " faces (truncated?)");
        if (n < 3 || n > kMaxValence)
            fail(path, "face " + std::to_string(i) + " has " + std::to_string(n) + " vertices");
        idx.resize(n);
        if (std::fread(idx.data(), 4, n, f) != n)
            fail(path, "file ends in face " + std::to_string(i) + " (truncated?)");
        for (uint32_t k : idx) {
            if (k >= nv)
                fail(path, "face " + std::to_string(i) + " has vertex index " + std::to_string(k) +
                               " out of range (" + std::to_string(nv) + " vertices)");
            s.index_sum += k;
        }
        s.corners += n;
    }
    s.exact = true;
}

// A '#' starts a comment to the end of the line (CGAL's and Geomview's OFF files have them
// before the header, between sections and after values); OpenMesh's reader does not skip
// them, nor face colours without a C prefix, nor counts on the OFF line. Such a file is
// marked not openmesh_clean and, with emit set, re-emitted as canonical OFF text that
// OpenMesh reads from memory.
void scan_off(FILE *f, const std::string &path, PreScan &s, std::string *emit)
{
    LineReader in(f, path);
    char *line = nullptr;
    bool comments = false;
    // Strips a comment in place; true when something was left.
    auto content = [&](char *l) {
        if (char *h = std::strchr(l, '#')) {
            *h = '\0';
            comments = true;
        }
        return !blank(l);
    };
    auto next_content = [&]() {
        while (in.next(line))
            if (content(line))
                return true;
        return false;
    };
    if (!next_content())
        fail(path, "empty file (no OFF header)");
    // [ST][C][N][4][n]OFF [BINARY], as OpenMesh's OFF reader accepts it.
    char *p = skip_space(line);
    bool colors = false, texcoords = false;
    if (p[0] == 'S' && p[1] == 'T')
        texcoords = true, p += 2;
    if (*p == 'C')
        colors = true, ++p;
    if (*p == 'N')
        s.vertex_normals = true, ++p;
    if (*p == '4' || *p == 'n')
        fail(path, "4OFF/nOFF (non-3D vertices) is not supported");
    if (std::strncmp(p, "OFF", 3) != 0 || (p[3] && !is_space(p[3])))
        fail(path, "not an OFF file (first line must be [ST][C][N]OFF)");
    if (in.number != 1 || comments)
        s.openmesh_clean = false;
    p = skip_space(p + 3);
    if (std::strncmp(p, "BINARY", 6) == 0) {
        if (colors || texcoords)
            fail(path, "binary OFF with colours or texture coordinates is not supported");
        if (in.number != 1)
            fail(path, "binary OFF must start with its header line");
        s.binary = true;
        // LineReader has buffered ahead: reposition at the byte after the first line.
        std::fseek(f, long(std::strlen(line)) + 1, SEEK_SET);
        return scan_off_binary(f, path, s, s.vertex_normals);
    }
    long long nv = -1, nf = -1, ne = 0;
    if (*p) {
        s.openmesh_clean = false; // counts on the OFF line
    } else {
        if (!next_content())
            fail(path, "missing vertex/face counts");
        p = line;
    }
    if (!parse_int(p, nv) || !parse_int(p, nf))
        fail(path, "bad vertex/face counts" + at_line(in.number));
    parse_int(p, ne);
    check_count(path, "vertices", nv, 6, s.file_size); // "0 0 0\n"
    check_count(path, "faces", nf, 8, s.file_size);    // "3 0 1 2\n"
    s.vertices = size_t(nv), s.faces = size_t(nf);
    if (emit)
        *emit = std::string(s.vertex_normals ? "NOFF\n" : "OFF\n") + std::to_string(nv) + " " +
                std::to_string(nf) + " 0\n";

    const int per_vertex = s.vertex_normals ? 6 : 3;
    for (long long i = 0; i < nv; ++i) {
        if (!next_content())
            fail(path, "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices (truncated?)");
        p = line;
        for (int k = 0; k < per_vertex; ++k) {
            double v;
            char *start = skip_space(p);
            if (!parse_double(p, v))
                fail(path, "vertex " + std::to_string(i) + " is not " + std::to_string(per_vertex) +
                               " numbers" + at_line(in.number));
            if (!float_finite(v))
                fail(path, "vertex " + std::to_string(i) + " has a non-finite " +
                               (k < 3 ? "coordinate" : "normal") + at_line(in.number));
            if (emit)
                emit->append(start, p).push_back(k + 1 < per_vertex ? ' ' : '\n');
        }
        // The rest of a vertex line (colours, texture coordinates) is skipped, as OpenMesh does.
    }
    for (long long i = 0; i < nf; ++i) {
        if (!next_content())
            fail(path, "file ends after " + std::to_string(i) + " of " + std::to_string(nf) + " faces (truncated?)");
        p = line;
        long long n;
        if (!parse_int(p, n))
            fail(path, "face " + std::to_string(i) + " does not start with a vertex count" + at_line(in.number));
        if (n < 3 || n > kMaxValence)
            fail(path, "face " + std::to_string(i) + " has " + std::to_string(n) + " vertices" + at_line(in.number));
        if (emit)
            emit->append(std::to_string(n));
        for (long long k = 0; k < n; ++k) {
            long long idx;
            if (!parse_int(p, idx))
                fail(path, "face " + std::to_string(i) + " has fewer than " + std::to_string(n) +
                               " vertex indices on its line" + at_line(in.number));
            if (idx < 0 || idx >= nv)
                fail(path, "face " + std::to_string(i) + " has vertex index " + std::to_string(idx) +
                               " out of range (" + std::to_string(nv) + " vertices)");
            s.index_sum += uint64_t(idx);
            if (emit)
                emit->append(" ").append(std::to_string(idx));
        }
        if (emit)
            emit->push_back('\n');
        if (!colors && !blank(p))
            s.openmesh_clean = false; // face colours without a C prefix: OpenMesh would read them as the next face
        s.corners += size_t(n);
    }
    if (comments)
        s.openmesh_clean = false; // OpenMesh's `>>` stops at a '#' and reads garbage after it
    s.exact = true;
}

// ---- OBJ -------------------------------------------------------------------------

void scan_obj(FILE *f, const std::string &path, PreScan &s)
{
    LineReader in(f, path);
    char *line;
    size_t normals = 0;
    while (in.next(line)) {
        char *p = skip_space(line);
        if (p[0] == 'v' && is_space(p[1])) {
            ++p;
            for (int k = 0; k < 3; ++k) {
                double v;
                if (!parse_double(p, v))
                    fail(path, "vertex " + std::to_string(s.vertices) + " is not 3 numbers" + at_line(in.number));
                if (!float_finite(v))
                    fail(path, "vertex " + std::to_string(s.vertices) + " has a non-finite coordinate" + at_line(in.number));
            }
            ++s.vertices;
        } else if (p[0] == 'v' && p[1] == 'n' && is_space(p[2])) {
            p += 2;
            for (int k = 0; k < 3; ++k) {
                double v;
                if (!parse_double(p, v) || !float_finite(v))
                    fail(path, "normal " + std::to_string(normals) + " is not 3 finite numbers" + at_line(in.number));
            }
            ++normals;
        } else if (p[0] == 'f' && is_space(p[1])) {
            ++p;
            long long n = 0;
            for (;;) {
                p = skip_space(p);
                if (!*p)
                    break;
                long long idx;
                if (!parse_int(p, idx))
                    fail(path, "face " + std::to_string(s.faces) + " has a bad vertex reference" + at_line(in.number));
                // 1-based; negative counts back from the last vertex so far.
                const long long resolved = idx < 0 ? (long long)s.vertices + idx : idx - 1;
                if (idx == 0 || resolved < 0 || resolved >= (long long)s.vertices)
                    fail(path, "face " + std::to_string(s.faces) + " has vertex index " + std::to_string(idx) +
                                   " out of range (" + std::to_string(s.vertices) + " vertices so far)" + at_line(in.number));
                s.index_sum += uint64_t(resolved);
                // Skip "/vt/vn"; check the normal reference, which OpenMesh would otherwise ignore.
                if (*p == '/') {
                    ++p;
                    while (*p && *p != '/' && !is_space(*p))
                        ++p;
                    if (*p == '/') {
                        ++p;
                        long long vn;
                        if (*p && !is_space(*p)) {
                            if (!parse_int(p, vn))
                                fail(path, "face " + std::to_string(s.faces) + " has a bad normal reference" + at_line(in.number));
                            const long long rn = vn < 0 ? (long long)normals + vn : vn - 1;
                            if (vn == 0 || rn < 0 || rn >= (long long)normals)
                                fail(path, "face " + std::to_string(s.faces) + " has normal index " + std::to_string(vn) +
                                               " out of range (" + std::to_string(normals) + " normals so far)" + at_line(in.number));
                        }
                    }
                    while (*p && !is_space(*p))
                        ++p;
                }
                if (++n > kMaxValence)
                    fail(path, "face " + std::to_string(s.faces) + " has more than 65536 vertices" + at_line(in.number));
            }
            if (n < 3)
                fail(path, "face " + std::to_string(s.faces) + " has " + std::to_string(n) + " vertices" + at_line(in.number));
            s.corners += size_t(n);
            ++s.faces;
        }
    }
    s.vertex_normals = normals > 0;
    s.exact = true;
}

// ---- PLY -------------------------------------------------------------------------

size_t ply_type_size(const char *t)
{
    static const struct { const char *name; size_t size; } types[] = {
        {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2},
        {"int16", 2}, {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4},
        {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
    for (auto &e : types)
        if (std::strcmp(t, e.name) == 0)
            return e.size;
    return 0;
}

void scan_ply(FILE *f, const std::string &path, PreScan &s)
{
    LineReader in(f, path);
    char *line;
    if (!in.next(line) || std::strcmp(line, "ply") != 0)
        fail(path, "not a PLY file (first line must be 'ply')");
    bool ascii = false, have_format = false;
    size_t min_bytes = 0, element_bytes = 0;
    long long count = 0;
    std::string element;
    auto close_element = [&] {
        if (!element.empty()) {
            check_count(path, ("'" + element + "' elements").c_str(), count, std::max<size_t>(element_bytes, 1), s.file_size);
            min_bytes += size_t(count) * element_bytes;
            if (element == "vertex")
                s.vertices = size_t(count);
            if (element == "face")
                s.faces = size_t(count);
        }
        element.clear();
        element_bytes = 0;
    };
    for (;;) {
        if (!in.next(line))
            fail(path, "PLY header has no end_header");
        char word[64] = {0}, a[64] = {0}, b[64] = {0}, c[64] = {0};
        const int n = std::sscanf(line, "%63s %63s %63s %63s", word, a, b, c);
        if (n <= 0 || std::strcmp(word, "comment") == 0 || std::strcmp(word, "obj_info") == 0)
            continue;
        if (std::strcmp(word, "format") == 0) {
            have_format = true;
            ascii = std::strcmp(a, "ascii") == 0;
            s.binary = !ascii;
            if (!ascii && std::strcmp(a, "binary_little_endian") != 0 && std::strcmp(a, "binary_big_endian") != 0)
                fail(path, std::string("unknown PLY format '") + a + "'");
        } else if (std::strcmp(word, "element") == 0) {
            close_element();
            char *p = line + 7;
            p = skip_space(p);
            while (*p && !is_space(*p))
                ++p;
            if (n < 3 || !parse_int(p, count))
                fail(path, "bad PLY element line" + at_line(in.number));
            element = a;
        } else if (std::strcmp(word, "property") == 0) {
            if (element.empty())
                fail(path, "PLY property outside an element" + at_line(in.number));
            const bool list = std::strcmp(a, "list") == 0;
            const size_t size = ply_type_size(list ? b : a);
            if (size == 0 || (list && ply_type_size(c) == 0))
                fail(path, "unknown PLY property type" + at_line(in.number));
            element_bytes += ascii ? 2 : size; // ascii: at least a digit and a separator
            if (element == "vertex" && (std::strcmp(list ? c : b, "nx") == 0))
                s.vertex_normals = true;
        } else if (std::strcmp(word, "end_header") == 0) {
            close_element();
            break;
        } else {
            fail(path, std::string("unknown PLY header line '") + word + "'" + at_line(in.number));
        }
    }
    if (!have_format)
        fail(path, "PLY header has no format line");
    if (min_bytes > s.file_size)
        fail(path, "PLY header declares more data than the file holds (truncated?)");
}

// ---- STL -------------------------------------------------------------------------

void scan_stl(FILE *f, const std::string &path, PreScan &s)
{
    unsigned char head[84];
    const size_t got = std::fread(head, 1, sizeof head, f);
    if (got == sizeof head) {
        uint32_t n;
        std::memcpy(&n, head + 80, 4);
        if (84 + 50 * uint64_t(n) == s.file_size) {
            s.binary = true;
            s.faces = n;
            // Check the coordinates: OpenMesh merges vertices by position, which a NaN breaks.
            unsigned char rec[50];
            for (uint32_t i = 0; i < n; ++i) {
                if (std::fread(rec, 1, 50, f) != 50)
                    fail(path, "file ends in facet " + std::to_string(i));
                for (int k = 0; k < 9; ++k) {
                    float v;
                    std::memcpy(&v, rec + 12 + 4 * k, 4);
                    if (!float_finite(v))
                        fail(path, "facet " + std::to_string(i) + " has a non-finite coordinate");
                }
            }
            return;
        }
    }
    if (got < 5 || std::strncmp(reinterpret_cast<char *>(head), "solid", 5) != 0)
        fail(path, "neither binary STL (size " + std::to_string(s.file_size) +
                       " is not 84 + 50·n for the declared n) nor ASCII STL (no 'solid')");
    std::rewind(f);
    LineReader in(f, path);
    char *line;
    size_t vertices_in_facet = 0;
    while (in.next(line)) {
        char *p = skip_space(line);
        if (std::strncmp(p, "facet", 5) == 0) {
            vertices_in_facet = 0;
            ++s.faces;
        } else if (std::strncmp(p, "vertex", 6) == 0) {
            p += 6;
            for (int k = 0; k < 3; ++k) {
                double v;
                if (!parse_double(p, v) || !float_finite(v))
                    fail(path, "facet " + std::to_string(s.faces == 0 ? 0 : s.faces - 1) +
                                   " has a vertex that is not 3 finite numbers" + at_line(in.number));
            }
            ++vertices_in_facet;
        } else if (std::strncmp(p, "endfacet", 8) == 0 && vertices_in_facet != 3) {
            fail(path, "facet " + std::to_string(s.faces - 1) + " has " + std::to_string(vertices_in_facet) +
                           " vertices" + at_line(in.number));
        }
    }
}

} // namespace

PreScan prescan_mesh(const std::string &path, MeshFormat format)
{
    PreScan s;
    File f = open_file(path, &s.file_size);
    switch (format) {
    case MeshFormat::off: scan_off(f.get(), path, s, nullptr); break;
    case MeshFormat::obj: scan_obj(f.get(), path, s); break;
    case MeshFormat::ply: scan_ply(f.get(), path, s); break;
    case MeshFormat::stl: scan_stl(f.get(), path, s); break;
    }
    return s;
}

std::string canonical_off(const std::string &path)
{
    PreScan s;
    File f = open_file(path, &s.file_size);
    std::string text;
    scan_off(f.get(), path, s, &text);
    return text;
}

} // namespace sb
