// `povcompare report DIR`: one self-contained HTML page and a Markdown twin
// from the output of `povcompare compare` (report.hpp).
#include "report.hpp"

#include "run.hpp"
#include "table.hpp"

#include "dof.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace pc {

// ------------------------------------------------------------ scenes.json

static std::string jnum(double v)
{
    if (!std::isfinite(v))
        return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}


std::string scene_json(const SceneInfo &s, const std::string &label, int spp, double povray_factor)
{
    const dof_lens &L = s.camera.lens;
    const bool pinhole = dof_is_pinhole(&L) != 0;
    const double focus = s.camera.focus;
    double dmin = INFINITY, dmax = 0;
    for (auto &t : s.targets) {
        dmin = std::min(dmin, t.depth_m);
        dmax = std::max(dmax, t.depth_m);
    }
    if (!(dmax > 0))   // no card: around the focus, or 1 m
        dmin = dmax = std::isfinite(focus) ? focus : 1.0;
    double lo = 0.5 * dmin, hi = 2 * dmax;
    if (std::isfinite(focus)) {
        lo = std::min(lo, 0.8 * focus);
        hi = std::max(hi, 1.25 * focus);
    }
    std::vector<double> depths;
    const int n = 200;
    for (int i = 0; i < n; i++)
        depths.push_back(lo * std::pow(hi / lo, i / double(n - 1)));
    if (std::isfinite(focus))
        depths.push_back(focus);   // the curve reaches zero at the focus
    std::sort(depths.begin(), depths.end());

    const char *aperture = L.aperture == DOF_APERTURE_SQUARE    ? "square"
                           : L.aperture == DOF_APERTURE_POLYGON ? "polygon"
                                                                : "disk";
    std::ostringstream o;
    o << "{\"label\": " << json_string(label) << ", \"scene\": " << json_string(s.name)
      << ", \"path\": " << json_string(s.path) << ",\n   \"focal_length_m\": " << jnum(L.focal_length)
      << ", \"f_number\": " << jnum(pinhole ? 0 : L.f_number)
      << ", \"focus_m\": " << jnum(focus) << ", \"film_width_m\": " << jnum(L.film_width)
      << ", \"film_height_m\": " << jnum(L.film_height) << ", \"aperture\": \"" << aperture
      << "\", \"blades\": " << L.blades << ", \"rotation_rad\": " << jnum(L.rotation)
      << ", \"fov_model\": \"" << (L.fov_model == DOF_FOV_BREATHING ? "breathing" : "fixed")
      << "\", \"fit\": \"" << (L.fit == DOF_FIT_HORIZONTAL ? "horizontal" : "vertical")
      << "\", \"width\": " << s.width << ", \"height\": " << s.height << ", \"spp\": " << spp
      << ", \"povray_expected_factor\": " << jnum(povray_factor) << ",\n   \"cards\": [";
    for (size_t i = 0; i < s.targets.size(); i++)
        o << (i ? ", " : "") << "{\"target\": " << json_string(s.targets[i].name)
          << ", \"depth_m\": " << jnum(s.targets[i].depth_m)
          << ", \"predicted_coc_px\": " << jnum(s.targets[i].predicted_coc_px) << "}";
    o << "],\n   \"curve\": [";
    for (size_t i = 0; i < depths.size(); i++)
        o << (i ? ", " : "") << "[" << jnum(depths[i]) << ", "
          << jnum(dof_coc_px(&L, depths[i], s.width, s.height)) << "]";
    o << "]}";
    return o.str();
}

std::string scenes_json(const std::vector<std::string> &entries)
{
    std::string t = "{\"scenes\": [\n";
    for (size_t i = 0; i < entries.size(); i++)
        t += "  " + entries[i] + (i + 1 < entries.size() ? ",\n" : "\n");
    return t + "]}\n";
}

// ------------------------------------------------------------ a small JSON reader

namespace {

struct JValue {
    enum Type { Null, Bool, Num, Str, Arr, Obj } type = Null;
    bool b = false;
    double n = 0;
    std::string s;
    std::vector<JValue> a;
    std::vector<std::pair<std::string, JValue>> o;

    const JValue *get(const std::string &k) const
    {
        for (auto &p : o)
            if (p.first == k)
                return &p.second;
        return nullptr;
    }
};

class JParser {
  public:
    JParser(const std::string &text, const std::string &where) : t_(text), where_(where) {}
    JValue parse()
    {
        JValue v = value();
        ws();
        if (i_ != t_.size())
            fail("text after the JSON value");
        return v;
    }

  private:
    const std::string &t_;
    std::string where_;
    size_t i_ = 0;

