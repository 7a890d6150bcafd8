#include "report.hpp"

#include "run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

namespace pc {
namespace report {

// A single-quoted gnuplot string.
static std::string gp_str(const std::string &s)
{
    std::string r = "'";
    for (char c : s)
        r += c == '\'' ? std::string("''") : std::string(1, c);
    return r + "'";
}

// Numbers go into the script and its data blocks as json_number writes them
// (9 significant digits).
void plot(const std::string &gnuplot, const std::string &dir, const Section &sec)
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
            (k ? pov : lib) << json_number(r.depth_m) << " " << json_number(x.coc_px) << " " << json_number(x.err_px)
                            << " " << json_number(se) << "\n";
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
        g << json_number(p.first) << " " << json_number(p.second) << "\n";
    g << "EOD\n$lib << EOD\n" << lib.str() << "EOD\n$pov << EOD\n" << pov.str() << "EOD\n";
    g << "set multiplot\n"
      << "set logscale x\nset xrange [" << json_number(lo / 1.05) << ":" << json_number(hi * 1.05) << "]\n"
      << "set grid xtics mxtics ytics lc rgb '#dddddd' lw 1\n"
      << "set border lc rgb '#444444'\nset mxtics 10\n"
      << "set lmargin at screen 0.12\nset rmargin at screen 0.97\n";
    if (std::isfinite(m.focus) && m.f_number > 0) {
        g << "set arrow 1 from " << json_number(m.focus) << ", graph 0 to " << json_number(m.focus)
          << ", graph 1 nohead dt 3 lw 1.5 lc rgb '#c0392b'\n"
          << "set label 1 " << gp_str("focus " + metres(m.focus)) << " at " << json_number(m.focus)
          << ", graph 0.93 offset 0.5,0 left textcolor rgb '#c0392b'\n";
    } else
        g << "set label 1 " << gp_str(m.f_number > 0 ? "focus at ∞" : "pinhole: no blur")
          << " at graph 0.98, graph 0.93 right textcolor rgb '#c0392b'\n";
    // top panel: CoC over depth
    g << "set tmargin at screen 0.895\nset bmargin at screen 0.40\n"
      << "set format x ''\nunset xlabel\nset ylabel 'CoC diameter (px)'\n"
      << "set yrange [0:" << json_number(ymax) << "]\n"
      << "set key at screen 0.545,0.99 center top horizontal maxrows 2 samplen 2.5 spacing 1.1 "
         "width -1 font ',11'\n";
    std::vector<std::string> items = {
        "$curve using 1:2 with lines lw 2 lc rgb '#222222' title 'predicted (dof\\_coc\\_px)'"};
    if (has_pov && m.f_number > 0)
        items.push_back("$curve using 1:($2*" + json_number(K) +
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
      << "set yrange [" << json_number(-emax) << ":" << json_number(emax) << "]\n";
    items = {"0 with lines lw 1.5 lc rgb '#222222' notitle"};
    if (has_pov && m.f_number > 0)
        items.push_back("$curve using 1:($2*" + json_number(K - 1) +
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

} // namespace report
} // namespace pc
