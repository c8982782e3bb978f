// finray: swimming fish by control-axis FFD, rendered with an Embree path tracer.
//   finray render SCENE [--frames A-B] [--size WxH] [--spp N] [--out DIR]
//                       [--format png|exr|both] [--threads N] [--seed S] [--video OUT.mp4]
//                       [--denoise] [--denoise-neighbours N] [--noise-threshold F] [--preview] [--labels]
//                       [--skip-existing | --overwrite] [--shard I/N] [--quiet]
//   finray dataset SCENE --out DIR [--count N] [render's options]
//   finray validate SCENE
//   finray info SCENE [--json]
//   finray stats SCENE [--frames A-B] [--json]
//   finray report SCENE [--out DIR]
//   finray bench deform [--vertices N] [--repeats R] [--threads N] [--json]
//   finray bench render SCENE [--frames A-B] [--size WxH] [--spp N] [--threads N] [--json]
//   finray export SCENE --obj OUT.obj [--frame N]
//   finray export SCENE --gltf OUT.glb [--frames A-B] [--keys N]
//   finray export SCENE --midlines OUT.csv [--track-format F] [--points N] [--frames A-B]
//   finray figures [--scenes DIR] [--out DIR] [--only NAME...] [--size WxH] [--spp N] [--threads N]
//   finray fish-from-photo IMAGE --length M --out FISH.glb [--head ...] [--body-shape ...] [...]
// Exit status: 0 done, 1 runtime error, 2 usage or scene error, 130 interrupted (render, dataset).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands/commands.h"
#include "app/scene/json_reader.h"

namespace finray::app {
namespace {

constexpr const char* kThreadsHelp = "Worker threads (0, the default: every core)";

// Validators that speak for finray: "must be a whole number of at least 1, not 2.5".
CLI::Validator whole_number(long min) {
  return CLI::Validator(
      [min](std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = s.empty() ? 0 : std::strtol(s.c_str(), &end, 10);
        if (s.empty() || *end != '\0' || errno == ERANGE || v < min || v > 2147483647)
          return "must be a whole number of at least " + std::to_string(min) + ", not " + s;
        return "";
      },
      "INT>=" + std::to_string(min));
}
CLI::Validator one_of(std::vector<std::string> names) {
  return CLI::Validator(
      [names](std::string& s) -> std::string {
        if (std::find(names.begin(), names.end(), s) != names.end()) return "";
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        const std::string best = nearest(s, names);
        return "must be one of " + list + ", not " + s + (best.empty() ? "" : " (did you mean " + best + "?)");
      },
      "NAME");
}
CLI::Validator number_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = s.empty() ? 0 : std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !(v >= lo && v <= hi)) {
          std::ostringstream m;
          m << "must be a number from " << lo << " to " << hi << ", not " << s;
          return m.str();
        }
        return "";
      },
      "NUMBER");
}

// "did you mean" for a mistyped subcommand or option of `app`.
std::string suggestion(const std::string& word, const std::vector<std::string>& names) {
  const std::string best = nearest(word, names);
  return best.empty() ? "" : " (did you mean " + best + "?)";
}
std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}
std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options())
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  return names;
}

// "did you mean" for a mistyped option: the words other renderers use for
// an option first (--samples for --spp), then the nearest spelling.
std::string option_suggestion(const std::string& word, const std::vector<std::string>& names) {
  static const std::pair<const char*, const char*> kOtherWords[] = {{"--samples", "--spp"},
                                                                    {"--sample", "--spp"},
                                                                    {"--samples-per-pixel", "--spp"},
                                                                    {"-s", "--spp"},
                                                                    {"--resolution", "--size"},
                                                                    {"--res", "--size"},
                                                                    {"--width", "--size"},
                                                                    {"--height", "--size"},
                                                                    {"--output", "--out"},
                                                                    {"-o", "--out"},
                                                                    {"--dir", "--out"},
                                                                    {"--frame", "--frames"},
                                                                    {"--range", "--frames"},
                                                                    {"--jobs", "--threads"},
                                                                    {"-j", "--threads"},
                                                                    {"--force", "--overwrite"},
                                                                    {"--resume", "--skip-existing"},
                                                                    {"--mp4", "--video"},
                                                                    {"--movie", "--video"}};
  for (const auto& [other, ours] : kOtherWords)
    if (word == other && std::find(names.begin(), names.end(), ours) != names.end())
      return std::string(" (did you mean ") + ours + "?)";
  return suggestion(word, names);
}