    [[noreturn]] void fail(const std::string &m)
    {
        throw std::runtime_error(where_ + ": invalid JSON at byte " + std::to_string(i_) + ": " + m);
    }
    void ws()
    {
        while (i_ < t_.size() && std::strchr(" \t\r\n", t_[i_]))
            i_++;
    }
    bool lit(const char *w)
    {
        size_t n = std::strlen(w);
        if (t_.compare(i_, n, w) == 0) {
            i_ += n;
            return true;
        }
        return false;
    }
    std::string str()
    {
        if (t_[i_] != '"')
            fail("expected a string");
        i_++;
        std::string r;
        while (i_ < t_.size() && t_[i_] != '"') {
            char c = t_[i_++];
            if (c != '\\') {
                r += c;
                continue;
            }
            if (i_ >= t_.size())
                fail("unterminated escape");
            char e = t_[i_++];
            switch (e) {
            case 'n': r += '\n'; break;
            case 't': r += '\t'; break;
            case 'r': r += '\r'; break;
            case 'b': r += '\b'; break;
            case 'f': r += '\f'; break;
            case 'u': {
                if (i_ + 4 > t_.size())
                    fail("short \\u escape");
                unsigned cp = (unsigned)std::strtoul(t_.substr(i_, 4).c_str(), nullptr, 16);
                i_ += 4;
                if (cp < 0x80)
                    r += (char)cp;
                else if (cp < 0x800)
                    r += (char)(0xC0 | (cp >> 6)), r += (char)(0x80 | (cp & 0x3F));
                else
                    r += (char)(0xE0 | (cp >> 12)), r += (char)(0x80 | ((cp >> 6) & 0x3F)),
                        r += (char)(0x80 | (cp & 0x3F));
                break;
            }
            default: r += e;
            }
        }
        if (i_ >= t_.size())
            fail("unterminated string");
        i_++;
        return r;
    }
    JValue value()
    {
        ws();
        if (i_ >= t_.size())
            fail("unexpected end");
        JValue v;
        char c = t_[i_];
        if (c == '{') {
            v.type = JValue::Obj;
            i_++;
            ws();
            if (i_ < t_.size() && t_[i_] == '}') {
                i_++;
                return v;
            }
            for (;;) {
                ws();
                std::string k = str();
                ws();
                if (i_ >= t_.size() || t_[i_] != ':')
                    fail("expected ':'");
                i_++;
                v.o.emplace_back(k, value());
                ws();
                if (i_ < t_.size() && t_[i_] == ',') {
                    i_++;
                    continue;
                }
                if (i_ < t_.size() && t_[i_] == '}') {
                    i_++;
                    return v;
                }
                fail("expected ',' or '}'");
            }
        }
        if (c == '[') {
            v.type = JValue::Arr;
            i_++;
            ws();
            if (i_ < t_.size() && t_[i_] == ']') {
                i_++;
                return v;
            }
            for (;;) {
                v.a.push_back(value());
                ws();
                if (i_ < t_.size() && t_[i_] == ',') {
                    i_++;
                    continue;
                }
                if (i_ < t_.size() && t_[i_] == ']') {
                    i_++;
                    return v;
                }
                fail("expected ',' or ']'");
            }
        }
        if (c == '"') {
            v.type = JValue::Str;
            v.s = str();
            return v;
        }
        if (lit("null"))
            return v;
        if (lit("true")) {
            v.type = JValue::Bool;
            v.b = true;
            return v;
        }
        if (lit("false")) {
            v.type = JValue::Bool;
            return v;
        }
        const char *p = t_.c_str() + i_;
        char *end = nullptr;
        v.n = std::strtod(p, &end);
        if (end == p)
            fail("unexpected character");
        v.type = JValue::Num;
        i_ += end - p;
        return v;
    }
};

double jd(const JValue &o, const char *k, double dflt = NAN)
{
    const JValue *v = o.get(k);
    return v && v->type == JValue::Num ? v->n : dflt;
}

std::string js(const JValue &o, const char *k)
{
    const JValue *v = o.get(k);
    return v && v->type == JValue::Str ? v->s : "";
}

// ------------------------------------------------------------ inputs

bool is_file(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool is_dir(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string read_text(const std::string &p)
{
    std::ifstream f(p, std::ios::binary);
    if (!f)
        throw std::runtime_error(p + ": cannot be read: " + std::strerror(errno));
    std::ostringstream o;
    o << f.rdbuf();
    return o.str();
}

int side_of(const std::string &s) { return s == "near" ? -1 : s == "far" ? 1 : 0; }

Measured measured_from_json(const JValue *v)
{
    Measured m;
    if (!v || v->type != JValue::Obj)
        return m;
    m.present = true;
    const JValue *ok = v->get("ok");
    m.ok = ok && ok->type == JValue::Bool && ok->b;
    m.coc_px = jd(*v, "coc_px");
    m.err_px = jd(*v, "err_px");
    m.se_px = jd(*v, "se_px");
    m.seconds = jd(*v, "seconds");
    m.cpu_seconds = jd(*v, "cpu_seconds");
    m.note = js(*v, "note");
    if (m.ok && !(std::isfinite(m.coc_px) && std::isfinite(m.err_px)))
        m.ok = false;
    return m;
}

std::vector<Row> rows_from_json(const std::string &path)
{
    std::string text = read_text(path);
    JValue root = JParser(text, path).parse();
    if (root.type != JValue::Arr)
        throw std::runtime_error(path + ": expected a JSON array of rows");
    std::vector<Row> rows;
    for (auto &e : root.a) {
        if (e.type != JValue::Obj)
            throw std::runtime_error(path + ": a row is not a JSON object");
        Row r;
        r.scene = js(e, "scene");
        r.target = js(e, "target");
        r.depth_m = jd(e, "depth_m");
        r.side = side_of(js(e, "side"));
        r.aperture = js(e, "aperture");
        r.f_number = jd(e, "f_number", 0);
        r.focus_m = jd(e, "focus_m", 0);
        r.predicted_coc_px = jd(e, "predicted_coc_px");
        r.povray_expected_coc_px = jd(e, "povray_expected_coc_px");
        r.spp = (int)jd(e, "spp", 0);
        r.width = (int)jd(e, "width", 0);
        r.height = (int)jd(e, "height", 0);
        r.libdof = measured_from_json(e.get("libdof"));
        r.povray = measured_from_json(e.get("povray"));
        if (r.scene.empty() || r.target.empty())
            throw std::runtime_error(path + ": a row lacks its scene or target");
        rows.push_back(r);
    }
    return rows;
}

std::vector<std::string> csv_split(const std::string &line)
{
    std::vector<std::string> f;
    std::string cur;
    bool q = false;
    for (size_t i = 0; i < line.size(); i++) {
        char c = line[i];
        if (q) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                cur += '"', i++;
            else if (c == '"')
                q = false;
            else
                cur += c;
        } else if (c == '"')
            q = true;
        else if (c == ',')
            f.push_back(cur), cur.clear();
        else if (c != '\r')
            cur += c;
    }
    f.push_back(cur);
    return f;
}

std::vector<Row> rows_from_csv(const std::string &path)
{
    std::istringstream in(read_text(path));
    std::string line;
    if (!std::getline(in, line))
        throw std::runtime_error(path + ": empty");
    std::vector<std::string> head = csv_split(line);
    std::map<std::string, size_t> col;
    for (size_t i = 0; i < head.size(); i++)
        col[head[i]] = i;
    for (const char *need : {"scene", "target", "depth_m", "predicted_coc_px"})
        if (!col.count(need))
            throw std::runtime_error(path + ": no column '" + need + "'");
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        if (line.empty())
            continue;
        std::vector<std::string> f = csv_split(line);
        auto get = [&](const char *k) -> std::string {
            auto it = col.find(k);
            return it != col.end() && it->second < f.size() ? f[it->second] : "";
        };
        auto num = [&](const char *k) {
            std::string v = get(k);
            return v.empty() || v == "inf" ? NAN : std::strtod(v.c_str(), nullptr);
        };
        Row r;
        r.scene = get("scene");
        r.target = get("target");
        r.depth_m = num("depth_m");
        r.side = side_of(get("side"));
        r.aperture = get("aperture");
        r.f_number = std::isfinite(num("f_number")) ? num("f_number") : 0;
        r.focus_m = std::isfinite(num("focus_m")) ? num("focus_m") : 0;
        r.predicted_coc_px = num("predicted_coc_px");
        r.povray_expected_coc_px = num("povray_expected_coc_px");
        r.spp = std::atoi(get("spp").c_str());
        r.width = std::atoi(get("width").c_str());
        r.height = std::atoi(get("height").c_str());
        for (int k = 0; k < 2; k++) {
            std::string p = k ? "povray" : "libdof";
            Measured &m = k ? r.povray : r.libdof;
            std::string coc = get((p + "_coc_px").c_str());
            m.present = !get((p + "_s").c_str()).empty() || !coc.empty() ||
                        !get((p + "_note").c_str()).empty();
            m.ok = !coc.empty();
            m.coc_px = num((p + "_coc_px").c_str());
            m.err_px = num((p + "_err_px").c_str());
            m.se_px = num((p + "_se_px").c_str());
            m.seconds = num((p + "_s").c_str());
            m.cpu_seconds = num((p + "_cpu_s").c_str());
            m.note = get((p + "_note").c_str());
        }
        rows.push_back(r);
    }
    return rows;
}

struct SceneMeta {
    std::string label;
    double focal_length = NAN, f_number = 0, focus = INFINITY, film_w = NAN, film_h = NAN;
    std::string aperture, fov_model, fit;
    int blades = 0, width = 0, height = 0, spp = 0;
    double povray_factor = 1;
    std::vector<std::pair<double, double>> curve;
};

std::map<std::string, SceneMeta> scenes_from_json(const std::string &path)
{
    std::string text = read_text(path);
    JValue root = JParser(text, path).parse();
    const JValue *list = root.type == JValue::Obj ? root.get("scenes") : nullptr;
    if (!list || list->type != JValue::Arr)
        throw std::runtime_error(path + ": expected {\"scenes\": [...]}");
    std::map<std::string, SceneMeta> m;
    for (auto &e : list->a) {
        if (e.type != JValue::Obj)
            throw std::runtime_error(path + ": a scene entry is not a JSON object");
        SceneMeta s;
        s.label = js(e, "label");
        s.focal_length = jd(e, "focal_length_m");
        s.f_number = jd(e, "f_number", 0);
        s.focus = jd(e, "focus_m", INFINITY);
        s.film_w = jd(e, "film_width_m");
        s.film_h = jd(e, "film_height_m");
        s.aperture = js(e, "aperture");
        s.blades = (int)jd(e, "blades", 0);
        s.fov_model = js(e, "fov_model");
        s.fit = js(e, "fit");
        s.width = (int)jd(e, "width", 0);
        s.height = (int)jd(e, "height", 0);
        s.spp = (int)jd(e, "spp", 0);
        s.povray_factor = jd(e, "povray_expected_factor", 1);
        if (!std::isfinite(s.povray_factor))
            s.povray_factor = 1;
        if (const JValue *c = e.get("curve"))
            for (auto &p : c->a)
                if (p.type == JValue::Arr && p.a.size() == 2 && p.a[0].type == JValue::Num &&
                    p.a[1].type == JValue::Num && p.a[0].n > 0 && std::isfinite(p.a[1].n))
                    s.curve.emplace_back(p.a[0].n, p.a[1].n);
        if (s.label.empty())
            throw std::runtime_error(path + ": a scene entry has no label");
        if (s.curve.size() < 2)
            throw std::runtime_error(path + ": " + s.label + " has no predicted curve");
        m[s.label] = s;
    }
    return m;
}

// ------------------------------------------------------------ images

cv::Mat read_rgb(const std::string &path)
{
    setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
    cv::Mat m;
    try {
        m = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &) {
        m.release();
    }
    if (m.empty())
        throw std::runtime_error(path + ": cannot be decoded as OpenEXR");
    cv::Mat f;
    m.convertTo(f, CV_32F);
    if (f.channels() == 1)
        cv::cvtColor(f, f, cv::COLOR_GRAY2BGR);
    else if (f.channels() == 4)
        cv::cvtColor(f, f, cv::COLOR_BGRA2BGR);
    else if (f.channels() != 3)
        throw std::runtime_error(path + ": has " + std::to_string(f.channels()) + " channels");
    cv::patchNaNs(f, 0);
    return f;
}

// linear -> clamp to [0, 1] -> sRGB encoding -> 8 bit
cv::Mat tone_map(const cv::Mat &lin)
{
    unsigned char lut[4097];
    for (int i = 0; i <= 4096; i++) {
        double v = i / 4096.0;
        double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        lut[i] = (unsigned char)std::lround(255 * std::min(1.0, std::max(0.0, e)));
    }
    cv::Mat out(lin.size(), CV_8UC3);
    for (int y = 0; y < lin.rows; y++) {
        const float *s = lin.ptr<float>(y);
        unsigned char *d = out.ptr<unsigned char>(y);
        for (int x = 0; x < lin.cols * 3; x++) {
            double v = std::min(1.0f, std::max(0.0f, s[x]));
            // the sRGB curve is steep near 0: evaluate it exactly there
            d[x] = v < 0.05 ? (unsigned char)std::lround(
                                  255 * (v <= 0.0031308 ? 12.92 * v
                                                        : 1.055 * std::pow(v, 1 / 2.4) - 0.055))
                            : lut[(int)std::lround(v * 4096)];
        }
    }
    return out;
}

void write_png(const std::string &path, const cv::Mat &m)
{
    std::string tmp = path + ".tmp." + std::to_string(getpid()) + ".png";
    bool ok = false;
    try {
        ok = cv::imwrite(tmp, m);
    } catch (const cv::Exception &) {
        ok = false;
    }
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write the PNG");
    }
}

