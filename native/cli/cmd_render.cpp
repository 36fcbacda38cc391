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
#include <deque>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/memory_guard.h"
#include "cli/progress_bar.h"
#include "cli/table_options.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/render_options.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"

extern char** environ;

namespace pencilvox::cli {

namespace {
namespace fs = std::filesystem;

struct RenderOptions {
  std::string input, output, blender;
  std::deque<TableOption> table;  ///< every option of data/render_options.json, passed on as given
};

/// True if `program` names a Python interpreter (python, python3, python3.11...)
/// rather than a Blender binary: judged by its file name as given, because a
/// venv's bin/python is a symlink to the system's python3.
bool is_python(const std::string& program) {
  const std::string name = fs::path(program).filename().string();
  if (name.rfind("python", 0) != 0) return false;
  return name.find_first_not_of("0123456789.", 6) == std::string::npos;
}

/// Where the add-on's batch entry point lies beside this executable: an
/// installed Pencilvox has it in <prefix>/share/pencilvox/addon/pencilvox/
/// (cmake --install), and the build tree stages the same layout next to the
/// CLI's folder (native/cli/CMakeLists.txt).
fs::path installed_batch_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path().parent_path() / "share" / "pencilvox" / "addon" / "pencilvox" / "batch_render.py";
}

std::string batch_script() {
  if (const char* env = std::getenv("PENCILVOX_BATCH_SCRIPT")) {
    if (!fs::is_regular_file(env))
      throw InputError(fmt::format("PENCILVOX_BATCH_SCRIPT: no such file: {}", env));
    return env;
  }
  const fs::path installed = installed_batch_script();
  if (!installed.empty() && fs::is_regular_file(installed)) return installed.string();
  throw InputError(fmt::format("cannot find the add-on's batch_render.py (looked in {}): install Pencilvox with "
                               "cmake --install, or set PENCILVOX_BATCH_SCRIPT to the add-on's batch_render.py",
                               installed.empty() ? "<unknown executable folder>" : installed.string()));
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
  // Every Cycles option is the batch script's (data/render_options.json):
  // declared from the table, checked here, passed on as given.
  for (const auto& o : render_options_table().options) add_table_option(sub, opt->table, o.name);
  sub->add_option("--blender", opt->blender,
                  "Blender to render with: a Blender binary (run as BLENDER -b --python batch_render.py -- ...), or a "
                  "Python interpreter whose environment has the bpy module, e.g. .venvs/bpy-4.5/bin/python (run as "
                  "PYTHON batch_render.py ...; recognised by its name python, python3, python3.11...); default: "
                  "$BLENDER, else blender on PATH");
  return [opt, &global] {
    check_output_path(opt->output);
    const std::string script = batch_script();  // before any drawing: a missing add-on fails fast
    const auto start = std::chrono::steady_clock::now();
    std::string vdb = opt->input;
    std::string temporary;
    if (fs::path(opt->input).extension() != ".vdb") {
      const Document doc = parse_document(read_text_file(opt->input));
      guard_memory(doc, MemoryJob{}, global);  // the drawing and its file; Blender's own memory is Blender's
      Drawing drawing = [&] {
        ProgressBar bar(global.quiet);
        return draw_document(doc, bar, global.max_memory_bytes());
      }();
      temporary = (fs::temp_directory_path() / fmt::format("pencilvox-render-{}.vdb", ::getpid())).string();
      write_drawing_vdb(drawing, temporary);
      vdb = temporary;
    } else {
      // A bad file fails here, with its reason, not in Blender; the cheap
      // check reads no voxels (Blender reads them next).
      check_drawing_vdb(vdb);
    }
    const char* env_blender = std::getenv("BLENDER");
    const std::string blender = !opt->blender.empty() ? opt->blender : env_blender ? env_blender : "blender";
    std::vector<std::string> args;
    if (is_python(blender))
      args = {blender, script};
    else
      args = {blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", script, "--"};
    args.insert(args.end(), {"--vdb", vdb, "-o", opt->output});
    const std::vector<std::string> forwarded = forwarded_arguments(opt->table);
    args.insert(args.end(), forwarded.begin(), forwarded.end());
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
