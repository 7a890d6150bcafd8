// povcompare: render a scene in libdof and POV-Ray, measure the blur of every
// card at every depth, and compare both with the predicted circle of confusion.
// main() only dispatches: each command is in its own file (commands.hpp).
#include "args.hpp"
#include "commands.hpp"

#include "dof.h"

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

using namespace pc;

static const char *usage_text =
    "usage: povcompare compare SCENE.pov... --out DIR [options]\n"
    "       povcompare measure SCENE.pov IMAGE.exr [options]\n"
    "       povcompare export SCENE.pov --format json|mitsuba|pbrt|cycles -o FILE\n"
    "                  [--size WxH] [--spp N] [--declare N=V] [-L DIR]\n"
    "       povcompare parity SCENE.pov... [--blur] [--min-psnr DB] [--min-fraction F] [--size WxH]\n"
    "       povcompare report DIR [--title TEXT] [--diff-scale K]\n"
    "       povcompare sweep SCENE.pov... --out DIR [--spp 4,16,...] [--povray-spp ...]\n"
    "                  [--methods a,b] [--reference-spp N] [--adaptive-goal] [--repeat N]\n"
    "       povcompare corpus SCENE.pov... --out DIR [--size WxH[:SCENE,..]]... [--spp 4,16,64,256]\n"
    "                  [--adaptive-spp LIST] [--reconstruct-spp LIST] [--adaptive-reconstruct-spp LIST]\n"
    "                  [--povray-spp 4,16,64,100,256] [--povray-grid GRID|none]\n"
    "                  [--reference-spp N] [--repeat N] [--threads N] [--extend N] [--keep-images]\n"
    "                  [--note TEXT]\n"
    "       povcompare compare|sweep|corpus ... --emit-jobs FILE\n"
    "       povcompare compare|sweep|corpus ... --job ID\n"
    "       povcompare merge DIR [--quiet]\n"
    "       povcompare --help | --version\n"
    "\n"
    "compare: renders each scene (and each variant its header lists as\n"
    "  `// variant: NAME Decl=value ...`) in libdof (doftrace) and POV-Ray 3.7,\n"
    "  measures the blur of every card by a pixel-integrated edge-spread fit, and\n"
    "  writes DIR/table.csv, DIR/table.md, DIR/table.json and DIR/images/*.exr.\n"
    "measure: measures IMAGE.exr, rendered by any renderer from SCENE.pov's camera,\n"
    "  against the prediction; prints the table (and writes it with --out DIR),\n"
    "  each card's four edges beside its averaged figure, and checks the image:\n"
    "  mirrored, flipped or shifted against the camera, a polygon aperture turned\n"
    "  by 180/N deg, a failed fit's likely cause.  Exit 1 when a card is off the\n"
    "  tolerance (default 0.1 px + 1 %, or |z| <= 3) or a check fails.\n"
    "export: writes the scene for another renderer, every convention converted\n"
    "  (docs/export.md): json, the camera and every object, cards marked with\n"
    "  their front-face corners and radiance; mitsuba (Mitsuba 3 XML), pbrt\n"
    "  (pbrt-v4; both disk apertures only), cycles (a Blender bpy script); each\n"
    "  renders a 1-px box-filtered, linear float EXR named after FILE at --size\n"
    "  (default 640x480) with --spp samples (default DOF_Samples).\n"
    "sweep: renders each scene with every method (libdof: the write-up's random\n"
    "  square aperture, jittered square, concentric disk with strata, adaptive disk\n"
    "  and square; POV-Ray: disk and square at blur_samples N,N, and the disk with\n"
    "  its adaptive stop) over sample counts, times each, and\n"
    "  writes DIR/sweep.csv, sweep.md and a log-log plot sweep.svg of RMSE against\n"
    "  wall time; the reference is exact for card scenes, else a libdof render at\n"
    "  --reference-spp samples; times are the median of --repeat runs (3).\n"
    "corpus: the speed/accuracy trade front against front.  For each scene and\n"
    "  size: libdof --sampler jittered uniform at each --spp (which must hold 64)\n"
    "  and --adaptive at each --adaptive-spp (default: the --spp list), --reconstruct\n"
    "  at each --reconstruct-spp (default: the --spp list; summary.csv's\n"
    "  reconstruct_ray_ratio: uniform's camera rays over reconstruction's at\n"
    "  that RMSE; reconstruct_ray_cap: the most that ratio can be, from the\n"
    "  pixels reconstruction keeps as their own mean, which carry uniform's\n"
    "  error; reconstruct_kept_share: their share of uniform's squared error at\n"
    "  64 spp; reconstruct_time_ratio: uniform's wall time at 64 spp over\n"
    "  reconstruction's at that RMSE; reconstruct_reach_cap: the most any\n"
    "  reconstruction by the thin-lens rule can reach with those fallbacks,\n"
    "  each pixel drawing on the samples within its blur, its `reach`\n"
    "  channel), --adaptive --reconstruct --reconstruction-plan at each\n"
    "  --adaptive-reconstruct-spp (default: the --reconstruct-spp list;\n"
    "  adaptive_reconstruct_ray_ratio and _time_ratio, the same ratios);\n"
    "  POV-Ray blur_samples N,N at each\n"
    "  --povray-spp, and its\n"
    "  adaptive stop over --povray-grid min=A,..:max=B,..:conf=C,..:var=D,..\n"
    "  (default min=4,16:max=64,256:conf=0.9,0.99:var=1e-3,1e-4,1e-5, settings\n"
    "  with min > max skipped; 'none' for no adaptive POV-Ray).  The reference is\n"
    "  exact for scenes of emissive cards alone, else libdof uniform at\n"
    "  --reference-spp (default 16 x the largest --spp) in two halves at seeds no\n"
    "  scored render uses, its noise stated beside every RMSE.  Times: median of\n"
    "  --repeat runs (default 1, so that a corpus fits a benchmark run), each\n"
    "  renderer's start-up measured by an 8x6 render at 1 sample and reported\n"
    "  subtracted too.  Writes DIR/points.csv,\n"
    "  DIR/summary.csv (first size; summary-WxH.csv for the others), summary.md\n"
    "  (the grid that ran, fronts read at uniform libdof's 64-spp RMSE, the goals)\n"
    "  and DIR/SCENE-WxH.svg (RMSE against wall time and camera rays, log-log).\n"
    "  --size is repeatable (default 640x480); WxH:NAME,NAME renders that size for\n"
    "  the named scenes only (file names without .pov).  --extend N (default 0,\n"
    "  at most 4): a libdof method (adaptive, reconstruct, adaptive-reconstruct)\n"
    "  none of whose renders reaches uniform's 64-spp RMSE renders again at 4x\n"
    "  its largest count, up to N times, so that its ratios are read between two\n"
    "  renders instead of \"not reached\".  --note TEXT adds a\n"
    "  paragraph to summary.md (repeatable), e.g. what a run trimmed.\n"
    "parity: renders each scene with a pinhole in both renderers (the same ray\n"
    "  through every pixel centre) and prints the PSNR away from silhouettes\n"
    "  (exit 1 below --min-psnr, or when fewer than --min-fraction of the pixels,\n"
    "  default 0.5, are away from them); with --blur, renders with focal blur and\n"
    "  compares image means (--mean-tolerance REL) and card blurs (--blur-tolerance\n"
    "  Z,B: within Z standard errors of the difference plus B x predicted CoC).\n"
    "job lists (compare, sweep, corpus; docs/jobs.md): each command is a set of\n"
    "  independent jobs (compare: a scene variant; sweep: a scene; corpus: a scene\n"
    "  at a size), each rendering both renderers on one host so that every time\n"
    "  ratio is formed within a job.  --emit-jobs FILE writes one shell command a\n"
    "  line, for GNU Parallel or scripts/slurm-array.sh, and DIR/jobs/plan.json,\n"
    "  and renders nothing; a line runs its job with --job ID and writes\n"
    "  DIR/jobs/ID.json (its rows, times, host, tool versions, settings) whole or\n"
    "  not at all.  Without either option the command runs every job, then merges.\n"
    "merge: builds DIR's tables, summaries and plots from its jobs' results, as\n"
    "  the serial run writes them; refuses (exit 2, naming the jobs) a missing or\n"
    "  failed job, a result of other settings or tool versions, a corrupt file.\n"
    "report: turns compare's DIR into DIR/index.html (one self-contained page)\n"
    "  and DIR/report.md: summary, PNG previews, difference images, per-card\n"
    "  tables and gnuplot plots of measured vs predicted CoC over depth.\n"
    "\n"
    "options:\n"
    "  --out DIR              output directory (created)\n"
    "  --size WxH             image size (default 640x480; measure: the image's)\n"
    "  --spp N                samples per pixel in both renderers (default: DOF_Samples)\n"
    "  --threads N            threads for each renderer (default 2)\n"
    "  --declare Name=value   override a scene identifier in both renderers (repeatable;\n"
    "                         decimal literals only: POV-Ray misreads expressions)\n"
    "  --no-variants          render only the scene as written\n"
    "  --variant NAME         render only the named variant (repeatable)\n"
    "  --only libdof|povray   run one renderer\n"
    "  --povray PATH          the POV-Ray executable (default: povray on PATH)\n"
    "  --doftrace PATH        libdof's renderer (default: doftrace next to povcompare)\n"
    "  --libdof-args \"...\"    extra doftrace arguments, e.g. \"--sampler random\"\n"
    "  --filter F             measure: the image's pixel filter (default box):\n"
    "                         box | box:W | box+gauss:S | gauss:S | point |\n"
    "                         gaussian:S,R (truncated Gaussian, sigma S, radius R px) |\n"
    "                         gaussian:S (R = 4 S) | blackman-harris:W (over |x| <= W px) |\n"
    "                         pbrt (gaussian:0.5,1.5, pbrt-v4's default) |\n"
    "                         mitsuba (gaussian:0.5,2, Mitsuba 3's) |\n"
    "                         cycles (blackman-harris:1.5, Cycles')\n"
    "  --renderer NAME        measure: whose image it is; names the measured\n"
    "                         columns of --out's tables (default \"measured\")\n"
    "  --spp N                measure: the samples per pixel the image was rendered\n"
    "                         with (default: doftrace's EXR attribute, else unknown)\n"
    "  --report-only          measure: print the verdict but exit 0\n"
    "  -L DIR                 include directory for both renderers (repeatable),\n"
    "                         searched after the scene's own directory and before\n"
    "                         the installed PREFIX/share/libdof, then POV-Ray's\n"
    "                         /usr/share/povray-3.7/include (colors.inc, ...)\n"
    "  --tolerance A[,B]      fail (exit 1) when a libdof CoC is off by more than\n"
    "                         A px + B x predicted and |z| > 3 (compare's default:\n"
    "                         no check; measure's: 0.1,0.01, the accuracy promise)\n"
    "  --povray-tolerance A[,B]  the same for POV-Ray, around the blur its finite\n"
    "                         lens-sample pattern is expected to show (the\n"
    "                         povray_expected_coc_px column; README, POV-Ray's sampling)\n"
    "  --quiet                no progress on stderr\n"
    "\n"
    "Exit status: 0 success (and within tolerance); 1 a target is off tolerance or\n"
    "a measurement failed; 2 bad command line, bad scene or a renderer failed.\n";

int main(int argc, char **argv)
{
    if (argc < 2)
        usage_error("no command given");
    std::string c = argv[1];
    if (c == "--help" || c == "-h" || c == "help") {
        std::cout << usage_text;
        return 0;
    }
    if (c == "--version") {
        std::cout << "povcompare (libdof) " << dof_version() << std::endl;
        return 0;
    }
    for (int i = 2; i < argc; i++)
        if (!std::strcmp(argv[i], "--help")) {
            std::cout << usage_text;
            return 0;
        }
    for (const Command &cmd : commands)
        if (c == cmd.name) {
            try {
                return cmd.run(argc, argv);
            } catch (const std::exception &e) {
                std::cerr << "povcompare: " << e.what() << std::endl;
                return 2;
            }
        }
    usage_error("unknown command '" + c + "'");
}