struct DiffStats {
    bool done = false;
    std::string why;                  // why there is no difference image
    double max = 0, mean = 0, saturated = 0;
    int max_x = 0, max_y = 0;
};

DiffStats write_diff(const cv::Mat &a, const cv::Mat &b, double scale, const std::string &path)
{
    DiffStats st;
    if (a.size() != b.size()) {
        st.why = "the two renders differ in size (" + std::to_string(a.cols) + "x" +
                 std::to_string(a.rows) + " and " + std::to_string(b.cols) + "x" +
                 std::to_string(b.rows) + ")";
        return st;
    }
    cv::Mat d;
    cv::absdiff(a, b, d);
    std::vector<cv::Mat> ch;
    cv::split(d, ch);
    cv::Mat sum = ch[0] + ch[1] + ch[2];
    cv::Point at;
    cv::minMaxLoc(sum, nullptr, &st.max, nullptr, &at);
    st.max_x = at.x;
    st.max_y = at.y;
    st.mean = cv::mean(sum)[0];
    st.saturated = cv::countNonZero(sum * scale >= 1.0) / double(sum.total());
    cv::Mat out;
    sum.convertTo(out, CV_8U, 255.0 * scale);   // saturates at 255
    write_png(path, out);
    st.done = true;
    return st;
}

// ------------------------------------------------------------ text helpers

std::string html(const std::string &s)
{
    std::string r;
    for (char c : s) {
        switch (c) {
        case '&': r += "&amp;"; break;
        case '<': r += "&lt;"; break;
        case '>': r += "&gt;"; break;
        case '"': r += "&quot;"; break;
        case '\'': r += "&#39;"; break;
        default: r += c;
        }
    }
    return r;
}

// A relative URL path: every byte but unreserved ones and '/', '@' escaped.
std::string url(const std::string &s)
{
    std::string r;
    for (unsigned char c : s) {
        if (std::isalnum(c) || std::strchr("-._~@/", c))
            r += (char)c;
        else {
            char b[4];
            std::snprintf(b, sizeof b, "%%%02X", c);
            r += b;
        }
    }
    return r;
}

std::string anchor(const std::string &label)
{
    std::string r = "s-";
    for (unsigned char c : label)
        r += std::isalnum(c) || c == '-' || c == '_' ? (char)c : '_';
    return r;
}

std::string num(double v, int d) { return std::isfinite(v) ? fmt(v, d) : "—"; }