// Usage errors in one line each, naming what was wrong: CLI11's own words
// for most, finray's for a value a validator refused and for unknown
// commands and options (with the nearest as a suggestion).
int usage_error(const CLI::App& cli, const CLI::ParseError& e) {
  const CLI::App* app = &cli;
  std::string where = "finray";
  while (!app->get_subcommands().empty()) {
    app = app->get_subcommands().back();
    where += " " + app->get_name();
  }
  std::string what = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const std::vector<std::string> extra = app->remaining();
    const std::string first = extra.empty() ? "" : extra.front();
    if (app == &cli && !first.empty() && first[0] != '-')
      what = "no command \"" + first + "\"" + suggestion(first, subcommand_names(cli));
    else if (!first.empty() && first[0] == '-')
      what = "no option " + first + option_suggestion(first.substr(0, first.find('=')), option_names(*app));
    else what = "unexpected argument \"" + first + "\"";
  } else if (dynamic_cast<const CLI::RequiredError*>(&e) && what == "A subcommand is required") {
    const std::vector<std::string> commands = subcommand_names(*app), extra = app->remaining();
    std::string list;
    for (const std::string& c : commands) list += (list.empty() ? "" : "|") + c;
    what = extra.empty() || extra.front()[0] == '-'
               ? "no command given: " + where + " " + list
               : "no command \"" + extra.front() + "\"" + suggestion(extra.front(), commands);
  } else if (dynamic_cast<const CLI::RequiredError*>(&e) && what == "scene is required") {
    what = "no scene file given: " + where + " SCENE.json";
  } else if (dynamic_cast<const CLI::ValidationError*>(&e)) {
    // "--spp: must be a whole number ..." -> "--spp must be a whole number ..."
    if (const auto colon = what.find(": "); colon != std::string::npos) what.replace(colon, 2, " ");
  }
  std::cerr << where << ": " << what << "\n"
            << "Run '" << where << " --help' for the options.\n";
  return 2;
}

// Every subcommand's arguments, filled by CLI11.
struct Args {
  RenderArgs render, dataset;
  std::string validate_scene, info_scene;
  bool info_json = false;
  StatsArgs stats;
  BenchDeformArgs bench_deform;
  BenchRenderArgs bench_render;
  FiguresArgs figures;
  ExportArgs export_args;
  ReportArgs report;
  PhotoArgs photo;
  std::vector<float> eye;
  std::string head = "found", shape = "found";
  float width = 0, eye_radius = 0;
  bool no_pectorals = false;
};

