// SPDX-License-Identifier: GPL-3.0-or-later
// pencilvox: the command-line tool. Exit codes: 0 success, 2 bad input or
// usage, 1 failure inside; one line on stderr says what went wrong.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <map>
#include <memory>
#include <new>

#include "cli/commands.h"
#include "core/error.h"

// The version is the CMake project's (top-level CMakeLists.txt project()).
#ifndef PENCILVOX_VERSION
#error "PENCILVOX_VERSION is not defined: build with the project's CMake"
#endif

int main(int argc, char** argv) {
  using namespace pencilvox;
  CLI::App app{"Pencilvox: colored pencil drawing on a voxel model of paper"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pencilvox " PENCILVOX_VERSION);
  cli::GlobalOptions global;
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024));
  app.add_option("--max-memory", global.max_memory_gib, "refuse canvases needing more than this many GiB")
      ->check(CLI::PositiveNumber);
  app.add_flag("-q,--quiet", global.quiet, "no progress bar");

  std::map<CLI::App*, cli::Runner> runners;
  auto add = [&](cli::Runner (*adder)(CLI::App&, cli::GlobalOptions&)) {
    const std::size_t before = app.get_subcommands({}).size();
    cli::Runner run = adder(app, global);
    runners[app.get_subcommands({})[before]] = std::move(run);
  };
  add(cli::add_paper_command);
  add(cli::add_draw_command);
  add(cli::add_info_command);
  add(cli::add_oda_command);
  add(cli::add_preview_command);
  add(cli::add_render_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pencilvox: %s (see pencilvox --help)\n", e.what());
    return 2;
  }

  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) run();
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "pencilvox: %s\n", e.what());
    return 2;
  } catch (const Cancelled&) {
    std::fprintf(stderr, "pencilvox: cancelled; nothing was written\n");
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "pencilvox: out of memory; try a smaller canvas or fewer threads\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pencilvox: internal error: %s\n", e.what());
    return 1;
  }
}
