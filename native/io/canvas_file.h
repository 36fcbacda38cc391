// SPDX-License-Identifier: GPL-3.0-or-later
/// @file canvas_file.h
/// @brief Drawings as OpenVDB files (docs/FILE_FORMAT.md). The only place
/// that knows OpenVDB: the core stays free of it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/drawing.h"

namespace pencilvox {

inline constexpr const char* kVdbFormat = "pencilvox.vdb/3";
inline constexpr int kVdbFormatVersion = 3;  ///< files of format 1 .. this are read

/// Writes the grids a renderer needs (compressed) and the metadata, with the
/// document that made the canvas, atomically. Format 3 keeps no solver
/// state beside them: the document is the canvas, exactly (docs/FILE_FORMAT.md).
void write_drawing_vdb(const Drawing& drawing, const std::string& path);

/// Writes only the pigment grids (pigment, pigment_k, pigment_s) with the
/// same metadata and `pencilvox_layer` = "pigment": a small file an
/// interactive session rewrites after each stroke while the paper file,
/// written once, stays (ARCHITECTURE 7).
void write_pigment_vdb(const Drawing& drawing, const std::string& path);

/// write_pigment_vdb for an interactive session, which rewrites the file
/// after every stroke: it keeps what it made of each pigment tile (the
/// file's bytes of its leaves) and makes again only the tiles that changed
/// since, so a stroke costs the same on any sheet. Kept: about the pigment
/// file's size in memory. One writer per canvas; given another canvas it
/// starts over.
class PigmentFileWriter {
 public:
  explicit PigmentFileWriter(bool keep_records = true);
  ~PigmentFileWriter();
  PigmentFileWriter(const PigmentFileWriter&) = delete;
  PigmentFileWriter& operator=(const PigmentFileWriter&) = delete;
  void write(const Drawing& drawing, const std::string& path);
  struct Records;

 private:
  std::unique_ptr<Records> records_;
};

/// How exactly read_drawing_vdb must give the canvas of a format 2 or 3
/// file, which stores the paper (and, format 3, the pigment) at render
/// precision (io/render_paper.h).
enum class CanvasPrecision {
  Exact,   ///< the canvas as drawn (draw --from): the paper regenerated from
           ///< the document and, format 3, its operations drawn again; both
           ///< checked against the stored grids
  Render,  ///< the stored grids, the paper as pulp (talc 0): the same
           ///< occupancy classes, heights and ODA, occupancy within 1/512,
           ///< no pigment medium (format 3); for previews, renders, info
};

/// Reads a drawing back (format 1 files always exactly). Throws InputError naming the
/// file and the problem: not a VDB file, truncated, a newer format, a missing
/// grid, a grid of the wrong type, voxels outside the canvas or values out
/// of range, or a canvas needing more than `max_bytes` (checked before it
/// is allocated: the sizes come from the file's metadata; for an exact read
/// of format 3, the estimate of drawing the document again). `progress`
/// follows (and may cancel) drawing the document again.
Drawing read_drawing_vdb(const std::string& path, std::size_t max_bytes = kDefaultMaxMemoryBytes,
                         CanvasPrecision precision = CanvasPrecision::Exact,
                         ProgressSink& progress = null_progress());

/// The document a canvas file holds and, parsed, the one an exact read draws
/// again (format 3; none where the voxels are read): from the metadata only.
struct StoredDocument {
  Json document;
  std::optional<Document> drawn_again;
};
StoredDocument read_drawing_document(const std::string& path);

/// Checks a canvas file as cheaply as it can be checked without its voxels:
/// the file's structure (io/vdb_archive.h), its metadata (format, shape,
/// document) and that every grid is there with its type. Throws InputError
/// as read_drawing_vdb does; a file it passes may still fail that deeper
/// read (values out of range, voxels outside the canvas).
void check_drawing_vdb(const std::string& path);

struct GridSummary {
  std::string name, type;
  std::uint64_t active_voxels = 0;
};

/// The grids of a file, without reading their voxels.
std::vector<GridSummary> list_grids(const std::string& path);

/// Bytes of one 8^3 leaf of a float and of a Vec3s grid as OpenVDB counts
/// them (memUsage): what the memory estimate's kVdb*LeafBytes stand for.
std::pair<std::size_t, std::size_t> vdb_leaf_bytes();

}  // namespace pencilvox
