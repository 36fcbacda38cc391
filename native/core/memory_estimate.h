// SPDX-License-Identifier: GPL-3.0-or-later
/// @file memory_estimate.h
/// @brief The peak memory a drawing job will need, from its document alone,
/// so that a job too big for the limit or for the machine is refused before
/// any work starts (ARCHITECTURE 9, docs/PERFORMANCE.md "Memory estimate").
///
/// The estimate follows the job's phases, which run one after the other:
/// the paper is generated (the canvas' dense paper plus the generator's
/// primitives), the operations draw (pigment tiles where their footprints
/// reach, plus each operation's scratch buffers), the canvas is exported
/// (the file's grids are built beside the canvas) and a preview may be
/// rendered. Memory freed by one phase stays in the process (the allocator
/// keeps it), so the peak is the canvas plus the largest of the phases'
/// own needs. The pigment part depends on how high pigment stacks (every
/// tile spans the canvas' whole height, and the canvas grows in z when a
/// deposit reaches its top): that is predicted from how many strokes cover
/// the most-covered part of the sheet, a fit to measured runs. The core
/// knows no file format: the export part counts OpenVDB's leaves with the
/// sizes in kVdb*, which pencilvox_io_tests checks against OpenVDB.
#pragma once

#include <cstddef>
#include <string>

#include "core/canvas.h"

namespace pencilvox {
struct Document;  // core/document.h: the estimate reads a parsed document, no JSON
}

namespace pencilvox {

/// Bytes of OpenVDB's nodes as the export builds them (8^3 leaves), each
/// with its heap buffer and the allocator's overhead. Checked against
/// OpenVDB's own memUsage() in native/tests/test_canvas_file.cpp.
inline constexpr std::size_t kVdbFloatLeafBytes = 2048 + 160;
inline constexpr std::size_t kVdbVec3LeafBytes = 6144 + 160;

/// What a job does besides drawing the document's operations.
struct MemoryJob {
  bool make_paper = true;        ///< false: the operations continue `existing`
  const Canvas* existing = nullptr;  ///< the canvas continued (its memory is already in use)
  bool export_canvas = true;     ///< writes the whole canvas file
  bool export_pigment = false;   ///< writes the pigment-only file (render grids)
  bool preview = false;          ///< renders the native preview
  int preview_width = 0, preview_height = 0;  ///< 0: one pixel per column
};

/// The peak, broken down; all in bytes. peak() = process + paper + pigment
/// + the largest of the phases' own needs (temporaries, export, preview).
struct MemoryEstimate {
  std::size_t process = 0;      ///< already in use when the job starts (given by the caller)
  std::size_t paper = 0;        ///< pulp, talc, height field, tile table
  std::size_t pigment = 0;      ///< pigment tiles at the predicted final height
  std::size_t temporaries = 0;  ///< largest of: paper generator, one operation's scratch
  std::size_t export_bytes = 0; ///< the file's grids and buffers while writing
  std::size_t preview = 0;      ///< the preview image and its strips
  std::size_t tiles = 0;        ///< pigment tiles the operations touch
  int size_z = 0;               ///< predicted canvas height after the operations
  double max_load = 0;          ///< weighted strokes over the most-covered cell
  /// The largest of the phases' own needs.
  std::size_t phase_peak() const;
  std::size_t peak() const { return process + paper + pigment + phase_peak(); }
  /// What the job adds to the process: peak() - process.
  std::size_t job() const { return peak() - process; }
};

/// The estimate for `doc` under `job`; `process_bytes` is what the process
/// holds already (its resident size), counted in the peak. Cheap: it walks
/// the operations' geometry at tile and 4-column resolution, touching no voxel.
MemoryEstimate estimate_memory(const Document& doc, const MemoryJob& job = {}, std::size_t process_bytes = 0);

/// Limits a job is held to. `max_bytes` caps peak() (a job of a process
/// made for it: the CLI) or job() (`limit_is_for_job`: the add-on's bake in
/// Blender, whose own memory is not the bake's); `available_bytes`, if not
/// 0, the memory the machine has free, caps job(). `limit_name` says the
/// limit as the user sets it ("--max-memory"), `advice` what to do.
struct MemoryLimits {
  std::size_t max_bytes = 0;
  bool limit_is_for_job = false;
  std::size_t available_bytes = 0;
  std::string limit_name = "--max-memory";
  std::string advice = "use a larger voxel size, a smaller sheet, or raise --max-memory";
};

/// Throws InputError, one line with the estimate, its parts and the limit it
/// passes, when the job passes a limit.
void refuse_over_limits(const MemoryEstimate& estimate, const MemoryLimits& limits);

/// "23.1 GiB at its peak (paper 1.9, pigment 14.2, export 6.4)": the peak
/// and its parts, for messages.
std::string describe(const MemoryEstimate& estimate);

/// "16 GiB", "20.3 GiB", "2.3 MiB": a size for messages.
std::string short_bytes(std::size_t bytes);

}  // namespace pencilvox
