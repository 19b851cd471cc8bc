// The top-down recursion of the binned SAH builder: each node's range is cut
// into up to W children by binary splits (the candidates are in core/bvh/build/:
// object_split.h, cluster_split.h over sah_bins.h and parallel_loops.h), the
// SAH picks AABB or OBB children, and subtrees of large ranges run as tasks.
#include "core/bvh/binned_sah_builder.h"

#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <optional>

#include "core/bvh/build/build_context.h"
#include "core/bvh/build/cluster_split.h"
#include "core/bvh/build/object_split.h"
#include "core/bvh/build/split.h"

namespace hb {
namespace {

using build::BuildContext;
using build::Split;

/// A child range while a node is being filled.
struct Range {
  uint32_t begin, end;
  Box3f aabb;
  std::optional<Frame> frame;  ///< the frame the split that made it was judged in
  Box3f frame_box;             ///< with frame: the range's bounds in it
  bool kept_whole = false;     ///< a leaf the fill's cost test chose not to split
  uint32_t size() const { return end - begin; }
};

class Builder {
 public:
  Builder(std::vector<BuildPrim>& prims, const std::vector<Curve>& curves, const BuilderConfig& cfg)
      : ctx_(prims, curves, cfg), prims_(prims), cfg_(cfg) {}

  BuildTree run() {
    BuildTree tree;
    Range all{0, uint32_t(prims_.size()), ctx_.world_bounds(0, uint32_t(prims_.size())), std::nullopt, {}};
    tree.root = build(all, 0, tree);
    std::vector<Box3f>().swap(ctx_.scratch);  // freed before tree.prims is made: the build's peak
    tree.prims.resize(prims_.size());
    for (size_t i = 0; i < prims_.size(); ++i) tree.prims[i] = prims_[i].ref;
    return tree;
  }

 private:
  BuildContext ctx_;
  std::vector<BuildPrim>& prims_;
  const BuilderConfig& cfg_;

  /// Ranges at least this large build their four subtrees as parallel TBB
  /// tasks. Every random choice is keyed by its primitive range, so the tree
  /// is the serial one; only the order of BuildTree::nodes differs.
  static constexpr uint32_t kParallelRange = 4096;

  /// Moves the primitives of [begin, end) for which left(i) holds to the
  /// front, keeping the scratch boxes beside them; returns the first of the
  /// others.
  /// std::partition's swaps for bidirectional iterators, so the order (and
  /// the tree) does not depend on the standard library.
  template <class Left>
  uint32_t partition_range(uint32_t begin, uint32_t end, Left left) {
    uint32_t i = begin, j = end;
    for (;;) {
      while (i < j && left(i)) ++i;
      while (i < j && !left(j - 1)) --j;
      if (i >= j) return i;
      --j;
      std::swap(prims_[i], prims_[j]);
      std::swap(ctx_.scratch[i], ctx_.scratch[j]);
      ++i;
    }
  }

  /// The best binary split of the range among the allowed candidates.
  Split find_split(const Range& r, bool oriented) {
    const float area = r.aabb.half_area();
    auto world_box = [&](uint32_t i) -> const Box3f& { return prims_[i].box; };
    auto frame_box = [&](uint32_t i) -> const Box3f& { return ctx_.scratch[i]; };
    Split best = build::object_split(ctx_, r.begin, r.end, world_box, Split::world, cfg_.costs.aabb_node, area);
    if (!oriented) return best;
    const SahCosts& c = cfg_.costs;
    if (c.oriented_gate > 0 && best.cost <= c.oriented_gate * c.prim * area * float(r.size())) return best;
    Rng rng = ctx_.rng_for(r.begin, r.end, 1);
    if (cfg_.policy.hair_space_split) {
      Frame f = ctx_.random_hair_space(rng, r.begin, r.end);
      ctx_.loops.for_each(r.begin, r.end, [&](uint32_t i, uint32_t end) {
        ctx_.prefetch_curve(i, end);
        ctx_.scratch[i] = ctx_.bounds_in(prims_[i], f);
      });
      Split s = build::object_split(ctx_, r.begin, r.end, frame_box, Split::hair_space, cfg_.costs.obb_node, area);
      s.frame[0] = s.frame[1] = f;
      if (s.cost < best.cost) best = s;
    }
    if (cfg_.policy.orientation_clustering) {
      Split s = build::cluster_split(ctx_, r.begin, r.end, rng, area);
      if (s.cost < best.cost) best = s;
    }
    return best;
  }