std::string gfmt(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

std::string gp_str(const std::string &s)   // a single-quoted gnuplot string
{
    std::string r = "'";
    for (char c : s)
        r += c == '\'' ? std::string("''") : std::string(1, c);
    return r + "'";
}

std::string metres(double m)
{
    if (!std::isfinite(m))
        return "∞";
    char b[40];
    std::snprintf(b, sizeof b, "%.4g m", m);
    return b;
}

// The table.md table of some rows as cells, without its scene column.
struct MdTable {
    std::vector<std::string> head;
    std::vector<bool> right;
    std::vector<std::vector<std::string>> body;
};

std::vector<std::string> md_cells(const std::string &line)
{
    std::vector<std::string> c;
    std::string s = line;
    if (s.rfind("| ", 0) == 0)
        s = s.substr(2);
    if (s.size() >= 2 && s.compare(s.size() - 2, 2, " |") == 0)
        s = s.substr(0, s.size() - 2);
    size_t p = 0;
    for (;;) {
        size_t k = s.find(" | ", p);
        c.push_back(s.substr(p, k == std::string::npos ? std::string::npos : k - p));
        if (k == std::string::npos)
            break;
        p = k + 3;
    }
    return c;
}

MdTable md_table(const std::vector<Row> &rows)
{
    MdTable t;
    std::istringstream in(to_markdown(rows));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        if (line.empty())
            continue;
        if (n == 1) {   // the alignment row: |---|---:|...
            std::string s = line.substr(1, line.size() - 2);
            std::stringstream ss(s);
            std::string a;
            while (std::getline(ss, a, '|'))
                t.right.push_back(!a.empty() && a.back() == ':');
            t.right.erase(t.right.begin());
        } else {
            std::vector<std::string> c = md_cells(line);
            c.erase(c.begin());   // the scene: the section names it
            if (n == 0)
                t.head = c;
            else
                t.body.push_back(c);
        }
        n++;
    }
    t.right.resize(t.head.size(), false);
    return t;
}

std::string md_table_text(const MdTable &t)
{
    std::string o = "|";
    for (auto &h : t.head)
        o += " " + h + " |";
    o += "\n|";
    for (size_t i = 0; i < t.head.size(); i++)
        o += t.right[i] ? "---:|" : "---|";
    o += "\n";
    for (auto &r : t.body) {
        o += "|";
        for (auto &c : r)
            o += " " + c + " |";
        o += "\n";
    }
    return o;
}

// ------------------------------------------------------------ per-label data

struct Stats {
    bool present = false;
    int cards = 0, ok = 0;
    double worst = NAN, mean = NAN, worst_expected = NAN, seconds = NAN, cpu = NAN;
    std::string worst_target;
};

Stats stats_of(const std::vector<Row> &rows, bool povray)
{
    Stats s;
    double sum = 0;
    for (auto &r : rows) {
        const Measured &m = povray ? r.povray : r.libdof;
        if (!m.present)
            continue;
        s.present = true;
        s.cards++;
        s.seconds = m.seconds;
        s.cpu = m.cpu_seconds;
        if (!m.ok)
            continue;
        s.ok++;
        double e = std::fabs(m.err_px);
        sum += e;
        if (!(e <= s.worst)) {
            s.worst = e;
            s.worst_target = r.target;
        }
        if (povray) {
            double x = std::fabs(m.coc_px - r.povray_expected_coc_px);
            if (!(x <= s.worst_expected))
                s.worst_expected = x;
        }
    }
    if (s.ok)
        s.mean = sum / s.ok;
    return s;
}

struct Section {
    std::string label;
    std::vector<Row> rows;
    SceneMeta meta;
    Stats lib, pov;
    std::string png[2];       // relative paths, "" when that renderer was not run
    std::string diff_png, svg;
    DiffStats diff;
    double scale = 4;
};

std::string cards_cell(const Stats &s)
{
    if (!s.present)
        return "—";
    if (s.ok == s.cards)
        return std::to_string(s.cards);
    return std::to_string(s.ok) + " of " + std::to_string(s.cards);
}

std::string lens_line(const SceneMeta &m, bool povray)
{
    std::ostringstream o;
    o << "f = " << fmt(m.focal_length * 1000, 1) << " mm, ";
    if (m.f_number > 0)
        o << "f/" << fmt(m.f_number, m.f_number < 10 ? 1 : 0) << ", focus " << metres(m.focus)
          << " (axial), ";
    else
        o << "pinhole, ";
    o << (m.aperture == "polygon" ? std::to_string(m.blades) + "-blade polygon" : m.aperture)
      << " aperture, film " << fmt(m.film_w * 1000, 1) << " × " << fmt(m.film_h * 1000, 1)
      << " mm, " << m.fov_model << " FOV, " << m.fit << " fit, " << m.width << " × "
      << m.height << " px, " << m.spp << " spp";
    if (povray && m.f_number > 0)
        o << "; POV-Ray's sample pattern is expected to show × " << fmt(m.povray_factor, 4)
          << " of the predicted CoC";
    return o.str();
}

