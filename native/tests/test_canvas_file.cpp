// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/paper_params.h"
#include "core/memory_estimate.h"
#include "io/canvas_file.h"
#include "tests/paper_fixture.h"

using namespace pencilvox;
namespace fs = std::filesystem;

namespace {

class CanvasFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pencilvox-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string error_of(const std::string& path) {
  try {
    read_drawing_vdb(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Drawing drawing_with_pigment() {
  Drawing d = make_paper(pencilvox::testing::small_paper_document(4));
  d.canvas.add_pigment(10, 20, 5, {0.25f, {0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}, 0.2f, 0.125f});
  d.canvas.add_pigment(255, 191, 9, {0.5f, {1.f, 2.f, 3.f}, {0.f, 0.f, 1.f}, 0.f, 0.25f});  // above the paper: grows in z
  d.canvas.rebuild_height();
  return d;
}

std::string source_data(const std::string& name) { return std::string(PENCILVOX_SOURCE_DIR) + "/native/tests/data/" + name; }

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A drawing made by its document: strokes of a water-soluble and a dry pencil.
Drawing drawn() { return draw_document(parse_document(text_of(source_data("format1_sheet.json")))); }

}  // namespace

namespace {
/// Copies a file with voxel (0, 0, 0) of its float grid `name` set to
/// `value`: a value no canvas can hold (the canvas keeps densities in [0, 1]).
void set_voxel_in_file(const std::string& from, const std::string& to, const std::string& name, float value) {
  openvdb::initialize();
  openvdb::io::File in(from);
  in.open(false);
  const openvdb::MetaMap::Ptr meta = in.getMetadata();
  const openvdb::GridPtrVecPtr grids = in.getGrids();
  in.close();
  for (const auto& g : *grids)
    if (g->getName() == name) openvdb::gridPtrCast<openvdb::FloatGrid>(g)->tree().setValue(openvdb::Coord(0, 0, 0), value);
  openvdb::io::File out(to);
  out.write(*grids, *meta);
  out.close();
}

/// `optics`: compare K and S too; without, only where the pigment lies and
/// how much (a pencil's optics may change between versions, its strokes not).
void expect_same_canvas(const Canvas& a, const Canvas& b, bool optics = true) {
  ASSERT_EQ(a.size_x(), b.size_x());
  ASSERT_EQ(a.size_y(), b.size_y());
  ASSERT_EQ(a.size_z(), b.size_z());
  ASSERT_EQ(a.packed_paper_bytes(), b.packed_paper_bytes());
  EXPECT_EQ(std::memcmp(a.packed_paper(), b.packed_paper(), a.packed_paper_bytes()), 0);
  EXPECT_EQ(std::memcmp(a.height_data(), b.height_data(), std::size_t(a.size_x()) * a.size_y() * 2), 0);
  std::size_t voxels = 0, differ = 0;
  a.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& p) {
    const PigmentVoxel q = b.pigment(i, j, k);
    ++voxels;
    const bool same_optics = !optics || (p.k == q.k && p.s == q.s);
    if (!(p.amount == q.amount && same_optics && p.soluble == q.soluble && p.binder == q.binder)) ++differ;
  });
  EXPECT_GT(voxels, 0u);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(a.total_pigment(), b.total_pigment());
}
}  // namespace

// Format 3 stores the grids a renderer needs, the paper at render precision,
// and the document: an exact read draws the document again (the voxels of
// drawing it in one go, the solver's medium included); a render read gives
// the stored pigment exactly, without the medium.
TEST_F(CanvasFile, AnExactReadIsTheDocumentDrawnAgainAndARenderReadTheStoredGrids) {
  const Drawing d = drawn();
  write_drawing_vdb(d, path("a.vdb"));
  const Drawing r = read_drawing_vdb(path("a.vdb"));
  expect_same_canvas(d.canvas, r.canvas);
  EXPECT_EQ(r.document, d.document);
  EXPECT_EQ(r.applied_operations, d.applied_operations);
  std::size_t soluble = 0;
  d.canvas.for_each_pigment([&](int, int, int, const PigmentVoxel& p) { soluble += p.soluble > 0.f; });
  EXPECT_GT(soluble, 0u);  // the medium was there to be drawn again

  const Drawing shown = read_drawing_vdb(path("a.vdb"), kDefaultMaxMemoryBytes, CanvasPrecision::Render);
  std::size_t voxels = 0, differ = 0;
  d.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& p) {
    const PigmentVoxel q = shown.canvas.pigment(i, j, k);
    ++voxels;
    differ += !(p.amount == q.amount && p.k == q.k && p.s == q.s && q.soluble == 0.f && q.binder == 0.f);
  });
  EXPECT_GT(voxels, 0u);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(shown.canvas.total_pigment(), d.canvas.total_pigment());
  EXPECT_EQ(std::memcmp(shown.canvas.height_data(), d.canvas.height_data(), std::size_t(d.canvas.size_x()) * d.canvas.size_y() * 2), 0);

  // And once more: what was read writes the same file.
  write_drawing_vdb(r, path("b.vdb"));
  expect_same_canvas(d.canvas, read_drawing_vdb(path("b.vdb")).canvas);
}