  /// Splits r in two; the halves are never empty. A hair-space split reads
  /// the scratch boxes find_split left for this range; its halves, like a
  /// cluster split's, take their bounds in their frame from the split.
  std::pair<Range, Range> apply(const Range& r, const Split& s) {
    uint32_t m = r.begin;
    if (s.kind == Split::world) {
      m = partition_range(r.begin, r.end,
                          [&](uint32_t i) { return build::bin_of(s, prims_[i].box, ctx_.bins) < s.pos; });
    } else if (s.kind == Split::hair_space) {
      m = partition_range(r.begin, r.end,
                          [&](uint32_t i) { return build::bin_of(s, ctx_.scratch[i], ctx_.bins) < s.pos; });
    } else if (s.kind == Split::cluster) {
      m = partition_range(r.begin, r.end, [&](uint32_t i) {
        return build::in_second_cluster(s.frame[0].vz, s.frame[1].vz, prims_[i].dir) == 0;
      });
    }
    const bool halved = m == r.begin || m == r.end;
    if (halved) m = r.begin + r.size() / 2;  // no usable split: halve by index
    Range left{r.begin, m, ctx_.world_bounds(r.begin, m), std::nullopt, {}};
    Range right{m, r.end, ctx_.world_bounds(m, r.end), std::nullopt, {}};
    if (s.oriented()) {
      left.frame = s.frame[0];
      right.frame = s.frame[1];
      if (s.kind == Split::hair_space) {
        auto frame_box = [&](uint32_t i) -> const Box3f& { return ctx_.scratch[i]; };
        left.frame_box = ctx_.loops.union_of(left.begin, left.end, frame_box);
        right.frame_box = ctx_.loops.union_of(right.begin, right.end, frame_box);
      } else if (!halved) {
        left.frame_box = s.side_box[0];
        right.frame_box = s.side_box[1];
      } else {
        left.frame_box = ctx_.frame_bounds(left.begin, left.end, *left.frame);
        right.frame_box = ctx_.frame_bounds(right.begin, right.end, *right.frame);
      }
    }
    return {left, right};
  }

  /// Up to W children by repeated binary splits of the largest child.
  /// Past max_sah_depth the splits halve by index, always the child of most
  /// primitives, so each level divides a node's primitives about W ways and
  /// the depth (and so the traversal stack) stays bounded whatever the input.
  /// (Halving the largest-area child instead could leave one child with n / 2
  /// at every level: 32 more levels, beyond the 8-wide stack.)
  std::vector<Range> partition(const Range& r, bool oriented, unsigned depth) {
    const bool halving = depth >= cfg_.max_sah_depth;
    std::vector<Range> ranges{r};
    while (ranges.size() < cfg_.width) {
      int pick = -1;
      for (int i = 0; i < int(ranges.size()); ++i)
        if (ranges[i].size() > cfg_.fill && !ranges[i].kept_whole &&
            (pick < 0 || (halving ? ranges[i].size() > ranges[pick].size()
                                  : ranges[i].aabb.half_area() > ranges[pick].aabb.half_area())))
          pick = i;
      if (pick < 0) break;
      Range chosen = ranges[pick];
      auto [left, right] = apply(chosen, halving ? Split{} : find_split(chosen, oriented));
      if (chosen.size() <= cfg_.leaf_size && cfg_.fill_leaf_cost > 0) {
        // A leaf split in two under the same node costs one more leaf visit
        // for rays that enter both: only where its halves' boxes are smaller.
        const float k = cfg_.fill_leaf_cost;
        const float split = left.aabb.half_area() * (k + float(left.size())) +
                            right.aabb.half_area() * (k + float(right.size()));
        if (!(split < chosen.aabb.half_area() * (k + float(chosen.size())))) {
          ranges[pick].kept_whole = true;  // the same primitives, in a new order: still one leaf
          continue;
        }
      }
      ranges[pick] = left;
      ranges.insert(ranges.begin() + pick + 1, right);
    }
    return ranges;
  }

