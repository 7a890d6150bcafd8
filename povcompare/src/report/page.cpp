// The text of index.html and report.md: the summary table over every scene
// label, then per label the renders, their difference, the CoC plot and the
// per-card table (table.hpp's card_cells, as table.md shows them).
#include "report.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace pc {
namespace report {

std::string metres(double m)
{
    if (!std::isfinite(m))
        return "∞";
    char b[40];
    std::snprintf(b, sizeof b, "%.4g m", m);
    return b;
}

std::string count(size_t n, const char *what)
{
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

namespace {

// Text as HTML character data or an attribute value.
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

// A label as an element id: "s-" and its letters, digits, '-' and '_'.
std::string anchor(const std::string &label)
{
    std::string r = "s-";
    for (unsigned char c : label)
        r += std::isalnum(c) || c == '-' || c == '_' ? (char)c : '_';
    return r;
}

// Table cells: "—" where there is no number.
std::string num(double v, int d) { return std::isfinite(v) ? fmt(v, d) : "—"; }

std::string gfmt(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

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

std::string time_cell(double s) { return std::isfinite(s) ? fmt(s, 2) : "—"; }

std::string ratio_cell(const Stats &l, const Stats &p)
{
    return l.present && p.present && l.seconds > 0 && std::isfinite(p.seconds)
               ? fmt(p.seconds / l.seconds, 2)
               : "—";
}

// The page's style and its self-check, which tests/report_check.sh reads
// from the body's data-selfcheck attribute in headless Chromium.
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

const std::string err_def =
    "Error = measured − predicted CoC diameter; the prediction is libdof's dof_coc_px for "
    "the scene's lens and image size. POV-Ray's finite lens-sample pattern makes its blur "
    "read smaller by a known factor (README, POV-Ray's sampling): “vs expected” is "
    "|measured − predicted × factor|. Times are render wall-clock seconds of the whole image.";

const std::string preview_caption =
    "Previews: the EXR renders tone-mapped linearly — clamped to [0, 1], sRGB-encoded, 8-bit PNG.";

std::string diff_caption(const Section &s)
{
    std::ostringstream o;
    o << "|libdof − POV-Ray| summed over R, G, B, shown as grey = min(1, " << gfmt(s.scale)
      << " × Σ|Δ|) (linear, not sRGB-encoded): white means Σ|Δ| ≥ " << fmt(1 / s.scale, 3)
      << ". Max Σ|Δ| = " << fmt(s.diff.max, 4) << " at (" << s.diff.max_x << ", "
      << s.diff.max_y << "), mean " << fmt(s.diff.mean, 5) << ", "
      << fmt(100 * s.diff.saturated, 2) << " % of pixels saturated.";
    return o.str();
}

std::string plot_caption(const Section &s)
{
    std::string c = "Measured CoC diameter (points, ± one standard error) against the "
                    "prediction (solid curve) over depth from the lens, log axis";
    if (s.pov.present && s.meta.f_number > 0)
        c += "; dashed: what POV-Ray's sample pattern is expected to show (× " +
             fmt(s.meta.povray_factor, 4) + ")";
    if (std::isfinite(s.meta.focus) && s.meta.f_number > 0)
        c += "; dotted red line: focus at " + metres(s.meta.focus);
    return c + ". Lower panel: measured − predicted.";
}

} // namespace

std::string index_html(const Page &p)
{
    const std::string &title = p.title, &when = p.when, &source = p.source;
    const std::vector<Section> &secs = p.secs;
    const Stats &all_lib = p.all_lib, &all_pov = p.all_pov;
    const int n_cards = p.n_cards, n_images = p.n_images, n_tables = p.n_tables;
    std::ostringstream h;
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
        CellTable t = card_cells(s.rows, false);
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
    return h.str();
}

std::string report_md(const Page &p)
{
    const std::string &title = p.title, &when = p.when, &source = p.source;
    const std::vector<Section> &secs = p.secs;
    const Stats &all_lib = p.all_lib, &all_pov = p.all_pov;
    const int n_cards = p.n_cards;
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
           << markdown_table(card_cells(s.rows, false));
        for (auto &r : s.rows)
            for (int k = 0; k < 2; k++) {
                const Measured &m = k ? r.povray : r.libdof;
                if (m.present && !m.ok)
                    md << "\n- " << (k ? "POV-Ray " : "libdof ") << r.target << ": fit failed"
                       << (m.note.empty() ? "" : " — " + m.note);
            }
        md << "\n";
    }
    return md.str();
}

} // namespace report
} // namespace pc