// The document is the canvas: pigment a file holds that its document does
// not make (set by hand here) is shown by renderers and not continued.
TEST_F(CanvasFile, PigmentItsDocumentDoesNotMakeIsNotContinued) {
  Drawing d = drawing_with_pigment();
  write_drawing_vdb(d, path("a.vdb"));
  EXPECT_EQ(read_drawing_vdb(path("a.vdb")).canvas.total_pigment(), 0.0);
  const Drawing shown = read_drawing_vdb(path("a.vdb"), kDefaultMaxMemoryBytes, CanvasPrecision::Render);
  EXPECT_EQ(shown.canvas.pigment(10, 20, 5).amount, 0.25f);
  EXPECT_TRUE(shown.canvas.pigment(255, 191, 9).k == (Rgb{1.f, 2.f, 3.f}));
}

// Drawing the document again is refused beforehand, by its estimate, when it
// would pass the limit, and named as such.
TEST_F(CanvasFile, DrawingAgainOverTheLimitIsRefusedBeforehand) {
  const Drawing d = drawn();
  write_drawing_vdb(d, path("a.vdb"));
  const std::size_t canvas = Canvas::estimate_bytes(d.canvas.shape());
  try {
    read_drawing_vdb(path("a.vdb"), canvas + 1);
    FAIL() << "read within " << canvas + 1 << " bytes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("drawing its document again needs"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(read_drawing_vdb(path("a.vdb"), canvas + 1, CanvasPrecision::Render));
}

TEST_F(CanvasFile, ListsEveryGridWithItsType) {
  write_drawing_vdb(drawn(), path("a.vdb"));
  std::map<std::string, std::string> types;
  for (const auto& g : list_grids(path("a.vdb"))) types[g.name] = g.type;
  // Format 3: the render grids only; the solver's medium is the document's.
  EXPECT_EQ(types.size(), 4u);
  EXPECT_EQ(types["paper"], "float");
  EXPECT_EQ(types["pigment"], "float");
  EXPECT_EQ(types["pigment_k"], "vec3s");
  EXPECT_EQ(types["pigment_s"], "vec3s");
  const StoredDocument stored = read_drawing_document(path("a.vdb"));
  EXPECT_TRUE(stored.drawn_again);
  EXPECT_EQ(stored.document["operations"].size(), 5u);
}

// A file of format 2 (exact pigment and medium beside the render-precision
// paper), drawn from format1_sheet.json by the build before format 3 and kept
// in native/tests/data, still opens exactly: to the voxels of drawing its
// document now, medium and optics included.
TEST_F(CanvasFile, Format2FilesStillOpenToTheVoxelsOfTheirDocument) {
  const Drawing old = read_drawing_vdb(source_data("format2_sheet.vdb"));
  EXPECT_FALSE(read_drawing_document(source_data("format2_sheet.vdb")).drawn_again);
  const Drawing now = drawn();
  EXPECT_EQ(old.applied_operations, now.applied_operations);
  expect_same_canvas(now.canvas, old.canvas);
  write_drawing_vdb(old, path("v3.vdb"));
  expect_same_canvas(now.canvas, read_drawing_vdb(path("v3.vdb")).canvas);
}

// A file of format 1 (every grid at full precision, with density), drawn by
// the build before format 2 and kept in native/tests/data, still opens: to
// the voxels of drawing its document now, except the optics of its sRGB
// pencils, which scatter 16 per unit amount since, not 4 (native/core/optics.h).
TEST_F(CanvasFile, Format1FilesStillOpenToTheVoxelsOfTheirDocument) {
  const Drawing old = read_drawing_vdb(source_data("format1_sheet.vdb"));
  const Drawing now = drawn();
  EXPECT_EQ(old.applied_operations, now.applied_operations);
  expect_same_canvas(now.canvas, old.canvas, /*optics=*/false);
  // Render precision changes nothing for a format 1 file; written again (as
  // format 3), it continues as its document draws now.
  expect_same_canvas(old.canvas, read_drawing_vdb(source_data("format1_sheet.vdb"), kDefaultMaxMemoryBytes,
                                                  CanvasPrecision::Render).canvas);
  write_drawing_vdb(old, path("v3.vdb"));
  expect_same_canvas(now.canvas, read_drawing_vdb(path("v3.vdb")).canvas);
}

// Render precision: the stored paper in steps of 1/256, pulp only, with the
// same solid voxels (so heights) as the exact canvas.
TEST_F(CanvasFile, RenderPrecisionKeepsHeightsAndOccupancyWithinHalfAStep) {
  const Drawing d = drawn();
  write_drawing_vdb(d, path("a.vdb"));
  const Drawing r = read_drawing_vdb(path("a.vdb"), kDefaultMaxMemoryBytes, CanvasPrecision::Render);
  const Canvas &a = d.canvas, &b = r.canvas;
  EXPECT_EQ(std::memcmp(a.height_data(), b.height_data(), std::size_t(a.size_x()) * a.size_y() * 2), 0);
  double worst = 0;
  std::size_t rounded = 0, classes_differ = 0;
  for (int i = 0; i < a.size_x(); ++i)
    for (int j = 0; j < a.size_y(); ++j)
      for (int k = 0; k < a.paper_depth(); ++k) {
        EXPECT_EQ(b.talc(i, j, k), 0.f);
        const double diff = std::abs(double(a.pulp(i, j, k) + a.talc(i, j, k)) - b.pulp(i, j, k));
        worst = std::max(worst, diff);
        rounded += diff > 0;
        classes_differ += a.solid(i, j, k) != b.solid(i, j, k);
      }
  EXPECT_EQ(classes_differ, 0u);
  EXPECT_GT(rounded, 0u);  // it is not the exact paper
  EXPECT_LE(worst, 1.0 / 256 + 1e-6);  // half a step, or a whole one where the class would flip
}

// Format 2 files hold exact pigment beside the paper, which an exact read
// regenerates from the document: a file whose stored paper is not what the
// document makes (a changed generator, or a damaged document) cannot be
// continued exactly, and says so; renderers still read it.
TEST_F(CanvasFile, AFormat2FileWhosePaperItsDocumentDoesNotMakeIsRefusedExactly) {
  openvdb::initialize();
  openvdb::io::File in(source_data("format2_sheet.vdb"));
  in.open(false);
  const openvdb::MetaMap::Ptr meta = in.getMetadata();
  const openvdb::GridPtrVecPtr grids = in.getGrids();
  in.close();
  Json doc = Json::parse(meta->metaValue<std::string>("pencilvox_document"));
  doc["seed"] = doc.value("seed", 1) + 1;
  meta->removeMeta("pencilvox_document");
  meta->insertMeta("pencilvox_document", openvdb::StringMetadata(doc.dump()));
  openvdb::io::File out(path("other-seed.vdb"));
  out.write(*grids, *meta);
  out.close();
  EXPECT_NE(error_of(path("other-seed.vdb")).find("the paper this version makes from the file's document differs"),
            std::string::npos)
      << error_of(path("other-seed.vdb"));
  EXPECT_NO_THROW(read_drawing_vdb(path("other-seed.vdb"), kDefaultMaxMemoryBytes, CanvasPrecision::Render));
}

TEST_F(CanvasFile, WritesAtomicallyAndKeepsThePreviousFileOnFailure) {
  write_drawing_vdb(drawing_with_pigment(), path("a.vdb"));
  const auto before = fs::file_size(path("a.vdb"));
  EXPECT_THROW(write_drawing_vdb(drawing_with_pigment(), path("missing/a.vdb")), InputError);
  EXPECT_EQ(fs::file_size(path("a.vdb")), before);
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST_F(CanvasFile, BadFilesAreRefusedWithTheirReason) {
  EXPECT_EQ(error_of(path("none.vdb")), path("none.vdb") + ": no such file");
  std::ofstream(path("text.vdb")) << "hello";
  EXPECT_NE(error_of(path("text.vdb")).find("not a readable OpenVDB file"), std::string::npos);
  EXPECT_NE(error_of(dir_.string()).find("is a folder"), std::string::npos);

  write_drawing_vdb(drawing_with_pigment(), path("a.vdb"));
  const auto size = fs::file_size(path("a.vdb"));
  for (double share : {0.02, 0.5, 0.98}) {
    fs::copy_file(path("a.vdb"), path("cut.vdb"), fs::copy_options::overwrite_existing);
    fs::resize_file(path("cut.vdb"), static_cast<std::uintmax_t>(size * share));
    const std::string e = error_of(path("cut.vdb"));
    EXPECT_EQ(e.rfind(path("cut.vdb") + ": ", 0), 0u) << share << ": " << e;
  }
}

// `pencilvox render` checks a .vdb before Blender reads it, without reading
// the canvas itself (it once loaded the whole canvas just to check it).
TEST_F(CanvasFile, TheCheapCheckReadsNoVoxels) {
  write_drawing_vdb(drawing_with_pigment(), path("a.vdb"));
  EXPECT_NO_THROW(check_drawing_vdb(path("a.vdb")));
  // A voxel out of range passes the check (no voxel is read) and fails the read.
  set_voxel_in_file(path("a.vdb"), path("bad-voxel.vdb"), "paper", 2.f);
  EXPECT_NO_THROW(check_drawing_vdb(path("bad-voxel.vdb")));
  EXPECT_NE(error_of(path("bad-voxel.vdb")).find("outside [0, 1]"), std::string::npos);
  // What the check can see, it refuses as the read does.
  auto check_error = [](const std::string& p) {
    try {
      check_drawing_vdb(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(check_error(path("none.vdb")), path("none.vdb") + ": no such file");
  std::ofstream(path("text.vdb")) << "hello";
  EXPECT_NE(check_error(path("text.vdb")).find("not a readable OpenVDB file"), std::string::npos);
  fs::copy_file(path("a.vdb"), path("cut.vdb"));
  fs::resize_file(path("cut.vdb"), fs::file_size(path("a.vdb")) / 2);
  EXPECT_EQ(check_error(path("cut.vdb")).rfind(path("cut.vdb") + ": ", 0), 0u);
}

// The smallest voxel the document allows (data/paper_presets.json) is one
// OpenVDB's transform takes; a smaller one (a canvas from an older file) is
// refused naming the voxel size, not with OpenVDB's "Non-zero scale values".
TEST_F(CanvasFile, SmallestDocumentVoxelWritesAndSmallerIsRefusedByName) {
  const double min_mm = paper_field(paper_fields().sheet, "voxel_size_mm").min;
  EXPECT_DOUBLE_EQ(min_mm, 0.015);
  Drawing d = make_paper(pencilvox::testing::small_paper_document(
      2, R"("size": [16, 12], "depth": 2, "voxel_size_mm": 0.015)"));
  write_drawing_vdb(d, path("min.vdb"));
  write_pigment_vdb(d, path("min-pigment.vdb"));
  EXPECT_FLOAT_EQ(read_drawing_vdb(path("min.vdb")).canvas.shape().voxel_size_mm, 0.015f);

  CanvasShape shape = d.canvas.shape();
  shape.voxel_size_mm = 0.0144f;
  Drawing small{d.document, 0, Canvas(shape)};
  try {
    write_drawing_vdb(small, path("small.vdb"));
    FAIL() << "a 0.0144 mm voxel was written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("paper.voxel_size_mm: a voxel of 0.0144 mm is smaller than OpenVDB "
                                         "can store (at least 0.01442 mm)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(path("small.vdb")));
}

namespace pencilvox {
namespace {
// The memory estimate counts the export's leaves with sizes of its own (the
// core knows no OpenVDB): they must stay OpenVDB's, give or take the
// allocator's overhead.
TEST(VdbLeafSizes, AreTheMemoryEstimates) {
  const auto [f, v] = vdb_leaf_bytes();
  EXPECT_GE(kVdbFloatLeafBytes, f);
  EXPECT_LE(kVdbFloatLeafBytes, f + 256);
  EXPECT_GE(kVdbVec3LeafBytes, v);
  EXPECT_LE(kVdbVec3LeafBytes, v + 256);
}
}  // namespace
}  // namespace pencilvox

namespace {
/// A file's bytes but its header's UUID (io::Archive::writeHeader: magic 8,
/// versions 12, grid offsets flag 1, then 36 characters), random per file.
std::string bytes_but_uuid(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.size() > 57) s.replace(21, 36, 36, '-');
  return s;
}
}  // namespace

// An interactive session rewrites the pigment file after every stroke with a
// PigmentFileWriter, which makes again only the tiles that changed: each of
// its files must be the file written whole, byte for byte, whatever changed
// (a voxel added, a tile's window grown down and up, a new tile, a voxel
// emptied, another canvas given to the same writer).
TEST_F(CanvasFile, ASessionsPigmentFilesAreThoseWrittenWhole) {
  Drawing d = drawing_with_pigment();
  PigmentFileWriter writer;
  auto same = [&](const Drawing& drawing) {
    writer.write(drawing, path("session.vdb"));
    write_pigment_vdb(drawing, path("whole.vdb"));
    return bytes_but_uuid(path("session.vdb")) == bytes_but_uuid(path("whole.vdb"));
  };
  EXPECT_TRUE(same(d));
  d.canvas.add_pigment(11, 20, 5, {0.125f, {0.5f, 0.5f, 0.5f}, {0.25f, 0.25f, 0.25f}, 0.f, 0.f});
  EXPECT_TRUE(same(d));
  d.canvas.add_pigment(10, 21, 0, {0.25f, {0.1f, 0.1f, 0.1f}, {0.1f, 0.1f, 0.1f}, 0.f, 0.f});   // window grows down
  d.canvas.add_pigment(10, 21, 17, {0.25f, {0.1f, 0.1f, 0.1f}, {0.1f, 0.1f, 0.1f}, 0.f, 0.f});  // and up: new leaves
  EXPECT_TRUE(same(d));
  d.canvas.add_pigment(130, 70, 4, {0.5f, {1.f, 1.f, 1.f}, {1.f, 1.f, 1.f}, 0.f, 0.f});  // a new tile
  EXPECT_TRUE(same(d));
  d.canvas.set_pigment(10, 20, 5, PigmentVoxel{});  // a voxel emptied
  EXPECT_TRUE(same(d));
  Drawing other = drawing_with_pigment();  // same tiles, versions, place: another canvas
  EXPECT_TRUE(same(other));
  EXPECT_TRUE(same(d));
}