// gnuplot: measured vs predicted CoC over depth, and the residuals.
void plot(const std::string &gnuplot, const std::string &dir, Section &sec)
{
    const SceneMeta &m = sec.meta;
    const double K = m.povray_factor;
    bool has_pov = sec.pov.present, has_lib = sec.lib.present;
    double lo = m.curve.front().first, hi = m.curve.back().first, ymax = 0, emax = 0.05;
    double cmin = INFINITY, cmax = 0;   // the cards' depths
    for (auto &r : sec.rows)
        cmin = std::min(cmin, r.depth_m), cmax = std::max(cmax, r.depth_m);
    for (auto &p : m.curve) {
        ymax = std::max(ymax, p.second * std::max(1.0, K));
        // the residual panel is scaled to the cards' depths; the dashed curve may leave it
        if (has_pov && p.first >= cmin && p.first <= cmax)
            emax = std::max(emax, std::fabs(p.second * (K - 1)));
    }
    std::ostringstream lib, pov;
    for (auto &r : sec.rows) {
        lo = std::min(lo, r.depth_m);
        hi = std::max(hi, r.depth_m);
        for (int k = 0; k < 2; k++) {
            const Measured &x = k ? r.povray : r.libdof;
            if (!x.present || !x.ok)
                continue;
            double se = std::isfinite(x.se_px) ? x.se_px : 0;
            ymax = std::max(ymax, x.coc_px + se);
            emax = std::max(emax, std::fabs(x.err_px) + se);
            (k ? pov : lib) << jnum(r.depth_m) << " " << jnum(x.coc_px) << " " << jnum(x.err_px)
                            << " " << jnum(se) << "\n";
        }
    }
    ymax = ymax < 1 ? 1 : ymax * 1.08;
    emax *= 1.2;
    std::ostringstream g;
    g << "set encoding utf8\n"
      << "set terminal svg size 640,540 fixed font 'DejaVu Sans,12' background '#ffffff'\n"
      << "set output " << gp_str(dir + "/" + sec.svg) << "\n"
      << "$curve << EOD\n";
    for (auto &p : m.curve)
        g << jnum(p.first) << " " << jnum(p.second) << "\n";
    g << "EOD\n$lib << EOD\n" << lib.str() << "EOD\n$pov << EOD\n" << pov.str() << "EOD\n";
    g << "set multiplot\n"
      << "set logscale x\nset xrange [" << jnum(lo / 1.05) << ":" << jnum(hi * 1.05) << "]\n"
      << "set grid xtics mxtics ytics lc rgb '#dddddd' lw 1\n"
      << "set border lc rgb '#444444'\nset mxtics 10\n"
      << "set lmargin at screen 0.12\nset rmargin at screen 0.97\n";
    if (std::isfinite(m.focus) && m.f_number > 0) {
        g << "set arrow 1 from " << jnum(m.focus) << ", graph 0 to " << jnum(m.focus)
          << ", graph 1 nohead dt 3 lw 1.5 lc rgb '#c0392b'\n"
          << "set label 1 " << gp_str("focus " + metres(m.focus)) << " at " << jnum(m.focus)
          << ", graph 0.93 offset 0.5,0 left textcolor rgb '#c0392b'\n";
    } else
        g << "set label 1 " << gp_str(m.f_number > 0 ? "focus at ∞" : "pinhole: no blur")
          << " at graph 0.98, graph 0.93 right textcolor rgb '#c0392b'\n";
    // top panel: CoC over depth
    g << "set tmargin at screen 0.895\nset bmargin at screen 0.40\n"
      << "set format x ''\nunset xlabel\nset ylabel 'CoC diameter (px)'\n"
      << "set yrange [0:" << jnum(ymax) << "]\n"
      << "set key at screen 0.545,0.99 center top horizontal maxrows 2 samplen 2.5 spacing 1.1 "
         "width -1 font ',11'\n";
    std::vector<std::string> items = {
        "$curve using 1:2 with lines lw 2 lc rgb '#222222' title 'predicted (dof\\_coc\\_px)'"};
    if (has_pov && m.f_number > 0)
        items.push_back("$curve using 1:($2*" + jnum(K) +
                        ") with lines dt 2 lw 1.5 lc rgb '#e67e22' title " +
                        gp_str("POV-Ray expected (× " + fmt(K, 3) + ")"));
    if (has_pov && !pov.str().empty())
        items.push_back("$pov using 1:2:4 with yerrorbars pt 9 ps 0.9 lw 1.2 lc rgb '#9b2fae' "
                        "title 'POV-Ray measured ± se'");
    if (has_lib && !lib.str().empty())
        items.push_back("$lib using 1:2:4 with yerrorbars pt 7 ps 0.7 lw 1.2 lc rgb '#1f77b4' "
                        "title 'libdof measured ± se'");
    g << "plot ";
    for (size_t i = 0; i < items.size(); i++)
        g << (i ? ", \\\n     " : "") << items[i];
    g << "\n";
    // bottom panel: measured - predicted
    g << "unset key\nunset label 1\n"
      << "set tmargin at screen 0.37\nset bmargin at screen 0.10\n"
      << "set format x '%g'\nset xlabel 'depth from the lens (m, log scale)'\n"
      << "set ylabel 'measured − predicted (px)'\n"
      << "set yrange [" << jnum(-emax) << ":" << jnum(emax) << "]\n";
    items = {"0 with lines lw 1.5 lc rgb '#222222' notitle"};
    if (has_pov && m.f_number > 0)
        items.push_back("$curve using 1:($2*" + jnum(K - 1) +
                        ") with lines dt 2 lw 1.5 lc rgb '#e67e22' notitle");
    if (has_pov && !pov.str().empty())
        items.push_back("$pov using 1:3:4 with yerrorbars pt 9 ps 0.9 lw 1.2 lc rgb '#9b2fae' notitle");
    if (has_lib && !lib.str().empty())
        items.push_back("$lib using 1:3:4 with yerrorbars pt 7 ps 0.7 lw 1.2 lc rgb '#1f77b4' notitle");
    g << "plot ";
    for (size_t i = 0; i < items.size(); i++)
        g << (i ? ", \\\n     " : "") << items[i];
    g << "\nunset multiplot\nset output\n";

    std::string script = dir + "/." + sec.svg + ".gp";
    write_file(script, g.str());
    std::remove((dir + "/" + sec.svg).c_str());
    RunResult r = run_command({gnuplot, script});
    struct stat st;
    bool ok = r.status == 0 && stat((dir + "/" + sec.svg).c_str(), &st) == 0 && st.st_size > 0;
    if (!ok)
        throw std::runtime_error("gnuplot failed on " + script + " (kept for inspection):\n" + r.log);
    std::remove(script.c_str());
}

