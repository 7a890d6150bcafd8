#include "table.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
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
        "height", "libdof_cpu_s", "povray_cpu_s", "libdof_note", "povray_note"};
    return c;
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
          << csv_quote(r.libdof.note) << "," << csv_quote(r.povray.note) << "\n";
    }
    return o.str();
}

std::string to_markdown(const std::vector<Row> &rows)
{
    std::ostringstream o;
    o << "| scene | target | depth (m) | side | predicted CoC (px) | libdof (px) | error | "
         "± se | POV-Ray (px) | error | ± se | POV-Ray expected (px) | spp | libdof s | POV-Ray s |\n"
      << "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (auto &r : rows) {
        auto cell = [](const Measured &x, double v, int d) {
            if (!x.present)
                return std::string("—");
            return x.ok ? fmt(v, d) : std::string("fit failed");
        };
        o << "| " << r.scene << " | " << r.target << " | " << fmt(r.depth_m, 4) << " | "
          << side_name(r.side) << " | " << fmt(r.predicted_coc_px, 3) << " | "
          << cell(r.libdof, r.libdof.coc_px, 3) << " | " << cell(r.libdof, r.libdof.err_px, 3)
          << " | " << cell(r.libdof, r.libdof.se_px, 3) << " | "
          << cell(r.povray, r.povray.coc_px, 3) << " | " << cell(r.povray, r.povray.err_px, 3)
          << " | " << cell(r.povray, r.povray.se_px, 3) << " | "
          << (r.povray.present ? fmt(r.povray_expected_coc_px, 3) : "—") << " | " << r.spp << " | "
          << (r.libdof.present ? fmt(r.libdof.seconds, 2) : "—") << " | "
          << (r.povray.present ? fmt(r.povray.seconds, 2) : "—") << " |\n";
    }
    return o.str();
}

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

static std::string json_measured(const Measured &m)
{
    if (!m.present)
        return "null";
    std::ostringstream o;
    o << "{\"ok\": " << (m.ok ? "true" : "false") << ", \"coc_px\": "
      << (m.ok ? json_num(m.coc_px, 4) : "null") << ", \"err_px\": "
      << (m.ok ? json_num(m.err_px, 4) : "null") << ", \"se_px\": "
      << (m.ok ? json_num(m.se_px, 4) : "null") << ", \"seconds\": " << json_num(m.seconds, 3)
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

} // namespace pc
