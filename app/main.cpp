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

int main(int argc, char** argv) {
  using namespace finray::app;
  CLI::App cli{"finray: swimming fish by control-axis FFD, rendered with an Embree path tracer"};
  cli.set_version_flag("--version", std::string("finray ") + FINRAY_VERSION);
  cli.require_subcommand(1);

  RenderArgs render;
  CLI::App* render_cmd = cli.add_subcommand("render", "Render a scene file to frames");
  render_cmd->add_option("scene", render.scene, "Scene file (JSON)")->required();
  render_cmd->add_option("--frames", render.frames, "Frames to render: 12, 0-47, 0-47:2, 0,4,8 (default: all)");
  render_cmd->add_option("--size", render.size, "Image size WIDTHxHEIGHT (default: the scene's)");
  render_cmd->add_option("--spp", render.spp, "Samples per pixel (default: the scene's)")->check(CLI::PositiveNumber);
  render_cmd->add_option("--out", render.out, "Output folder (default: the scene's)");
  render_cmd->add_option("--format", render.format, "png, exr or both (default: the scene's)")
      ->check(CLI::IsMember({"png", "exr", "both"}));
  render_cmd->add_option("--threads", render.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--video", render.video, "Also encode the PNG frames to this mp4 with ffmpeg");
  render_cmd->add_flag("--denoise", render.denoise,
                       "Denoise the frames, guided by their albedo, normal and depth (EXRs keep the noisy beauty "
                       "as the layer \"noisy\")");
  render_cmd
      ->add_option("--noise-threshold", render.noise_threshold,
                   "Adaptive sampling: a pixel stops once its noise is below this fraction of its value "
                   "(e.g. 0.02; 0 turns it off; --spp stays the most a pixel takes)")
      ->check(CLI::Range(0.0, 1.0));
  render_cmd->add_flag("--preview", render.preview,
                       "A quick look for framing a shot: 8 samples, denoised, half size (unless --size), into the "
                       "output folder's name + \"-preview\", replacing what is there");
  render_cmd->add_option("--seed", render.seed, "Sampler seed (default: the scene's)")->check(CLI::NonNegativeNumber);
  render_cmd->add_flag("--quiet", render.quiet, "No progress output");
  render_cmd->add_flag("--skip-existing", render.skip_existing, "Keep frames that are already complete (resume)");
  render_cmd->add_flag("--overwrite", render.overwrite, "Replace frames that are already complete");
  render_cmd->add_option("--shard", render.shard,
                         "Render every N-th frame starting at the I-th (0-based); default: from "
                         "SLURM_ARRAY_TASK_ID/_COUNT or JOB_COMPLETION_INDEX with FINRAY_SHARD_COUNT");
  render_cmd
      ->add_option("--claim-timeout", render.claim_timeout_s,
                   "Seconds after which another process' claim on a frame is stale (default 21600)")
      ->check(CLI::PositiveNumber);

  std::string validate_scene;
  CLI::App* validate_cmd = cli.add_subcommand("validate", "Check a scene file (and rig its fish) without rendering");
  validate_cmd->add_option("scene", validate_scene, "Scene file (JSON)")->required();

  std::string info_scene;
  bool info_json = false;
  CLI::App* info_cmd = cli.add_subcommand("info", "Describe the fish rig as bound");
  info_cmd->add_option("scene", info_scene, "Scene file (JSON)")->required();
  info_cmd->add_flag("--json", info_json, "Print JSON");

  StatsArgs stats;
  CLI::App* stats_cmd = cli.add_subcommand("stats", "Measure body length and stretch of the swimming fish per frame");
  stats_cmd->add_option("scene", stats.scene, "Scene file (JSON)")->required();
  stats_cmd->add_option("--frames", stats.frames, "Frames to measure (default: all)");
  stats_cmd->add_flag("--json", stats.json, "Print JSON");

  BenchDeformArgs bench;
  CLI::App* bench_cmd = cli.add_subcommand("bench", "Benchmarks");
  bench_cmd->require_subcommand(1);
  CLI::App* bench_deform = bench_cmd->add_subcommand("deform", "Bind and deform throughput on a procedural fish");
  bench_deform->add_option("--vertices", bench.vertices, "Approximate vertex count (default 1000000)");
  bench_deform->add_option("--repeats", bench.repeats, "Timed runs, median reported (default 9)");
  bench_deform->add_option("--threads", bench.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  bench_deform->add_flag("--json", bench.json, "Print JSON");
  bench_deform->add_option("--write-mesh", bench.write_mesh, "Also write the rest mesh as binary PLY (for peers)");

  BenchRenderArgs bench_render_args;
  CLI::App* bench_render = bench_cmd->add_subcommand("render", "Frame times and render throughput of a scene");
  bench_render->add_option("scene", bench_render_args.scene, "Scene file (JSON)")->required();
  bench_render->add_option("--frames", bench_render_args.frames, "Frames to render and time (default 0-2)");
  bench_render->add_option("--size", bench_render_args.size, "Image size WIDTHxHEIGHT (default: the scene's)");
  bench_render->add_option("--spp", bench_render_args.spp, "Samples per pixel (default: the scene's)")
      ->check(CLI::PositiveNumber);
  bench_render->add_option("--threads", bench_render_args.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  bench_render->add_flag("--json", bench_render_args.json, "Print JSON (with the camera, for running a peer)");

  FiguresArgs figures;
  CLI::App* figures_cmd = cli.add_subcommand("figures", "Render the thesis' figures and a contact sheet");
  figures_cmd->add_option("--scenes", figures.scenes, "Folder of figure scenes (default scenes/figures)");
  figures_cmd->add_option("--out", figures.out, "Output folder (default out/figures)");
  figures_cmd->add_option("--only", figures.only, "Only these figures, e.g. fig_3_6 fig_3_7");
  figures_cmd->add_option("--size", figures.size, "Panel size WIDTHxHEIGHT (default: each scene's)");
  figures_cmd->add_option("--spp", figures.spp, "Samples per pixel (default: each scene's)")
      ->check(CLI::PositiveNumber);
  figures_cmd->add_option("--threads", figures.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  figures_cmd->add_flag("--quiet", figures.quiet, "No progress output");

  ExportArgs export_args;
  CLI::App* export_cmd = cli.add_subcommand("export", "Write a frame's posed geometry for another renderer");
  export_cmd->add_option("scene", export_args.scene, "Scene file (JSON)")->required();
  export_cmd->add_option("--frame", export_args.frame, "Frame to pose (default 0)");
  export_cmd->add_option("--obj", export_args.obj, "Wavefront OBJ to write (with its .mtl beside it)");
  export_cmd->add_option("--gltf", export_args.gltf, "glTF 2.0 to write (.glb or .gltf): the swim as morph targets");
  export_cmd->add_option("--frames", export_args.frames,
                         "With --gltf: bake these frames of the shot (default: one looping swim cycle)");
  export_cmd->add_option("--keys", export_args.keys, "With --gltf: key poses in the cycle (default: one per frame)")
      ->check(CLI::PositiveNumber);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*render_cmd) return run_render(render);
    if (*validate_cmd) return run_validate(validate_scene);
    if (*info_cmd) return run_info(info_scene, info_json);
    if (*stats_cmd) return run_stats(stats);
    if (*bench_deform) return run_bench_deform(bench);
    if (*bench_render) return run_bench_render(bench_render_args);
    if (*export_cmd) return run_export(export_args);
    if (*figures_cmd) return run_figures(figures);
  } catch (const SceneError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "finray: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