CLI::App* add_photo(CLI::App& cli, Args& a) {
  CLI::App* cmd = cli.add_subcommand("fish-from-photo", "Build a rigged, textured fish from a side photograph");
  fish::PhotoOptions& o = a.photo.photo.options;
  cmd->add_option("image", a.photo.photo.image, "The side view: the fish whole, on a plain background or cut out")
      ->required();
  cmd->add_option("--length", o.length, "The fish's length in metres, snout to tail fork")
      ->required()
      ->check(number_in(1e-4, 100));
  cmd->add_option("--out", a.photo.out, "The model to write: FISH.glb (or .gltf)")->required();
  cmd->add_option("--head", a.head, "Which way the fish faces: left, right or found (default)")
      ->check(one_of({"left", "right", "found"}));
  cmd->add_option("--body-shape", a.shape,
                  "compressed, fusiform, elongate, globular, or found (default, from the side view's proportions)")
      ->check(one_of({"compressed", "fusiform", "elongate", "globular", "found"}));
  cmd->add_option("--width", a.width, "The body's greatest width over its greatest depth (default: the shape's)")
      ->check(number_in(0.05, 3));
  cmd->add_option("--mask", a.photo.photo.mask, "A mask of the photograph's size, white where the fish is");
  cmd->add_option("--top", a.photo.photo.top, "A top-view photograph, for the body's width along it");
  cmd->add_option("--eye", a.eye, "The eye's centre in the photograph: X Y pixels (default: found)")->expected(2);
  cmd->add_option("--eye-radius", a.eye_radius, "The eye's radius in pixels (default: found)")
      ->check(number_in(0.5, 1e5));
  cmd->add_flag("--no-pectorals", a.no_pectorals,
                "Add no pectoral fins (by default a pair is added: a side view rarely shows them on its outline)");
  cmd->add_flag("--drop-shadow", o.drop_shadow,
                "The background has a soft shadow of the fish on it (a catalogue photograph's): cut it away");
  cmd->add_flag("--flukes", o.flukes,
                "The tail is a pair of horizontal flukes (a dolphin's, a whale's): from the top view where given");
  cmd->add_flag("--flatfish", o.flatfish,
                "The photograph is a flatfish's eyed side from above: its fringes' bases are read from the "
                "photograph, and no pectorals are added");
  cmd->add_option("--parts", a.photo.parts,
                  "Also write PARTS.png: the photograph levelled, its background grey, each fin found in a colour "
                  "(the colours are listed with the fins)")
      ->check(CLI::Validator(
          [](std::string& s) { return s.ends_with(".png") ? std::string() : "must name a .png file, not " + s; },
          "PARTS.png"));
  return cmd;
}

// The photo options the flags gave, beyond those CLI11 wrote in place.
void finish_photo_args(Args& a) {
  fish::PhotoOptions& o = a.photo.photo.options;
  o.head = a.head == "left" ? fish::HeadSide::left : a.head == "right" ? fish::HeadSide::right : fish::HeadSide::found;
  constexpr std::pair<const char*, fish::BodyShape> shapes[] = {{"compressed", fish::BodyShape::compressed},
                                                                {"fusiform", fish::BodyShape::fusiform},
                                                                {"elongate", fish::BodyShape::elongate},
                                                                {"globular", fish::BodyShape::globular}};
  for (const auto& [name, shape] : shapes)
    if (a.shape == name) o.shape = shape;
  if (a.width > 0) o.width = a.width;
  if (a.eye.size() == 2) o.eye = Vec2f{a.eye[0], a.eye[1]};
  if (a.eye_radius > 0) o.eye_radius = a.eye_radius;
  o.add_pectorals = !a.no_pectorals;
  o.parts_picture = !a.photo.parts.empty();
}