  bool all_inner(const std::vector<Range>& ranges) const {
    return ranges.size() == cfg_.width &&
           std::all_of(ranges.begin(), ranges.end(), [&](const Range& c) { return c.size() > cfg_.leaf_size; });
  }

  /// The tightest OBB among the frames we know for the range: the frame its
  /// split was judged in, its own random hair space, and the world frame.
  OrientedBox best_obb(const Range& r) const {
    OrientedBox best{Frame{}, r.aabb};
    auto consider = [&](const Frame& f, const Box3f& b) {
      if (b.half_area() < best.box.half_area()) best = {f, b};
    };
    if (r.frame) consider(*r.frame, r.frame_box);
    Rng rng = ctx_.rng_for(r.begin, r.end, 2);
    Frame f = ctx_.random_hair_space(rng, r.begin, r.end);
    consider(f, ctx_.frame_bounds(r.begin, r.end, f));
    return best;
  }

  /// The subtree of r; its inner nodes go to tree.nodes.
  BuildChild build(const Range& r, unsigned depth, BuildTree& tree) {
    BuildChild out;
    out.count = r.size();
    out.aabb = r.aabb;
    if (r.size() <= cfg_.leaf_size) {
      out.leaf = true;
      out.index = r.begin;
      return out;
    }
    const SplitPolicy& pol = cfg_.policy;
    // Inner-only OBBs: a node with a leaf child must keep AABBs, so its
    // children are chosen by world-space splits alone. A range too small for
    // W inner children (each more than a leaf) is split that way at once.
    const bool inner_only = pol.obb == ObbPlacement::inner_only;
    const bool oriented =
        pol.oriented_candidates() && !(inner_only && r.size() < cfg_.width * (size_t(cfg_.leaf_size) + 1));
    std::vector<Range> ranges = partition(r, oriented, depth);
    if (inner_only && oriented && !all_inner(ranges)) ranges = partition(r, false, depth);
    bool obb_allowed = pol.obb == ObbPlacement::anywhere || (pol.obb == ObbPlacement::inner_only && all_inner(ranges));

    BuildNode node;
    node.child_count = uint8_t(ranges.size());
    node.first = uint32_t(tree.children.grow_by(ranges.size()) - tree.children.begin());
    std::array<OrientedBox, kMaxWidth> obbs;
    if (obb_allowed) {
      // The SAH decides between AABB and OBB children for this node.
      float area = r.aabb.half_area();
      float cost_aabb = cfg_.costs.aabb_node * area, cost_obb = cfg_.costs.obb_node * area;
      for (size_t i = 0; i < ranges.size(); ++i) {
        obbs[i] = best_obb(ranges[i]);
        cost_aabb += cfg_.costs.prim * ranges[i].aabb.half_area() * float(ranges[i].size());
        cost_obb += cfg_.costs.prim * obbs[i].box.half_area() * float(ranges[i].size());
      }
      node.oriented = cost_obb < cost_aabb;
      if (node.oriented) {
        node.obbs = uint32_t(tree.obbs.grow_by(obbs.begin(), obbs.begin() + ranges.size()) - tree.obbs.begin());
      }
    }
    if (r.size() >= kParallelRange) {
      tbb::task_group tasks;
      for (size_t i = 0; i < ranges.size(); ++i)
        tasks.run([&, i] { tree.children[node.first + i] = build(ranges[i], depth + 1, tree); });
      tasks.wait();
    } else {
      for (size_t i = 0; i < ranges.size(); ++i) tree.children[node.first + i] = build(ranges[i], depth + 1, tree);
    }
    out.index = uint32_t(tree.nodes.push_back(node) - tree.nodes.begin());
    return out;
  }
};

}  // namespace

BuildTree build_binned_sah(std::vector<BuildPrim>& prims, const std::vector<Curve>& curves,
                           const BuilderConfig& config) {
  BuilderConfig cfg = config;
  cfg.leaf_size = std::clamp(cfg.leaf_size, 1u, 16u);
  cfg.width = std::clamp(cfg.width, 2u, unsigned(kMaxWidth));
  cfg.max_sah_depth = std::min(cfg.max_sah_depth, kMaxSahDepth);
  if (cfg.fill == 0 || cfg.fill > cfg.leaf_size) cfg.fill = cfg.leaf_size;
  return Builder(prims, curves, cfg).run();
}

}  // namespace hb
