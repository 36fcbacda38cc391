// SPDX-License-Identifier: GPL-3.0-or-later
/// @file streamed_grid.h
/// @brief An OpenVDB grid that is written leaf by leaf without ever being built.
///
/// A full-sheet grid built before it is written costs as much memory as the
/// data it copies: the paper of a blank A4 sheet at 0.04 mm is 1.3 GB of
/// float leaves beside the canvas. A StreamedGrid holds only its topology
/// (each leaf's origin and active mask, 76 bytes a leaf) and asks for each
/// leaf's serialized record when writeBuffers reaches it, a batch at a time,
/// made in parallel. The bytes are those that Grid<TreeT> writes for the same
/// tree (OpenVDB's own writeCompressedValues, the same node order), so any
/// OpenVDB reader, Blender's included, reads a plain grid. A record may come
/// from a cache: a leaf that did not change since the last file is copied,
/// not made again.
///
/// It is a grid only for Archive::writeGrid (the VdbStreamWriter): its tree
/// is empty; topology, statistics and copies are overridden to describe the
/// streamed leaves.
#pragma once

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace pencilvox {

/// A leaf of a streamed grid: origin (a multiple of 8) and active voxels.
struct StreamedLeaf {
  openvdb::Coord origin;
  openvdb::util::NodeMask<3> mask;
};

/// Appends a leaf record (active mask, then the values through OpenVDB's
/// compression) as LeafNode::writeBuffers writes it to a stream with these
/// compression flags and background.
template <class Value>
void append_leaf_record(std::string& out, const openvdb::util::NodeMask<3>& mask, const Value* values,
                        std::uint32_t compression, const Value& background) {
  std::ostringstream os(std::ios_base::binary);
  openvdb::io::setDataCompression(os, compression);
  openvdb::io::setGridBackgroundValuePtr(os, &background);
  mask.save(os);
  openvdb::io::writeCompressedValues(os, const_cast<Value*>(values), 512, mask, openvdb::util::NodeMask<3>(),
                                     /*toHalf=*/false);
  out += os.str();
}

template <class GridT>
class StreamedGrid final : public GridT {
 public:
  using Value = typename GridT::ValueType;
  using Tree = typename GridT::TreeType;
  using Upper = typename Tree::RootNodeType::ChildNodeType;  // InternalNode, 4096 voxels a side
  using Lower = typename Upper::ChildNodeType;               // InternalNode, 128 voxels a side
  using Mask3 = openvdb::util::NodeMask<3>;
  /// The record of a leaf for a stream with these compression flags: made
  /// into `scratch` (append_leaf_record) and returned, or kept elsewhere
  /// (a cache) and returned from there. Called concurrently.
  using MakeRecord =
      std::function<const std::string&(const StreamedLeaf& leaf, std::uint32_t compression, std::string& scratch)>;
  using Ptr = std::shared_ptr<StreamedGrid>;

  /// `leaves` in any order, each origin once, masks not empty.
  StreamedGrid(const std::string& name, openvdb::math::Transform::Ptr xform, std::vector<StreamedLeaf> leaves,
               MakeRecord make)
      : GridT(openvdb::zeroVal<Value>()),
        leaves_(std::make_shared<std::vector<StreamedLeaf>>(std::move(leaves))),
        make_(std::make_shared<MakeRecord>(std::move(make))) {
    this->setName(name);
    this->setTransform(xform);
    std::sort(leaves_->begin(), leaves_->end(),
              [](const StreamedLeaf& a, const StreamedLeaf& b) { return order(a.origin) < order(b.origin); });
  }

  // ---- what Archive::writeGrid asks of a grid ------------------------------
  void writeTopology(std::ostream& os) const override {
    const std::int32_t buffer_count = 1;  // TreeBase::writeTopology
    os.write(reinterpret_cast<const char*>(&buffer_count), sizeof(buffer_count));
    // RootNode::writeTopology: background, no tiles, the children in key order.
    os.write(reinterpret_cast<const char*>(&background_), sizeof(Value));
    openvdb::io::setGridBackgroundValuePtr(os, &background_);
    const auto& L = *leaves_;
    std::vector<std::size_t> roots;  // first leaf of each upper node
    for (std::size_t n = 0; n < L.size(); ++n)
      if (n == 0 || upper_origin(L[n].origin) != upper_origin(L[n - 1].origin)) roots.push_back(n);
    const openvdb::Index tiles = 0, children = static_cast<openvdb::Index>(roots.size());
    os.write(reinterpret_cast<const char*>(&tiles), sizeof(tiles));
    os.write(reinterpret_cast<const char*>(&children), sizeof(children));
    for (std::size_t r = 0; r < roots.size(); ++r) {
      const std::size_t end = r + 1 < roots.size() ? roots[r + 1] : L.size();
      const openvdb::Coord origin = upper_origin(L[roots[r]].origin);
      os.write(reinterpret_cast<const char*>(origin.asPointer()), 3 * sizeof(openvdb::Int32));
      write_upper(os, roots[r], end);
    }
  }

  void writeBuffers(std::ostream& os) const override {
    const std::uint32_t compression = openvdb::io::getDataCompression(os);
    constexpr std::size_t kBatch = 4096;  // leaves made at once: ~8 MB of records, parallel enough
    std::vector<std::string> scratch(kBatch);
    std::vector<const std::string*> records(kBatch);
    for (std::size_t first = 0; first < leaves_->size(); first += kBatch) {
      const std::size_t count = std::min(kBatch, leaves_->size() - first);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
          scratch[n].clear();
          records[n] = &(*make_)((*leaves_)[first + n], compression, scratch[n]);
        }
      });
      for (std::size_t n = 0; n < count; ++n) os.write(records[n]->data(), std::streamsize(records[n]->size()));
    }
  }

  openvdb::Index64 activeVoxelCount() const override {
    openvdb::Index64 count = 0;
    for (const StreamedLeaf& leaf : *leaves_) count += leaf.mask.countOn();
    return count;
  }
  openvdb::CoordBBox evalActiveVoxelBoundingBox() const override {
    openvdb::CoordBBox box;  // empty
    for (const StreamedLeaf& leaf : *leaves_) {
      // The mask's 8 words are the leaf's x slabs, a word's bytes its y rows,
      // a byte's bits its z voxels.
      std::uint64_t any = 0;
      int x0 = 8, x1 = -1;
      for (int x = 0; x < 8; ++x)
        if (const std::uint64_t w = leaf.mask.getWord<std::uint64_t>(x)) any |= w, x0 = std::min(x0, x), x1 = x;
      if (!any) continue;
      std::uint8_t zs = 0;
      int y0 = 8, y1 = -1;
      for (int y = 0; y < 8; ++y)
        if (const auto row = std::uint8_t(any >> (8 * y))) zs |= row, y0 = std::min(y0, y), y1 = y;
      const int z0 = __builtin_ctz(zs), z1 = 31 - __builtin_clz(zs);
      box.expand(leaf.origin + openvdb::Coord(x0, y0, z0));
      box.expand(leaf.origin + openvdb::Coord(x1, y1, z1));
    }
    return box;
  }
  openvdb::Coord evalActiveVoxelDim() const override { return evalActiveVoxelBoundingBox().dim(); }
  /// What the grid would take in memory as a plain tree (its leaves' share).
  openvdb::Index64 memUsage() const override {
    return openvdb::Index64(leaves_->size()) * sizeof(typename Tree::LeafNodeType);
  }
  bool empty() const override { return leaves_->empty(); }
  // The statistics are taken on a copy (Archive::writeGrid): copies stay streamed.
  openvdb::GridBase::Ptr copyGrid() override { return std::make_shared<StreamedGrid>(*this); }
  openvdb::GridBase::ConstPtr copyGrid() const override { return std::make_shared<StreamedGrid>(*this); }

 private:
  static openvdb::Coord upper_origin(const openvdb::Coord& c) { return c & ~int(Upper::DIM - 1); }
  static openvdb::Coord lower_origin(const openvdb::Coord& c) { return c & ~int(Lower::DIM - 1); }
  /// The order in which OpenVDB writes leaves: root keys lexicographic, then
  /// each internal node's children by table offset.
  static std::tuple<int, int, int, openvdb::Index, openvdb::Index> order(const openvdb::Coord& c) {
    const openvdb::Coord u = upper_origin(c);
    return {u.x(), u.y(), u.z(), Upper::coordToOffset(c), Lower::coordToOffset(c)};
  }

  /// InternalNode::writeTopology: child mask, value mask (no tiles), the
  /// tile values (all zero) compressed, then the children in offset order.
  template <class Node>
  static void write_node_masks(std::ostream& os, const typename Node::NodeMaskType& child_mask) {
    const typename Node::NodeMaskType value_mask;  // no active tiles
    child_mask.save(os);
    value_mask.save(os);
    static const std::vector<Value> zeros(Node::NUM_VALUES, openvdb::zeroVal<Value>());  // only read
    openvdb::io::writeCompressedValues(os, const_cast<Value*>(zeros.data()), Node::NUM_VALUES, value_mask, child_mask,
                                       false);
  }
  void write_upper(std::ostream& os, std::size_t begin, std::size_t end) const {
    const auto& L = *leaves_;
    typename Upper::NodeMaskType child_mask;
    std::vector<std::size_t> lowers;  // first leaf of each lower node
    for (std::size_t n = begin; n < end; ++n)
      if (n == begin || lower_origin(L[n].origin) != lower_origin(L[n - 1].origin)) {
        lowers.push_back(n);
        child_mask.setOn(Upper::coordToOffset(L[n].origin));
      }
    write_node_masks<Upper>(os, child_mask);
    for (std::size_t l = 0; l < lowers.size(); ++l) {
      const std::size_t stop = l + 1 < lowers.size() ? lowers[l + 1] : end;
      typename Lower::NodeMaskType leaf_mask;
      for (std::size_t n = lowers[l]; n < stop; ++n) leaf_mask.setOn(Lower::coordToOffset(L[n].origin));
      write_node_masks<Lower>(os, leaf_mask);
      for (std::size_t n = lowers[l]; n < stop; ++n) L[n].mask.save(os);  // LeafNode::writeTopology
    }
  }

  // Shared with copies (the statistics' copy), never changed after construction.
  std::shared_ptr<std::vector<StreamedLeaf>> leaves_;
  std::shared_ptr<MakeRecord> make_;
  Value background_ = openvdb::zeroVal<Value>();
};

}  // namespace pencilvox