// render, and dataset (which takes render's options).
CLI::App* add_render(CLI::App& cli, RenderArgs& a, const std::string& name, const std::string& description) {
  a.command = name;
  CLI::App* render_cmd = cli.add_subcommand(name, description);
  render_cmd->add_option("scene", a.scene, "Scene file (JSON)")->required();
  render_cmd->add_option("--frames", a.frames, "Frames to render: 12, 0-47, 0-47:2, 0,4,8 (default: all)");
  render_cmd->add_option("--size", a.size, "Image size WIDTHxHEIGHT (default: the scene's)");
  render_cmd->add_option("--spp", a.spp, "Samples per pixel (default: the scene's)")->check(whole_number(1));
  if (name == "dataset") {
    render_cmd->add_option("--out", a.out, "The dataset's folder")->required();
    render_cmd
        ->add_option("--count", a.count,
                     "Shots, each drawn from the scene's \"variations\" into DIR/shot_NNNN (default: "
                     "variations.count, else 1 shot into DIR)")
        ->check(whole_number(1));
  } else {
    render_cmd->add_option("--out", a.out, "Output folder (default: the scene's)");
    render_cmd->add_flag("--labels", a.labels,
                         "Label every frame as \"finray dataset\" does (EXR layers and frame_NNNN.labels.json)");
  }
  render_cmd->add_option("--format", a.format, "png, exr or both (default: the scene's)")
      ->check(one_of({"png", "exr", "both"}));
  render_cmd->add_option("--threads", a.threads, kThreadsHelp)->check(whole_number(0));
  render_cmd->add_option("--video", a.video, "Also encode the PNG frames to this mp4 with ffmpeg");
  render_cmd->add_flag("--denoise", a.denoise,
                       "Denoise the frames, guided by their albedo, normal and depth (EXRs keep the noisy beauty "
                       "as the layer \"noisy\")");
  render_cmd
      ->add_option("--denoise-neighbours", a.denoise_neighbours,
                   "Denoise each frame with the samples of this many frames each side, brought to it by the exact "
                   "motion of what it sees (implies --denoise; 0: alone)")
      ->check(CLI::Range(0, 8));
  render_cmd
      ->add_option("--noise-threshold", a.noise_threshold,
                   "Adaptive sampling: a pixel stops once its noise is below this fraction of its value "
                   "(e.g. 0.02; 0 turns it off; --spp stays the most a pixel takes)")
      ->check(number_in(0, 1));
  render_cmd->add_flag("--preview", a.preview,
                       "A quick look for framing a shot: its first, middle and last frames (unless --frames), 8 "
                       "samples, denoised, half size (unless --size), into the output folder's name + \"-preview\", "
                       "replacing what is there");
  render_cmd->add_option("--seed", a.seed, "Sampler seed (default: the scene's)")->check(whole_number(0));
  render_cmd->add_flag("--quiet", a.quiet, "No progress output");
  render_cmd->add_flag("--skip-existing", a.skip_existing, "Keep frames that are already complete (resume)");
  render_cmd->add_flag("--overwrite", a.overwrite, "Replace frames that are already complete");
  render_cmd->add_option("--shard", a.shard,
                         "Render every N-th frame starting at the I-th (0-based); default: from "
                         "SLURM_ARRAY_TASK_ID/_COUNT or JOB_COMPLETION_INDEX with FINRAY_SHARD_COUNT");
  render_cmd
      ->add_option("--claim-timeout", a.claim_timeout_s,
                   "Seconds after which another process' claim on a frame is stale (default 21600)")
      ->check(number_in(1e-3, 1e9));

  return render_cmd;
}

// validate, info and stats: the scene and its rig without rendering.
struct InspectCommands {
  CLI::App *validate, *info, *stats, *report;
};
InspectCommands add_inspect(CLI::App& cli, Args& a) {
  CLI::App* validate_cmd = cli.add_subcommand("validate", "Check a scene file (and rig its fish) without rendering");
  validate_cmd->add_option("scene", a.validate_scene, "Scene file (JSON)")->required();

  CLI::App* info_cmd = cli.add_subcommand("info", "Describe the fish rig as bound");
  info_cmd->add_option("scene", a.info_scene, "Scene file (JSON)")->required();
  info_cmd->add_flag("--json", a.info_json, "Print JSON");

  CLI::App* stats_cmd = cli.add_subcommand("stats", "Measure body length and stretch of the swimming fish per frame");
  stats_cmd->add_option("scene", a.stats.scene, "Scene file (JSON)")->required();
  stats_cmd->add_option("--frames", a.stats.frames, "Frames to measure (default: all)");
  stats_cmd->add_flag("--json", a.stats.json, "Print JSON");
  stats_cmd->footer(
      "The columns, per frame (L: body lengths):\n"
      "  phase         the body wave's phase, radians, accumulated (it never runs backwards)\n"
      "  body_length   the spine's length over the body, metres; change: against the rest pose\n"
      "  edge_stretch  RMS of |e'|/|e| - 1 over the mesh's edges: how much the skin stretches\n"
      "  control_edge  the largest change of a control-polygon edge's length, relative\n"
      "  tail_amp, head_amp  half the peak-to-peak sideways swing of the tail tip and the snout, L\n"
      "  wavelen       the body wave's length measured along the spine, L (the gait asks its own)\n"
      "  beat_hz, St   tail beats a second; the Strouhal number f 2A / U (- for a fish in place)\n"
      "  fin_root      metres the fins' roots moved off the body (rounding: they are carried by it)\n"
      "  fin_frac      the share of a fin's vertices its own motion moved more than 1 % of its length\n"
      "  track_error   a replayed fish (--json; the table's last line): its body's RMS distance from the tracks, L\n"
      "A school prints polarisation, nearest-neighbour distances, gaps and speeds (docs/schools.md).");

  CLI::App* report_cmd = cli.add_subcommand("report", "Write one HTML page of the shot: frames, the fish in 3D, plots");
  report_cmd->add_option("scene", a.report.scene, "Scene file (JSON)")->required();
  report_cmd->add_option("--out", a.report.out, "Folder for report.html (default: the shot's output folder)");

  return {validate_cmd, info_cmd, stats_cmd, report_cmd};
}

