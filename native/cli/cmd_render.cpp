// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox render`: a Cycles image of a document or a canvas, through
// Blender in the background and the add-on's batch entry point.
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/progress_bar.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"

extern char** environ;

namespace pencilvox::cli {

namespace {
namespace fs = std::filesystem;

struct RenderOptions {
  std::string input, output, preset = "scan", resolution, blender, paper = "white";
  std::string denoise_prefilter;
  int samples = 0, seed = 0;
  double sun_elevation = 0, sun_azimuth = 0, step_rate = 0;
  bool layers = false, no_denoise = false;
  CLI::Option *elevation_option = nullptr, *azimuth_option = nullptr, *seed_option = nullptr;
};

/// True if `program` names a Python interpreter (python, python3, python3.11...)
/// rather than a Blender binary: judged by its file name as given, because a
/// venv's bin/python is a symlink to the system's python3.
bool is_python(const std::string& program) {
  const std::string name = fs::path(program).filename().string();
  if (name.rfind("python", 0) != 0) return false;
  return name.find_first_not_of("0123456789.", 6) == std::string::npos;
}

std::string batch_script() {
  if (const char* env = std::getenv("PENCILVOX_BATCH_SCRIPT")) return env;
  return std::string(PENCILVOX_SOURCE_DIR) + "/addon/pencilvox/batch_render.py";
}

/// Runs a program, passing its output through; returns its exit status.
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (err != 0)
    throw InputError(fmt::format("cannot start '{}': {} (install Blender or set --blender / BLENDER)", args[0],
                                 std::strerror(err)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}
}  // namespace

Runner add_render_command(CLI::App& app, GlobalOptions& global) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "render a document or a .vdb canvas with Cycles (runs blender -b)");
  sub->add_option("input", opt->input, "drawing document (.json) or canvas (.vdb)")->required();
  sub->add_option("-o,--output", opt->output, "output image (.png or .exr)")->required();
  sub->add_option("--preset", opt->preset,
                  "scan (top-down, sun at 45 deg), raking (top-down, sun at 10 deg: relight with --sun-elevation and "
                  "--sun-azimuth) or desk (the sheet on a desk, perspective camera)")
      ->check(CLI::IsMember({"scan", "raking", "desk"}))
      ->capture_default_str();
  sub->add_option("--samples", opt->samples, "Cycles samples (default 8)")->check(CLI::Range(1, 65536));
  sub->add_option("--paper", opt->paper, "paper look: white, brown, washi (addon/pencilvox/core/paper_looks.json)")
      ->check(CLI::IsMember({"white", "brown", "washi"}))
      ->capture_default_str();
  opt->elevation_option = sub->add_option("--sun-elevation", opt->sun_elevation, "sun elevation, degrees (default: the preset's)")
      ->check(CLI::Range(0.01, 90.0));
  opt->azimuth_option = sub->add_option("--sun-azimuth", opt->sun_azimuth, "sun azimuth, degrees counter-clockwise from +x (default 135: upper left)");
  sub->add_option("--step-rate", opt->step_rate, "Cycles volume step rate (default: 1 to 2 from the voxels per pixel)")
      ->check(CLI::Range(0.01, 100.0));
  sub->add_flag("--layers", opt->layers,
                "compositing layers Scene / Paper / Pigment, film transparent, volume passes: a .exr output is a "
                "multilayer EXR, other formats get the composite");
  sub->add_option("--resolution", opt->resolution, "image size WxH (default: the sheet's aspect, 1 px per column up to 1600)");
  sub->add_flag("--no-denoise", opt->no_denoise,
                "do not denoise (default: OpenImageDenoise with the albedo and normal passes where the Blender has "
                "it, as 4.5 and 5.0 do; Debian's 3.4 has not and renders raw with the post-filter)");
  sub->add_option("--denoise-prefilter", opt->denoise_prefilter,
                  "OIDN prefilter of the albedo / normal passes: ACCURATE (default), FAST or NONE")
      ->check(CLI::IsMember({"ACCURATE", "FAST", "NONE"}));
  opt->seed_option = sub->add_option("--seed", opt->seed, "Cycles sampling seed (default 0)");
  sub->add_option("--blender", opt->blender,
                  "Blender to render with: a Blender binary (run as BLENDER -b --python batch_render.py -- ...), or a "
                  "Python interpreter whose environment has the bpy module, e.g. .venvs/bpy-4.5/bin/python (run as "
                  "PYTHON batch_render.py ...; recognised by its name python, python3, python3.11...); default: "
                  "$BLENDER, else blender on PATH");
  return [opt, &global] {
    check_output_path(opt->output);
    if (!opt->resolution.empty()) parse_size("--resolution", opt->resolution);
    const auto start = std::chrono::steady_clock::now();
    std::string vdb = opt->input;
    std::string temporary;
    if (fs::path(opt->input).extension() != ".vdb") {
      const Document doc = parse_document(read_text_file(opt->input));
      Drawing drawing = [&] {
        ProgressBar bar(global.quiet);
        return draw_document(doc, bar, global.max_memory_bytes());
      }();
      temporary = (fs::temp_directory_path() / fmt::format("pencilvox-render-{}.vdb", ::getpid())).string();
      write_drawing_vdb(drawing, temporary);
      vdb = temporary;
    } else {
      read_drawing_vdb(vdb);  // a bad file fails here, with its reason, not in Blender
    }
    const char* env_blender = std::getenv("BLENDER");
    const std::string blender = !opt->blender.empty() ? opt->blender : env_blender ? env_blender : "blender";
    std::vector<std::string> args;
    if (is_python(blender))
      args = {blender, batch_script()};
    else
      args = {blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", batch_script(), "--"};
    args.insert(args.end(), {"--vdb", vdb, "-o", opt->output, "--preset", opt->preset});
    args.insert(args.end(), {"--paper", opt->paper});
    if (opt->samples > 0) args.insert(args.end(), {"--samples", std::to_string(opt->samples)});
    if (opt->elevation_option->count() > 0) args.insert(args.end(), {"--sun-elevation", fmt::format("{}", opt->sun_elevation)});
    if (opt->azimuth_option->count() > 0) args.insert(args.end(), {"--sun-azimuth", fmt::format("{}", opt->sun_azimuth)});
    if (opt->step_rate > 0) args.insert(args.end(), {"--step-rate", fmt::format("{}", opt->step_rate)});
    if (opt->layers) args.push_back("--layers");
    if (opt->no_denoise) args.push_back("--no-denoise");
    if (!opt->denoise_prefilter.empty()) args.insert(args.end(), {"--denoise-prefilter", opt->denoise_prefilter});
    if (opt->seed_option->count() > 0) args.insert(args.end(), {"--seed", std::to_string(opt->seed)});
    if (!opt->resolution.empty()) args.insert(args.end(), {"--resolution", opt->resolution});
    const int status = run(args);
    std::error_code ec;
    if (!temporary.empty()) fs::remove(temporary, ec);
    if (status == 2) throw InputError("Blender refused the input (exit status 2): see pencilvox-render's message above");
    if (status != 0)
      throw std::runtime_error(fmt::format("Blender failed (exit status {}); see its output above", status));
    if (!global.quiet) std::printf("%s: rendered in %.1f s\n", opt->output.c_str(), seconds_since(start));
  };
}

}  // namespace pencilvox::cli