const char *css = R"CSS(
:root { --fg: #1d2330; --muted: #5b6372; --line: #d8dce3; --zebra: #f5f7fa; --lib: #1f77b4; --pov: #9b2fae; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", sans-serif; color: var(--fg); background: #fff; }
main { max-width: 1240px; margin: 0 auto; padding: 18px 20px 40px; }
h1 { font-size: 26px; margin: 4px 0 2px; }
h2 { font-size: 20px; margin: 34px 0 4px; padding-top: 10px; border-top: 2px solid var(--line); }
h3 { font-size: 15px; margin: 16px 0 6px; }
p { margin: 4px 0 8px; }
a { color: #1a5fb4; }
.meta, .note, figcaption, .caption { color: var(--muted); font-size: 13px; }
.lens { font-size: 14px; }
nav { font-size: 13px; margin: 8px 0 0; }
nav a { display: inline-block; margin: 0 10px 4px 0; }
.selfcheck { font-size: 13px; font-family: ui-monospace, "DejaVu Sans Mono", monospace; padding: 3px 8px; border-radius: 4px; display: inline-block; background: #eee; }
.selfcheck.ok { background: #e3f5e1; color: #1e6b24; }
.selfcheck.fail { background: #fde2e1; color: #a4161a; }
.wrap { overflow-x: auto; }
table.data { border-collapse: collapse; font-size: 13px; font-variant-numeric: tabular-nums; margin: 6px 0; }
table.data th, table.data td { padding: 3px 8px; border-bottom: 1px solid var(--line); white-space: nowrap; }
table.data thead th { background: #eef1f5; border-bottom: 2px solid #c4cad4; font-weight: 600; white-space: normal; vertical-align: bottom; }
#summary-table thead th { max-width: 110px; }
table.data tbody tr:nth-child(even) { background: var(--zebra); }
table.data td.r, table.data th.r { text-align: right; }
table.data td.l, table.data th.l { text-align: left; }
table.data tr.total td { font-weight: 600; border-top: 2px solid #c4cad4; }
th.lib { color: var(--lib); } th.pov { color: var(--pov); }
table.data th.group { text-align: center; border-bottom: 1px solid #c4cad4; }
.pair { display: grid; grid-template-columns: 1fr 1fr; gap: 14px; align-items: start; margin: 8px 0; }
figure { margin: 0; }
figure img { display: block; width: 100%; height: auto; border: 1px solid var(--line); background: #000; }
figure img.plot { background: #fff; }
figcaption { margin-top: 3px; }
.missing { padding: 40px 10px; text-align: center; border: 1px dashed var(--line); color: var(--muted); font-size: 13px; }
footer { margin-top: 30px; padding-top: 8px; border-top: 2px solid var(--line); }
)CSS";

const char *selfcheck_js = R"JS(
window.addEventListener('load', function () {
  var fails = [], imgs = document.images, nimg = 0, ntab = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) nimg++;
    else fails.push('image ' + imgs[i].getAttribute('src') + ' did not load');
  }
  var tables = document.querySelectorAll('table.data');
  for (var j = 0; j < tables.length; j++) {
    var t = tables[j], body = t.tBodies.length ? t.tBodies[0] : null;
    if (body && body.rows.length > 0) ntab++;
    else fails.push('table ' + (t.id || j) + ' has no body row');
  }
  var want_img = +document.body.getAttribute('data-images');
  var want_tab = +document.body.getAttribute('data-tables');
  if (imgs.length !== want_img) fails.push(imgs.length + ' images in the page, ' + want_img + ' written');
  if (tables.length !== want_tab) fails.push(tables.length + ' tables in the page, ' + want_tab + ' written');
  var ok = fails.length === 0;
  document.body.setAttribute('data-selfcheck', ok ? 'ok' : 'fail: ' + fails.join('; '));
  var text = ok ? 'self-check: ' + nimg + ' images loaded, ' + ntab + ' tables filled'
                : 'self-check FAILED: ' + fails.join('; ');
  ['selfcheck-top', 'selfcheck'].forEach(function (id) {
    var e = document.getElementById(id);
    if (e) { e.textContent = text; e.className = 'selfcheck ' + (ok ? 'ok' : 'fail'); }
  });
});
)JS";

std::string now_text()
{
    std::time_t t = std::time(nullptr);
    char b[64];
    std::strftime(b, sizeof b, "%Y-%m-%d %H:%M %Z", std::localtime(&t));
    return b;
}

std::string count(size_t n, const char *what)
{
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

std::string time_cell(double s) { return std::isfinite(s) ? fmt(s, 2) : "—"; }

std::string ratio_cell(const Stats &l, const Stats &p)
{
    return l.present && p.present && l.seconds > 0 && std::isfinite(p.seconds)
               ? fmt(p.seconds / l.seconds, 2)
               : "—";
}

[[noreturn]] void report_usage(const std::string &m)
{
    std::cerr << "povcompare report: " << m
              << "\nusage: povcompare report DIR [--title TEXT] [--diff-scale K]" << std::endl;
    std::exit(2);
}

} // namespace

// ------------------------------------------------------------ the command

int cmd_report(int argc, char **argv)
{
    std::string dir, title = "povcompare: libdof and POV-Ray 3.7 depth of field";
    double scale = 4;
    for (int i = 2; i < argc; i++) {
        std::string a = argv[i];
        if (a == "--title") {
            if (i + 1 >= argc)
                report_usage("--title needs a text");
            title = argv[++i];
        } else if (a == "--diff-scale") {
            if (i + 1 >= argc)
                report_usage("--diff-scale needs a number");
            char *end = nullptr;
            scale = std::strtod(argv[++i], &end);
            if (*end || !(scale > 0) || !std::isfinite(scale))
                report_usage("--diff-scale expects a positive number");
        } else if (!a.empty() && a[0] == '-')
            report_usage("unknown option '" + a + "'");
        else if (dir.empty())
            dir = a;
        else
            report_usage("one directory only (got '" + dir + "' and '" + a + "')");
    }
    if (dir.empty())
        report_usage("needs the directory written by `povcompare compare --out DIR`");
    while (dir.size() > 1 && dir.back() == '/')
        dir.pop_back();
    auto fail = [&](const std::string &m) {
        std::cerr << "povcompare report: " << m << std::endl;
        return 2;
    };
    if (!is_dir(dir))
        return fail(dir + ": not a directory");

    std::string gnuplot = find_executable("gnuplot");
    if (gnuplot.empty())
        return fail("gnuplot was not found on PATH; the plots are drawn with it: install "
                    "Debian's gnuplot-nox (apt-get install gnuplot-nox, or scripts/deps.sh compare)");

    std::vector<Row> rows;
    std::string source;
    if (is_file(dir + "/table.json")) {
        source = "table.json";
        rows = rows_from_json(dir + "/table.json");
    } else if (is_file(dir + "/table.csv")) {
        source = "table.csv";
        rows = rows_from_csv(dir + "/table.csv");
    } else
        return fail(dir + " has neither table.json nor table.csv: run `povcompare compare "
                    "SCENE.pov... --out " + dir + "` first");
    if (rows.empty())
        return fail(dir + "/" + source + " has no rows");
    if (!is_file(dir + "/scenes.json"))
        return fail(dir + "/scenes.json is missing: it holds the lenses and predicted curves "
                    "and is written by `povcompare compare`; rerun compare into " + dir);
    std::map<std::string, SceneMeta> metas = scenes_from_json(dir + "/scenes.json");

    // sections in the order of the table
    std::vector<Section> secs;
    std::map<std::string, size_t> at;
    for (auto &r : rows) {
        if (!at.count(r.scene)) {
            at[r.scene] = secs.size();
            secs.emplace_back();
            secs.back().label = r.scene;
        }
        secs[at[r.scene]].rows.push_back(r);
    }
    for (auto &s : secs) {
        auto it = metas.find(s.label);
        if (it == metas.end())
            return fail(dir + "/scenes.json has no entry for '" + s.label + "' (" + source +
                        " and scenes.json come from different runs? rerun compare)");
        s.meta = it->second;
        s.lib = stats_of(s.rows, false);
        s.pov = stats_of(s.rows, true);
        s.scale = scale;
        if (!s.lib.present && !s.pov.present)
            return fail(dir + "/" + source + ": '" + s.label + "' has no measurement from either renderer");
        for (int k = 0; k < 2; k++) {
            bool present = k ? s.pov.present : s.lib.present;
            std::string exr = "images/" + s.label + (k ? "-povray.exr" : "-libdof.exr");
            if (present && !is_file(dir + "/" + exr))
                return fail(dir + "/" + exr + " is missing (the table has " +
                            (k ? "POV-Ray" : "libdof") + " results for " + s.label + ")");
        }
    }

    int n_images = 0;
    for (auto &s : secs) {
        cv::Mat lin[2];
        for (int k = 0; k < 2; k++) {
            if (!(k ? s.pov.present : s.lib.present))
                continue;
            std::string base = "images/" + s.label + (k ? "-povray" : "-libdof");
            lin[k] = read_rgb(dir + "/" + base + ".exr");
            write_png(dir + "/" + base + ".png", tone_map(lin[k]));
            s.png[k] = base + ".png";
            n_images++;
        }
        if (!lin[0].empty() && !lin[1].empty()) {
            s.diff_png = "images/" + s.label + "-diff.png";
            s.diff = write_diff(lin[0], lin[1], scale, dir + "/" + s.diff_png);
            if (s.diff.done)
                n_images++;
            else
                s.diff_png.clear();
        } else
            s.diff.why = "only one renderer was run";
        s.svg = s.label + "-coc.svg";
        plot(gnuplot, dir, s);
        n_images++;
    }

    // the summary, over every label and in total
    Stats all_lib, all_pov;
    {
        all_lib = stats_of(rows, false);
        all_pov = stats_of(rows, true);
        double tl = 0, tp = 0;
        for (auto &s : secs) {
            if (s.lib.present && std::isfinite(s.lib.seconds))
                tl += s.lib.seconds;
            if (s.pov.present && std::isfinite(s.pov.seconds))
                tp += s.pov.seconds;
        }
        all_lib.seconds = tl;
        all_pov.seconds = tp;
    }
    int n_cards = (int)rows.size();
    std::string when = now_text();
    const std::string err_def =
        "Error = measured − predicted CoC diameter; the prediction is libdof's dof_coc_px for "
        "the scene's lens and image size. POV-Ray's finite lens-sample pattern makes its blur "
        "read smaller by a known factor (README, POV-Ray's sampling): “vs expected” is "
        "|measured − predicted × factor|. Times are render wall-clock seconds of the whole image.";
    const std::string preview_caption =
        "Previews: the EXR renders tone-mapped linearly — clamped to [0, 1], sRGB-encoded, 8-bit PNG.";
    auto diff_caption = [&](const Section &s) {
        std::ostringstream o;
        o << "|libdof − POV-Ray| summed over R, G, B, shown as grey = min(1, " << gfmt(s.scale)
          << " × Σ|Δ|) (linear, not sRGB-encoded): white means Σ|Δ| ≥ " << fmt(1 / s.scale, 3)
          << ". Max Σ|Δ| = " << fmt(s.diff.max, 4) << " at (" << s.diff.max_x << ", "
          << s.diff.max_y << "), mean " << fmt(s.diff.mean, 5) << ", "
          << fmt(100 * s.diff.saturated, 2) << " % of pixels saturated.";
        return o.str();
    };
    auto plot_caption = [&](const Section &s) {
        std::string c = "Measured CoC diameter (points, ± one standard error) against the "
                        "prediction (solid curve) over depth from the lens, log axis";
        if (s.pov.present && s.meta.f_number > 0)
            c += "; dashed: what POV-Ray's sample pattern is expected to show (× " +
                 fmt(s.meta.povray_factor, 4) + ")";
        if (std::isfinite(s.meta.focus) && s.meta.f_number > 0)
            c += "; dotted red line: focus at " + metres(s.meta.focus);
        return c + ". Lower panel: measured − predicted.";
    };

    // ---------------- index.html
    std::ostringstream h;
    int n_tables = 1 + (int)secs.size();
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << html(title) << "</title>\n<style>" << css << "</style>\n</head>\n"
      << "<body data-selfcheck=\"pending\" data-images=\"" << n_images << "\" data-tables=\""
      << n_tables << "\">\n<main>\n<header>\n<h1>" << html(title) << "</h1>\n"
      << "<p class=\"meta\">Generated " << html(when) << " by <code>povcompare report</code> from "
      << html(source) << " and scenes.json: " << count(secs.size(), "scene label") << ", "
      << count(n_cards, "card") << ". Data: <a href=\"table.csv\">table.csv</a> · <a href=\"table.json\">table.json</a>"
      << " · <a href=\"scenes.json\">scenes.json</a> · <a href=\"report.md\">report.md</a></p>\n"
      << "<p><span id=\"selfcheck-top\" class=\"selfcheck\">self-check: not run (JavaScript off?)"
      << "</span></p>\n<nav>Scenes: ";
    for (auto &s : secs)
        h << "<a href=\"#" << anchor(s.label) << "\">" << html(s.label) << "</a>";
    h << "</nav>\n</header>\n";

    h << "<section id=\"summary\">\n<h2>Summary</h2>\n<div class=\"wrap\"><table class=\"data\" "
         "id=\"summary-table\">\n<thead>\n<tr><th rowspan=\"2\" class=\"l\">scene</th>"
         "<th colspan=\"4\" class=\"group lib\">libdof</th><th colspan=\"5\" class=\"group pov\">"
         "POV-Ray 3.7</th><th rowspan=\"2\" class=\"r\">time ratio<br>POV-Ray / libdof</th></tr>\n"
         "<tr><th class=\"r lib\">worst |error| (px)</th><th class=\"r lib\">mean |error| (px)</th>"
         "<th class=\"r lib\">cards</th><th class=\"r lib\">time (s)</th>"
         "<th class=\"r pov\">worst |error| (px)</th><th class=\"r pov\">mean |error| (px)</th>"
         "<th class=\"r pov\">worst vs expected (px)</th><th class=\"r pov\">cards</th>"
         "<th class=\"r pov\">time (s)</th></tr>\n</thead>\n<tbody>\n";
    auto summary_cells = [&](const Stats &l, const Stats &p) {
        std::ostringstream o;
        o << "<td class=\"r\">" << (l.present ? num(l.worst, 3) : "—") << "</td><td class=\"r\">"
          << (l.present ? num(l.mean, 3) : "—") << "</td><td class=\"r\">" << cards_cell(l)
          << "</td><td class=\"r\">" << (l.present ? time_cell(l.seconds) : "—")
          << "</td><td class=\"r\">" << (p.present ? num(p.worst, 3) : "—")
          << "</td><td class=\"r\">" << (p.present ? num(p.mean, 3) : "—")
          << "</td><td class=\"r\">" << (p.present ? num(p.worst_expected, 3) : "—")
          << "</td><td class=\"r\">" << cards_cell(p) << "</td><td class=\"r\">"
          << (p.present ? time_cell(p.seconds) : "—") << "</td><td class=\"r\">"
          << ratio_cell(l, p) << "</td>";
        return o.str();
    };
    for (auto &s : secs)
        h << "<tr><td class=\"l\"><a href=\"#" << anchor(s.label) << "\">" << html(s.label)
          << "</a></td>" << summary_cells(s.lib, s.pov) << "</tr>\n";
    if (secs.size() > 1)
        h << "<tr class=\"total\"><td class=\"l\">all scenes</td>" << summary_cells(all_lib, all_pov)
          << "</tr>\n";
    h << "</tbody>\n</table></div>\n<p class=\"note\">" << html(err_def)
      << " The total row's time ratio is of the summed times.</p>\n</section>\n";

    for (auto &s : secs) {
        h << "<section class=\"scene\" id=\"" << anchor(s.label) << "\">\n<h2>" << html(s.label)
          << "</h2>\n<p class=\"lens\">" << html(lens_line(s.meta, s.pov.present)) << "</p>\n<div class=\"pair\">\n";
        for (int k = 0; k < 2; k++) {
            const Stats &st = k ? s.pov : s.lib;
            const char *who = k ? "POV-Ray 3.7" : "libdof (doftrace)";
            if (s.png[k].empty()) {
                h << "<figure><div class=\"missing\">" << who << " was not run</div></figure>\n";
                continue;
            }
            h << "<figure><img src=\"" << url(s.png[k]) << "\" width=\"" << s.meta.width
              << "\" height=\"" << s.meta.height << "\" alt=\"" << who << " render of "
              << html(s.label) << "\"><figcaption><b>" << who << "</b> — render "
              << time_cell(st.seconds) << " s wall, " << time_cell(st.cpu) << " s CPU; "
              << "<a href=\"" << url("images/" + s.label + (k ? "-povray.exr" : "-libdof.exr"))
              << "\">EXR</a></figcaption></figure>\n";
        }
        h << "</div>\n<p class=\"caption\">" << html(preview_caption) << "</p>\n<div class=\"pair\">\n";
        if (!s.diff_png.empty())
            h << "<figure><img src=\"" << url(s.diff_png) << "\" width=\"" << s.meta.width
              << "\" height=\"" << s.meta.height << "\" alt=\"difference of the two renders\">"
              << "<figcaption><b>Difference</b>: " << html(diff_caption(s)) << "</figcaption></figure>\n";
        else
            h << "<figure><div class=\"missing\">No difference image: " << html(s.diff.why)
              << "</div></figure>\n";
        h << "<figure><img class=\"plot\" src=\"" << url(s.svg) << "\" width=\"640\" height=\"540\" "
          << "alt=\"CoC over depth for " << html(s.label) << "\"><figcaption><b>CoC over depth</b>: "
          << html(plot_caption(s)) << "</figcaption></figure>\n</div>\n";
        MdTable t = md_table(s.rows);
        h << "<h3>Per card</h3>\n<div class=\"wrap\"><table class=\"data\" id=\"table-"
          << anchor(s.label) << "\">\n<thead><tr>";
        std::string group;   // "error" and "± se" belong to the renderer column before them
        for (size_t i = 0; i < t.head.size(); i++) {
            const std::string &c = t.head[i];
            if (c.rfind("libdof", 0) == 0)
                group = " lib";
            else if (c.rfind("POV-Ray", 0) == 0)
                group = " pov";
            else if (c != "error" && c != "± se")
                group.clear();
            h << "<th class=\"" << (t.right[i] ? "r" : "l") << group << "\">" << html(c) << "</th>";
        }
        h << "</tr></thead>\n<tbody>\n";
        for (auto &r : t.body) {
            h << "<tr>";
            for (size_t i = 0; i < r.size(); i++)
                h << "<td class=\"" << (i < t.right.size() && t.right[i] ? "r" : "l") << "\">"
                  << html(r[i]) << "</td>";
            h << "</tr>\n";
        }
        h << "</tbody>\n</table></div>\n";
        std::vector<std::string> notes;
        for (auto &r : s.rows)
            for (int k = 0; k < 2; k++) {
                const Measured &m = k ? r.povray : r.libdof;
                if (m.present && !m.ok)
                    notes.push_back(std::string(k ? "POV-Ray" : "libdof") + " " + r.target +
                                    ": fit failed" + (m.note.empty() ? "" : " — " + m.note));
            }
        for (auto &n : notes)
            h << "<p class=\"note\">" << html(n) << "</p>\n";
        h << "</section>\n";
    }
    h << "<footer><p><span id=\"selfcheck\" class=\"selfcheck\">self-check: not run (JavaScript off?)"
      << "</span></p><p class=\"meta\">" << html(err_def) << "</p></footer>\n</main>\n<script>"
      << selfcheck_js << "</script>\n</body>\n</html>\n";

    // ---------------- report.md
    std::ostringstream md;
    md << "# " << title << "\n\nGenerated " << when << " by `povcompare report` from " << source
       << " and scenes.json: " << count(secs.size(), "scene label") << ", "
       << count(n_cards, "card") << ". Data: [table.csv](table.csv), [table.json](table.json), "
          "[scenes.json](scenes.json); the page: [index.html](index.html).\n\n## Summary\n\n"
       << "| scene | libdof worst \\|error\\| (px) | libdof mean \\|error\\| (px) | libdof cards | "
          "libdof time (s) | POV-Ray worst \\|error\\| (px) | POV-Ray mean \\|error\\| (px) | "
          "POV-Ray worst vs expected (px) | POV-Ray cards | POV-Ray time (s) | "
          "time ratio POV-Ray / libdof |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    auto md_summary = [&](const std::string &name, const Stats &l, const Stats &p) {
        md << "| " << name << " | " << (l.present ? num(l.worst, 3) : "—") << " | "
           << (l.present ? num(l.mean, 3) : "—") << " | " << cards_cell(l) << " | "
           << (l.present ? time_cell(l.seconds) : "—") << " | "
           << (p.present ? num(p.worst, 3) : "—") << " | " << (p.present ? num(p.mean, 3) : "—")
           << " | " << (p.present ? num(p.worst_expected, 3) : "—") << " | " << cards_cell(p)
           << " | " << (p.present ? time_cell(p.seconds) : "—") << " | " << ratio_cell(l, p)
           << " |\n";
    };
    for (auto &s : secs)
        md_summary("[" + s.label + "](#" + anchor(s.label) + ")", s.lib, s.pov);
    if (secs.size() > 1)
        md_summary("**all scenes**", all_lib, all_pov);
    md << "\n" << err_def << " The total row's time ratio is of the summed times.\n";
    for (auto &s : secs) {
        md << "\n<a id=\"" << anchor(s.label) << "\"></a>\n\n## " << s.label << "\n\n"
           << lens_line(s.meta, s.pov.present) << ".\n\n| libdof (doftrace) | POV-Ray 3.7 |\n|---|---|\n| ";
        for (int k = 0; k < 2; k++) {
            const Stats &st = k ? s.pov : s.lib;
            if (s.png[k].empty())
                md << "not run";
            else
                md << "![" << (k ? "POV-Ray" : "libdof") << "](" << url(s.png[k]) << ") render "
                   << time_cell(st.seconds) << " s";
            md << " | ";
        }
        md << "\n\n" << preview_caption << "\n\n";
        if (!s.diff_png.empty())
            md << "![difference](" << url(s.diff_png) << ")\n\nDifference: " << diff_caption(s)
               << "\n\n";
        else
            md << "No difference image: " << s.diff.why << ".\n\n";
        md << "![CoC over depth](" << url(s.svg) << ")\n\n" << plot_caption(s) << "\n\n"
           << md_table_text(md_table(s.rows));
        for (auto &r : s.rows)
            for (int k = 0; k < 2; k++) {
                const Measured &m = k ? r.povray : r.libdof;
                if (m.present && !m.ok)
                    md << "\n- " << (k ? "POV-Ray " : "libdof ") << r.target << ": fit failed"
                       << (m.note.empty() ? "" : " — " + m.note);
            }
        md << "\n";
    }

    write_file(dir + "/index.html", h.str());
    write_file(dir + "/report.md", md.str());
    std::cerr << "povcompare report: wrote " << dir << "/index.html and " << dir << "/report.md ("
              << count(secs.size(), "scene label") << ", " << count(n_images, "image") << ", "
              << count(n_tables, "table") << ")" << std::endl;
    return 0;
}

} // namespace pc