struct BenchCommands {
  CLI::App *deform, *render;
};
BenchCommands add_bench(CLI::App& cli, BenchDeformArgs& d, BenchRenderArgs& r) {
  CLI::App* bench_cmd = cli.add_subcommand("bench", "Benchmarks");
  bench_cmd->require_subcommand(1);
  CLI::App* bench_deform = bench_cmd->add_subcommand("deform", "Bind and deform throughput on a procedural fish");
  bench_deform->add_option("--vertices", d.vertices, "Approximate vertex count (default 1000000)")
      ->check(whole_number(1000));
  bench_deform->add_option("--repeats", d.repeats, "Timed runs, median reported (default 9)")->check(whole_number(1));
  bench_deform->add_option("--threads", d.threads, kThreadsHelp)->check(whole_number(0));
  bench_deform->add_flag("--json", d.json, "Print JSON");
  bench_deform->add_option("--write-mesh", d.write_mesh, "Also write the rest mesh as binary PLY (for peers)");

  CLI::App* bench_render = bench_cmd->add_subcommand("render", "Frame times and render throughput of a scene");
  bench_render->add_option("scene", r.scene, "Scene file (JSON)")->required();
  bench_render->add_option("--frames", r.frames, "Frames to render and time (default 0-2)");
  bench_render->add_option("--size", r.size, "Image size WIDTHxHEIGHT (default: the scene's)");
  bench_render->add_option("--spp", r.spp, "Samples per pixel (default: the scene's)")->check(whole_number(1));
  bench_render->add_option("--threads", r.threads, kThreadsHelp)->check(whole_number(0));
  bench_render->add_flag("--json", r.json, "Print JSON (with the camera, for running a peer)");

  return {bench_deform, bench_render};
}

CLI::App* add_figures(CLI::App& cli, FiguresArgs& a) {
  CLI::App* figures_cmd = cli.add_subcommand("figures", "Render the thesis' figures and a contact sheet");
  figures_cmd->add_option("--scenes", a.scenes, "Folder of figure scenes (default scenes/figures)");
  figures_cmd->add_option("--out", a.out, "Output folder (default out/figures)");
  figures_cmd->add_option("--only", a.only, "Only these figures, e.g. fig_3_6 fig_3_7");
  figures_cmd->add_option("--size", a.size, "Panel size WIDTHxHEIGHT (default: each scene's)");
  figures_cmd->add_option("--spp", a.spp, "Samples per pixel (default: each scene's)")->check(whole_number(1));
  figures_cmd->add_option("--threads", a.threads, kThreadsHelp)->check(whole_number(0));
  figures_cmd->add_flag("--quiet", a.quiet, "No progress output");

  return figures_cmd;
}

CLI::App* add_export(CLI::App& cli, ExportArgs& a) {
  CLI::App* export_cmd = cli.add_subcommand("export", "Write a frame's posed geometry for another renderer");
  export_cmd->add_option("scene", a.scene, "Scene file (JSON)")->required();
  export_cmd->add_option("--frame", a.frame, "Frame to pose (default 0)")->check(whole_number(0));
  export_cmd->add_option("--obj", a.obj, "Wavefront OBJ to write (with its .mtl beside it)");
  export_cmd->add_option("--gltf", a.gltf, "glTF 2.0 to write (.glb or .gltf): the swim as morph targets");
  export_cmd->add_option("--frames", a.frames,
                         "With --gltf: bake these frames of the shot (default: one looping swim cycle)");
  export_cmd->add_option("--keys", a.keys, "With --gltf: key poses in the cycle (default: one per frame)")
      ->check(whole_number(1));
  export_cmd->add_option("--midlines", a.midlines,
                         "CSV to write: every fish's posed midline and keypoints per frame (--frames: which)");
  export_cmd->add_option("--track-format", a.track_format, "With --midlines: keypoints, midline or trajectory")
      ->check(CLI::IsMember({"keypoints", "midline", "trajectory"}));
  export_cmd->add_option("--points", a.points, "With --midlines: points along each midline (default 11)")
      ->check(CLI::Range(3, 1000));

  return export_cmd;
}

}  // namespace
}  // namespace finray::app

