// finray: swimming fish by control-axis FFD, rendered with an Embree path tracer.
//   finray render SCENE [--frames A-B] [--size WxH] [--spp N] [--out DIR]
//                       [--format png|exr|both] [--threads N] [--seed S] [--video OUT.mp4]
//                       [--skip-existing | --overwrite] [--shard I/N] [--quiet]
//   finray validate SCENE
//   finray info SCENE [--json]
//   finray stats SCENE [--frames A-B] [--json]
//   finray bench deform [--vertices N] [--repeats R] [--threads N] [--json]
//   finray bench render SCENE [--frames A-B] [--size WxH] [--spp N] [--threads N] [--json]
//   finray export SCENE --obj OUT.obj [--frame N]
//   finray export SCENE --gltf OUT.glb [--frames A-B] [--keys N]
//   finray figures [--scenes DIR] [--out DIR] [--only NAME...] [--size WxH] [--spp N] [--threads N]
// Exit status: 0 done, 1 runtime error, 2 usage or scene error.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "app/commands.h"
#include "app/json_reader.h"

namespace finray::app {
namespace {

// Every subcommand's arguments, filled by CLI11.
struct Args {
  RenderArgs render;
  std::string validate_scene, info_scene;
  bool info_json = false;
  StatsArgs stats;
  BenchDeformArgs bench_deform;
  BenchRenderArgs bench_render;
  FiguresArgs figures;
  ExportArgs export_args;
};

CLI::App* add_render(CLI::App& cli, RenderArgs& a) {
  CLI::App* render_cmd = cli.add_subcommand("render", "Render a scene file to frames");
  render_cmd->add_option("scene", a.scene, "Scene file (JSON)")->required();
  render_cmd->add_option("--frames", a.frames, "Frames to render: 12, 0-47, 0-47:2, 0,4,8 (default: all)");
  render_cmd->add_option("--size", a.size, "Image size WIDTHxHEIGHT (default: the scene's)");
  render_cmd->add_option("--spp", a.spp, "Samples per pixel (default: the scene's)")->check(CLI::PositiveNumber);
  render_cmd->add_option("--out", a.out, "Output folder (default: the scene's)");
  render_cmd->add_option("--format", a.format, "png, exr or both (default: the scene's)")
      ->check(CLI::IsMember({"png", "exr", "both"}));
  render_cmd->add_option("--threads", a.threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--video", a.video, "Also encode the PNG frames to this mp4 with ffmpeg");
  render_cmd->add_flag("--denoise", a.denoise,
                       "Denoise the frames, guided by their albedo, normal and depth (EXRs keep the noisy beauty "
                       "as the layer \"noisy\")");
  render_cmd
      ->add_option("--noise-threshold", a.noise_threshold,
                   "Adaptive sampling: a pixel stops once its noise is below this fraction of its value "
                   "(e.g. 0.02; 0 turns it off; --spp stays the most a pixel takes)")
      ->check(CLI::Range(0.0, 1.0));
  render_cmd->add_flag("--preview", a.preview,
                       "A quick look for framing a shot: 8 samples, denoised, half size (unless --size), into the "
                       "output folder's name + \"-preview\", replacing what is there");
  render_cmd->add_option("--seed", a.seed, "Sampler seed (default: the scene's)")->check(CLI::NonNegativeNumber);
  render_cmd->add_flag("--quiet", a.quiet, "No progress output");
  render_cmd->add_flag("--skip-existing", a.skip_existing, "Keep frames that are already complete (resume)");
  render_cmd->add_flag("--overwrite", a.overwrite, "Replace frames that are already complete");
  render_cmd->add_option("--shard", a.shard,
                         "Render every N-th frame starting at the I-th (0-based); default: from "
                         "SLURM_ARRAY_TASK_ID/_COUNT or JOB_COMPLETION_INDEX with FINRAY_SHARD_COUNT");
  render_cmd
      ->add_option("--claim-timeout", a.claim_timeout_s,
                   "Seconds after which another process' claim on a frame is stale (default 21600)")
      ->check(CLI::PositiveNumber);

  return render_cmd;
}

// validate, info and stats: the scene and its rig without rendering.
struct InspectCommands {
  CLI::App *validate, *info, *stats;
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

  return {validate_cmd, info_cmd, stats_cmd};
}

struct BenchCommands {
  CLI::App *deform, *render;
};
BenchCommands add_bench(CLI::App& cli, BenchDeformArgs& d, BenchRenderArgs& r) {
  CLI::App* bench_cmd = cli.add_subcommand("bench", "Benchmarks");
  bench_cmd->require_subcommand(1);
  CLI::App* bench_deform = bench_cmd->add_subcommand("deform", "Bind and deform throughput on a procedural fish");
  bench_deform->add_option("--vertices", d.vertices, "Approximate vertex count (default 1000000)");
  bench_deform->add_option("--repeats", d.repeats, "Timed runs, median reported (default 9)");
  bench_deform->add_option("--threads", d.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  bench_deform->add_flag("--json", d.json, "Print JSON");
  bench_deform->add_option("--write-mesh", d.write_mesh, "Also write the rest mesh as binary PLY (for peers)");

  CLI::App* bench_render = bench_cmd->add_subcommand("render", "Frame times and render throughput of a scene");
  bench_render->add_option("scene", r.scene, "Scene file (JSON)")->required();
  bench_render->add_option("--frames", r.frames, "Frames to render and time (default 0-2)");
  bench_render->add_option("--size", r.size, "Image size WIDTHxHEIGHT (default: the scene's)");
  bench_render->add_option("--spp", r.spp, "Samples per pixel (default: the scene's)")->check(CLI::PositiveNumber);
  bench_render->add_option("--threads", r.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  bench_render->add_flag("--json", r.json, "Print JSON (with the camera, for running a peer)");

  return {bench_deform, bench_render};
}

CLI::App* add_figures(CLI::App& cli, FiguresArgs& a) {
  CLI::App* figures_cmd = cli.add_subcommand("figures", "Render the thesis' figures and a contact sheet");
  figures_cmd->add_option("--scenes", a.scenes, "Folder of figure scenes (default scenes/figures)");
  figures_cmd->add_option("--out", a.out, "Output folder (default out/figures)");
  figures_cmd->add_option("--only", a.only, "Only these figures, e.g. fig_3_6 fig_3_7");
  figures_cmd->add_option("--size", a.size, "Panel size WIDTHxHEIGHT (default: each scene's)");
  figures_cmd->add_option("--spp", a.spp, "Samples per pixel (default: each scene's)")->check(CLI::PositiveNumber);
  figures_cmd->add_option("--threads", a.threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  figures_cmd->add_flag("--quiet", a.quiet, "No progress output");

  return figures_cmd;
}

CLI::App* add_export(CLI::App& cli, ExportArgs& a) {
  CLI::App* export_cmd = cli.add_subcommand("export", "Write a frame's posed geometry for another renderer");
  export_cmd->add_option("scene", a.scene, "Scene file (JSON)")->required();
  export_cmd->add_option("--frame", a.frame, "Frame to pose (default 0)");
  export_cmd->add_option("--obj", a.obj, "Wavefront OBJ to write (with its .mtl beside it)");
  export_cmd->add_option("--gltf", a.gltf, "glTF 2.0 to write (.glb or .gltf): the swim as morph targets");
  export_cmd->add_option("--frames", a.frames,
                         "With --gltf: bake these frames of the shot (default: one looping swim cycle)");
  export_cmd->add_option("--keys", a.keys, "With --gltf: key poses in the cycle (default: one per frame)")
      ->check(CLI::PositiveNumber);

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
  CLI::App* render_cmd = add_render(cli, args.render);
  const InspectCommands inspect = add_inspect(cli, args);
  const BenchCommands bench = add_bench(cli, args.bench_deform, args.bench_render);
  CLI::App* figures_cmd = add_figures(cli, args.figures);
  CLI::App* export_cmd = add_export(cli, args.export_args);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*render_cmd) return run_render(args.render);
    if (*inspect.validate) return run_validate(args.validate_scene);
    if (*inspect.info) return run_info(args.info_scene, args.info_json);
    if (*inspect.stats) return run_stats(args.stats);
    if (*bench.deform) return run_bench_deform(args.bench_deform);
    if (*bench.render) return run_bench_render(args.bench_render);
    if (*export_cmd) return run_export(args.export_args);
    if (*figures_cmd) return run_figures(args.figures);
  } catch (const SceneError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "finray: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
