#include "table.hpp"

#include "json_read.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace pc {

const std::vector<std::string> &csv_columns()
{
    static const std::vector<std::string> c = {
        "scene", "target", "depth_m", "predicted_coc_px", "libdof_coc_px", "libdof_err_px",
        "povray_coc_px", "povray_err_px", "spp", "libdof_s", "povray_s",
        // beyond the documented eleven
        "libdof_se_px", "povray_se_px", "povray_expected_coc_px", "side", "aperture", "f_number", "focus_m", "width",
        "height", "libdof_cpu_s", "povray_cpu_s", "libdof_note", "povray_note",
        "libdof_coc_sq_se_px2", "povray_coc_sq_se_px2", "libdof_z", "povray_z"};
    return c;
}

double z_score(double coc_px, double coc_sq_se_px2, double reference_px)
{
    if (!(coc_sq_se_px2 > 0) || !std::isfinite(coc_sq_se_px2))
        return NAN;
    return (coc_px * std::fabs(coc_px) - reference_px * std::fabs(reference_px)) / coc_sq_se_px2;
}

std::string fmt(double v, int digits)
{
    if (!std::isfinite(v))
        return "";
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

static std::string csv_quote(const std::string &s)
{
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

static std::string side_name(int s) { return s < 0 ? "near" : s > 0 ? "far" : "focus"; }

static int side_of(const std::string &s) { return s == "near" ? -1 : s == "far" ? 1 : 0; }

std::string to_csv(const std::vector<Row> &rows)
{
    std::ostringstream o;
    const auto &cols = csv_columns();
    for (size_t i = 0; i < cols.size(); i++)
        o << (i ? "," : "") << cols[i];
    o << "\n";
    for (auto &r : rows) {
        auto m = [](const Measured &x, double v, int d) { return x.present && x.ok ? fmt(v, d) : ""; };
        o << csv_quote(r.scene) << "," << csv_quote(r.target) << "," << fmt(r.depth_m, 6) << ","
          << fmt(r.predicted_coc_px, 4) << "," << m(r.libdof, r.libdof.coc_px, 4) << ","
          << m(r.libdof, r.libdof.err_px, 4) << "," << m(r.povray, r.povray.coc_px, 4) << ","
          << m(r.povray, r.povray.err_px, 4) << "," << r.spp << ","
          << (r.libdof.present ? fmt(r.libdof.seconds, 3) : "") << ","
          << (r.povray.present ? fmt(r.povray.seconds, 3) : "") << ","
          << m(r.libdof, r.libdof.se_px, 4) << "," << m(r.povray, r.povray.se_px, 4) << ","
          << (r.povray.present ? fmt(r.povray_expected_coc_px, 4) : "") << "," << side_name(r.side) << "," << r.aperture << "," << fmt(r.f_number, 4) << ","
          << (r.focus_m > 0 ? fmt(r.focus_m, 6) : "inf") << "," << r.width << "," << r.height
          << "," << (r.libdof.present ? fmt(r.libdof.cpu_seconds, 3) : "") << ","
          << (r.povray.present ? fmt(r.povray.cpu_seconds, 3) : "") << ","
          << csv_quote(r.libdof.note) << "," << csv_quote(r.povray.note) << ","
          << m(r.libdof, r.libdof.coc_sq_se_px2, 6) << "," << m(r.povray, r.povray.coc_sq_se_px2, 6) << ","
          << m(r.libdof, r.libdof.z, 3) << "," << m(r.povray, r.povray.z, 3) << "\n";
    }
    return o.str();
}

CellTable card_cells(const std::vector<Row> &rows, bool scene_column)
{
    CellTable t;
    t.head = {"scene", "target", "depth (m)", "side", "predicted CoC (px)", "libdof (px)", "error",
              "± se", "POV-Ray (px)", "error", "± se", "POV-Ray expected (px)", "spp",
              "libdof s", "POV-Ray s"};
    t.right = {false, false, true, false, true, true, true, true,
               true, true, true, true, true, true, true};
    auto cell = [](const Measured &x, double v, int d) {
        if (!x.present)
            return std::string("—");
        return x.ok ? fmt(v, d) : std::string("fit failed");
    };
    for (auto &r : rows)
        t.body.push_back({r.scene, r.target, fmt(r.depth_m, 4), side_name(r.side),
                          fmt(r.predicted_coc_px, 3), cell(r.libdof, r.libdof.coc_px, 3),
                          cell(r.libdof, r.libdof.err_px, 3), cell(r.libdof, r.libdof.se_px, 3),
                          cell(r.povray, r.povray.coc_px, 3), cell(r.povray, r.povray.err_px, 3),
                          cell(r.povray, r.povray.se_px, 3),
                          r.povray.present ? fmt(r.povray_expected_coc_px, 3) : "—",
                          std::to_string(r.spp),
                          r.libdof.present ? fmt(r.libdof.seconds, 2) : "—",
                          r.povray.present ? fmt(r.povray.seconds, 2) : "—"});
    if (!scene_column) {
        t.head.erase(t.head.begin());
        t.right.erase(t.right.begin());
        for (auto &b : t.body)
            b.erase(b.begin());
    }
    return t;
}

std::string markdown_table(const CellTable &t)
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

std::string to_markdown(const std::vector<Row> &rows) { return markdown_table(card_cells(rows, true)); }

std::string json_string(const std::string &s)
{
    std::string q = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\')
            q += '\\', q += (char)c;
        else if (c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            q += b;
        } else
            q += (char)c;
    }
    return q + "\"";
}

static std::string json_num(double v, int d) { return std::isfinite(v) ? fmt(v, d) : "null"; }

std::string json_number(double v)
{
    if (!std::isfinite(v))
        return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

static std::string json_measured(const Measured &m)
{
    if (!m.present)
        return "null";
    std::ostringstream o;
    o << "{\"ok\": " << (m.ok ? "true" : "false") << ", \"coc_px\": "
      << (m.ok ? json_num(m.coc_px, 4) : "null") << ", \"err_px\": "
      << (m.ok ? json_num(m.err_px, 4) : "null") << ", \"se_px\": "
      << (m.ok ? json_num(m.se_px, 4) : "null") << ", \"coc_sq_se_px2\": "
      << (m.ok ? json_num(m.coc_sq_se_px2, 6) : "null") << ", \"z\": "
      << (m.ok ? json_num(m.z, 3) : "null") << ", \"seconds\": " << json_num(m.seconds, 3)
      << ", \"cpu_seconds\": " << json_num(m.cpu_seconds, 3) << ", \"note\": " << json_string(m.note)
      << "}";
    return o.str();
}

std::string to_json(const std::vector<Row> &rows)
{
    std::ostringstream o;
    o << "[\n";
    for (size_t i = 0; i < rows.size(); i++) {
        const Row &r = rows[i];
        o << "  {\"scene\": " << json_string(r.scene) << ", \"target\": " << json_string(r.target)
          << ", \"depth_m\": " << json_num(r.depth_m, 6) << ", \"side\": \"" << side_name(r.side)
          << "\", \"aperture\": " << json_string(r.aperture) << ", \"f_number\": "
          << json_num(r.f_number, 4) << ", \"focus_m\": "
          << (r.focus_m > 0 ? json_num(r.focus_m, 6) : "null") << ", \"predicted_coc_px\": "
          << json_num(r.predicted_coc_px, 4) << ", \"povray_expected_coc_px\": "
          << json_num(r.povray_expected_coc_px, 4) << ", \"spp\": " << r.spp << ", \"width\": "
          << r.width << ", \"height\": " << r.height << ",\n   \"libdof\": "
          << json_measured(r.libdof) << ",\n   \"povray\": " << json_measured(r.povray) << "}"
          << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    o << "]\n";
    return o.str();
}

void write_file(const std::string &path, const std::string &text)
{
    std::string tmp = path + ".tmp." + std::to_string(getpid());
    {
        std::ofstream f(tmp, std::ios::binary);
        if (!f)
            throw std::runtime_error(path + ": cannot write (" + tmp + " cannot be created)");
        f << text;
        f.flush();
        if (!f) {
            std::remove(tmp.c_str());
            throw std::runtime_error(path + ": write failed");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot be replaced");
    }
}

std::string read_file(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw std::runtime_error(path + ": cannot be read: " + std::strerror(errno));
    std::ostringstream o;
    o << f.rdbuf();
    return o.str();
}

// ------------------------------------------------------------ reading

static Measured measured_from_json(const Json &row, const char *k)
{
    Measured m;
    auto v = row.find(k);
    if (v == row.end() || !v->is_object())
        return m;
    m.present = true;
    auto ok = v->find("ok");
    m.ok = ok != v->end() && ok->is_boolean() && ok->get<bool>();
    m.coc_px = json_double(*v, "coc_px", NAN);
    m.err_px = json_double(*v, "err_px", NAN);
    m.se_px = json_double(*v, "se_px", NAN);
    m.coc_sq_se_px2 = json_double(*v, "coc_sq_se_px2", NAN);
    m.z = json_double(*v, "z", NAN);
    m.seconds = json_double(*v, "seconds", NAN);
    m.cpu_seconds = json_double(*v, "cpu_seconds", NAN);
    m.note = json_text(*v, "note");
    if (m.ok && !(std::isfinite(m.coc_px) && std::isfinite(m.err_px)))
        m.ok = false;
    return m;
}

std::vector<Row> read_table_json(const std::string &path)
{
    Json root = parse_json(path);
    if (!root.is_array())
        throw std::runtime_error(path + ": expected a JSON array of rows");
    std::vector<Row> rows;
    for (auto &e : root) {
        if (!e.is_object())
            throw std::runtime_error(path + ": a row is not a JSON object");
        Row r;
        r.scene = json_text(e, "scene");
        r.target = json_text(e, "target");
        r.depth_m = json_double(e, "depth_m", NAN);
        r.side = side_of(json_text(e, "side"));
        r.aperture = json_text(e, "aperture");
        r.f_number = json_double(e, "f_number", 0);
        r.focus_m = json_double(e, "focus_m", 0);
        r.predicted_coc_px = json_double(e, "predicted_coc_px", NAN);
        r.povray_expected_coc_px = json_double(e, "povray_expected_coc_px", NAN);
        r.spp = (int)json_double(e, "spp", 0);
        r.width = (int)json_double(e, "width", 0);
        r.height = (int)json_double(e, "height", 0);
        r.libdof = measured_from_json(e, "libdof");
        r.povray = measured_from_json(e, "povray");
        if (r.scene.empty() || r.target.empty())
            throw std::runtime_error(path + ": a row lacks its scene or target");
        rows.push_back(r);
    }
    return rows;
}

// One CSV line's fields (RFC 4180 quoting, a stray CR dropped).
static std::vector<std::string> csv_split(const std::string &line)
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

std::vector<Row> read_table_csv(const std::string &path)
{
    std::istringstream in(read_file(path));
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
        auto get = [&](const std::string &k) -> std::string {
            auto it = col.find(k);
            return it != col.end() && it->second < f.size() ? f[it->second] : "";
        };
        auto num = [&](const std::string &k) {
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
            std::string coc = get(p + "_coc_px");
            m.present = !get(p + "_s").empty() || !coc.empty() || !get(p + "_note").empty();
            m.ok = !coc.empty();
            m.coc_px = num(p + "_coc_px");
            m.err_px = num(p + "_err_px");
            m.se_px = num(p + "_se_px");
            m.coc_sq_se_px2 = num(p + "_coc_sq_se_px2");
            m.z = num(p + "_z");
            m.seconds = num(p + "_s");
            m.cpu_seconds = num(p + "_cpu_s");
            m.note = get(p + "_note");
        }
        rows.push_back(r);
    }
    return rows;
}

} // namespace pc