int main(int argc, char** argv) {
  using namespace finray::app;
  CLI::App cli{"finray: swimming fish by control-axis FFD, rendered with an Embree path tracer"};
  cli.set_version_flag("--version", std::string("finray ") + FINRAY_VERSION);
  cli.require_subcommand(1);
  Args args;
  CLI::App* render_cmd = add_render(cli, args.render, "render", "Render a scene file to frames");
  CLI::App* dataset_cmd =
      add_render(cli, args.dataset, "dataset",
                 "Render a shot as a labelled dataset: frames, COCO annotations, MOT tracks, poses (docs/datasets.md)");
  const InspectCommands inspect = add_inspect(cli, args);
  const BenchCommands bench = add_bench(cli, args.bench_deform, args.bench_render);
  CLI::App* figures_cmd = add_figures(cli, args.figures);
  CLI::App* export_cmd = add_export(cli, args.export_args);
  CLI::App* photo_cmd = add_photo(cli, args);

  cli.footer(
      "Examples:\n"
      "  finray render scenes/underwater.json --preview      a quick look, in out/underwater-preview\n"
      "  finray render scenes/tuna_swim.json --frames 0-47:4 --spp 64 --video out/tuna.mp4\n"
      "  finray info scenes/photo/side.json                   the fish as rigged: parts, fins, axis\n"
      "  finray report scenes/tuna_swim.json                  one page: frames, the fish in 3D, plots\n"
      "  finray dataset scenes/datasets/tank.json --out out/tank   frames with masks, boxes, keypoints, motion\n"
      "  finray fish-from-photo fish.jpg --length 0.4 --out fish.glb   your own fish, for fish.model\n"
      "Exit status: 0 done; 1 a runtime error (a file could not be written, the renderer failed);\n"
      "2 a usage or scene error (the message names the option, or the file, line and column);\n"
      "130 stopped by Ctrl-C or SIGTERM (render, dataset: the frames written are complete; --skip-existing goes on).");
  // A first word that is neither an option nor a command: say so (CLI11 would say only that a command is required).
  if (argc > 1 && argv[1][0] != '-') {
    const std::vector<std::string> commands = subcommand_names(cli);
    if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
      std::cerr << "finray: no command \"" << argv[1] << "\"" << suggestion(argv[1], commands)
                << "\nRun 'finray --help' for the commands.\n";
      return 2;
    }
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_error(cli, e);
  }
  try {
    if (*render_cmd) return run_render(args.render);
    if (*dataset_cmd) return run_dataset(args.dataset);
    if (*inspect.validate) return run_validate(args.validate_scene);
    if (*inspect.info) return run_info(args.info_scene, args.info_json);
    if (*inspect.stats) return run_stats(args.stats);
    if (*inspect.report) return run_report(args.report);
    if (*bench.deform) return run_bench_deform(args.bench_deform);
    if (*bench.render) return run_bench_render(args.bench_render);
    if (*export_cmd) return run_export(args.export_args);
    if (*figures_cmd) return run_figures(args.figures);
    if (*photo_cmd) {
      finish_photo_args(args);
      return run_fish_from_photo(args.photo);
    }
  } catch (const OptionError& e) {
    std::cerr << "finray " << e.command() << ": " << e.what() << "\n"
              << "Run 'finray " << e.command() << " --help' for the options.\n";
    return 2;
  } catch (const SceneError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "finray: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
