#include "core/bvh/binned_sah_builder.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cstddef>
#include <numbers>
#include <optional>

#include "core/math/random.h"

namespace hb {

std::vector<BuildPrim> make_build_prims(const std::vector<Curve>& curves, std::span<const SegmentRef> refs) {
  std::vector<BuildPrim> prims(refs.size());
  tbb::parallel_for(size_t(0), refs.size(), [&](size_t i) {
    BuildPrim& p = prims[i];
    p.ref = refs[i];
    const Curve& c = curves[refs[i].curve()];
    p.box = segment_bounds_in(c, refs[i], Frame{});
    Vec3f d = dominant_direction(segment_curve(c, refs[i]));
    float len = length(d);
    p.dir = (len > 0.0f && std::isfinite(len)) ? d / len : Vec3f{0, 0, 1};
  });
  return prims;
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr unsigned kMaxBins = 32;

/// A binary split of prims[begin, end) found by one of the candidates.
struct Split {
  enum Kind { none, world, hair_space, cluster } kind = none;
  float cost = kInf;       ///< full SAH of the split: node term + children term
  int axis = 0, pos = 0;   ///< object splits: left iff bin(centroid[axis]) < pos
  Box3f centroids;         ///< object splits: centroid bounds the bins span
  Frame frame[2];          ///< hair space: frame[0] for both; cluster: one per side
  Box3f side_box[2];       ///< cluster: each side's bounds in its frame
  bool oriented() const { return kind == hair_space || kind == cluster; }
};

/// Per-axis SAH bins of an object split: the first `count` bins' bounds and
/// primitive counts. A bin's bounds are two rows of four floats (x, y, z and a
/// lane the SSE binning fills with anything), so one SSE min and one max
/// extend it; they grow as Box3f::extend's, bit for bit.
struct Bins {
  unsigned count;
  alignas(16) float lo[3][kMaxBins][4];
  alignas(16) float hi[3][kMaxBins][4];
  uint32_t n[3][kMaxBins];

  explicit Bins(unsigned c) : count(c) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (int axis = 0; axis < 3; ++axis)
      for (unsigned k = 0; k < count; ++k) {
        std::fill_n(lo[axis][k], 4, inf);
        std::fill_n(hi[axis][k], 4, -inf);
        n[axis][k] = 0;
      }
  }
  Box3f box(int axis, unsigned k) const {
    const float *l = lo[axis][k], *h = hi[axis][k];
    return {{l[0], l[1], l[2]}, {h[0], h[1], h[2]}};
  }
  /// Adds b to bin k of the axis (the scalar reference of the SSE binning).
  void add(int axis, int k, const Box3f& b) {
    float *l = lo[axis][k], *h = hi[axis][k];
    for (int c = 0; c < 3; ++c) {
      l[c] = std::min(l[c], b.lower[c]);
      h[c] = std::max(h[c], b.upper[c]);
    }
    ++n[axis][k];
  }
  void merge(const Bins& o) {
    for (int axis = 0; axis < 3; ++axis)
      for (unsigned k = 0; k < count; ++k) {
        for (int c = 0; c < 3; ++c) {
          lo[axis][k][c] = std::min(lo[axis][k][c], o.lo[axis][k][c]);
          hi[axis][k][c] = std::max(hi[axis][k][c], o.hi[axis][k][c]);
        }
        n[axis][k] += o.n[axis][k];
      }
  }
};

/// A child range while a node is being filled.
struct Range {
  uint32_t begin, end;
  Box3f aabb;
  std::optional<Frame> frame;  ///< the frame the split that made it was judged in
  Box3f frame_box;             ///< with frame: the range's bounds in it
  uint32_t size() const { return end - begin; }
};

class Builder {
 public:
  Builder(std::vector<BuildPrim>& prims, const std::vector<Curve>& curves, const BuilderConfig& cfg)
      : prims_(prims), curves_(curves), cfg_(cfg) {
    scratch_.resize(prims.size());
    bins_ = std::clamp(cfg.bins, 2u, kMaxBins);
  }

  BuildTree run() {
    BuildTree tree;
    Range all{0, uint32_t(prims_.size()), world_bounds(0, uint32_t(prims_.size())), std::nullopt, {}};
    tree.root = build(all, 0, tree);
    tree.prims.resize(prims_.size());
    for (size_t i = 0; i < prims_.size(); ++i) tree.prims[i] = prims_[i].ref;
    return tree;
  }

 private:
  std::vector<BuildPrim>& prims_;
  const std::vector<Curve>& curves_;
  const BuilderConfig& cfg_;
  std::vector<Box3f> scratch_;  ///< per-primitive boxes in a candidate frame
  unsigned bins_;

  /// Ranges at least this large build their four subtrees as parallel TBB
  /// tasks. Every random choice is keyed by its primitive range, so the tree
  /// is the serial one; only the order of BuildTree::nodes differs.
  static constexpr uint32_t kParallelRange = 4096;
  /// Ranges of cfg_.parallel_split primitives or more are also split in
  /// parallel: their loops over the primitives (bounds, bins, cluster seeds)
  /// run as TBB reductions in chunks of up to kGrain. Near the root a split
  /// reads every primitive and the subtree tasks have not begun, so it would
  /// otherwise run on one thread. Every reduction is exact (min and max of
  /// boxes, counts, an argmin with ties to the lower index), so the result is
  /// the serial loop's bit for bit however TBB chunks and joins it.
  static constexpr uint32_t kGrain = 2048;

  /// body(b, e, acc) folds primitives [b, e) into acc; join(x, y) merges two
  /// partial results of adjacent ranges, x before y.
  template <class T, class Body, class Join>
  T reduce(uint32_t begin, uint32_t end, T init, Body body, Join join) const {
    if (end - begin < cfg_.parallel_split) {
      body(begin, end, init);
      return init;
    }
    return tbb::parallel_reduce(
        tbb::blocked_range<uint32_t>(begin, end, grain(begin, end)), init,
        [&](const tbb::blocked_range<uint32_t>& r, T acc) {
          body(r.begin(), r.end(), acc);
          return acc;
        },
        join);
  }
  /// kGrain, or less for ranges a test made parallel at a few hundred
  /// primitives, so that they too are cut into many chunks.
  static uint32_t grain(uint32_t begin, uint32_t end) { return std::clamp((end - begin) / 16, 1u, kGrain); }
  static Box3f joined(Box3f x, const Box3f& y) {
    x.extend(y);
    return x;
  }
  /// The union of box_of(i) over [begin, end).
  template <class BoxOf>
  Box3f union_of(uint32_t begin, uint32_t end, BoxOf box_of) const {
    return reduce(
        begin, end, Box3f{},
        [&](uint32_t b, uint32_t e, Box3f& acc) {
          for (uint32_t i = b; i < e; ++i) acc.extend(box_of(i));
        },
        joined);
  }
  /// body(i) for each i of [begin, end), in parallel for large ranges.
  template <class Body>
  void for_each(uint32_t begin, uint32_t end, Body body) const {
    if (end - begin < cfg_.parallel_split) {
      for (uint32_t i = begin; i < end; ++i) body(i, end);
      return;
    }
    tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, grain(begin, end)),
                      [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t i = r.begin(); i < r.end(); ++i) body(i, r.end());
    });
  }

  /// A primitive's padded bounds in a frame, from its curve.
  Box3f bounds_in(const BuildPrim& p, const Frame& f) const {
    return segment_bounds_in(curves_[p.ref.curve()], p.ref, f);
  }
  /// Asks for the curve of primitive i + kAhead: loops over a range read the
  /// curves in primitive order, which is spatial, not the curve array's order,
  /// and a model larger than the cache would otherwise wait on each.
  static constexpr uint32_t kAhead = 16;
  void prefetch_curve(uint32_t i, uint32_t end) const {
    if (i + kAhead < end) {
      const char* c = reinterpret_cast<const char*>(&curves_[prims_[i + kAhead].ref.curve()]);
      __builtin_prefetch(c);
      __builtin_prefetch(c + sizeof(Curve) - 1);  // a curve may straddle two cache lines
    }
  }
  Box3f world_bounds(uint32_t begin, uint32_t end) const {
    return union_of(begin, end, [&](uint32_t i) -> const Box3f& { return prims_[i].box; });
  }
  Box3f frame_bounds(uint32_t begin, uint32_t end, const Frame& f) const {
    return reduce(
        begin, end, Box3f{},
        [&](uint32_t b, uint32_t e, Box3f& acc) {
          for (uint32_t i = b; i < e; ++i) {
            prefetch_curve(i, e);
            acc.extend(bounds_in(prims_[i], f));
          }
        },
        joined);
  }
  Rng rng_for(uint32_t begin, uint32_t end, uint64_t salt) const {
    return Rng(mix64(cfg_.seed ^ mix64((uint64_t(begin) << 32) | end)), salt);
  }
  /// Hair space of a random primitive of the range: its dominant direction,
  /// randomly rotated about it.
  Frame random_hair_space(Rng& rng, uint32_t begin, uint32_t end) const {
    const BuildPrim& p = prims_[begin + rng.below(end - begin)];
    float angle = rng.uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
    return Frame::from_z(p.dir).rotated_about_z(std::cos(angle), std::sin(angle));
  }

  int bin_of(const Split& s, const Box3f& box) const {
    float c = box.center()[s.axis];
    float lo = s.centroids.lower[s.axis], ext = s.centroids.upper[s.axis] - lo;
    int b = int((c - lo) * (float(bins_) * 0.99999f / ext));
    return std::clamp(b, 0, int(bins_) - 1);
  }

  /// Adds box_of(i) for i in [b, e) to the bin of its centroid on every live
  /// axis (centroids within cb, scale[axis] bins per unit); the scalar
  /// reference, or bin_boxes_sse where cfg_.simd_bins asks for it.
  template <class BoxOf>
  void bin_boxes(uint32_t b, uint32_t e, BoxOf box_of, const Box3f& cb, const float* scale, const bool* live,
                 Bins& acc) const {
    const int last_bin = int(bins_) - 1;
#if defined(__SSE4_1__)
    if (cfg_.simd_bins) {
      bin_boxes_sse(b, e, box_of, cb, scale, acc);
      return;
    }
#endif
    for (uint32_t i = b; i < e; ++i) {
      const Box3f box = box_of(i);
      const Vec3f c = box.center();
      for (int axis = 0; axis < 3; ++axis) {
        if (!live[axis]) continue;
        acc.add(axis, std::clamp(int((c[axis] - cb.lower[axis]) * scale[axis]), 0, last_bin), box);
      }
    }
  }
#if defined(__SSE4_1__)
  // Its loads take lower.xyz from the box's first 16 bytes and upper.xyz from bytes 8 … 24.
  static_assert(sizeof(Box3f) == 24 && offsetof(Box3f, upper) == 12);
  /// bin_boxes with SSE: one min and one max per bin and axis, the same bits.
  /// It also fills bin 0 of a dead axis, which object_split's sweep never reads.
  template <class BoxOf>
  void bin_boxes_sse(uint32_t b, uint32_t e, BoxOf box_of, const Box3f& cb, const float* scale, Bins& acc) const {
    const int last_bin = int(bins_) - 1;
    const __m128 origin = _mm_setr_ps(cb.lower.x, cb.lower.y, cb.lower.z, 0.0f);
    const __m128 per_unit = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
    const __m128i top = _mm_set1_epi32(last_bin);
    for (uint32_t i = b; i < e; ++i) {
      const Box3f& box = box_of(i);
      const __m128 lo = _mm_loadu_ps(&box.lower.x);  // lower x y z, upper x
      const __m128 t = _mm_loadu_ps(&box.lower.z);   // lower z, upper x y z
      const __m128 hi = _mm_shuffle_ps(t, t, _MM_SHUFFLE(3, 3, 2, 1));
      const __m128 c = _mm_mul_ps(_mm_add_ps(lo, hi), _mm_set1_ps(0.5f));  // Box3f::center
      // int() truncates as cvttps does; out of range both give INT_MIN, clamped to bin 0.
      __m128i k = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(c, origin), per_unit));
      k = _mm_min_epi32(_mm_max_epi32(k, _mm_setzero_si128()), top);
      alignas(16) int bin[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(bin), k);
      for (int axis = 0; axis < 3; ++axis) {
        // _mm_min_ps(new, old) is new < old ? new : old, std::min(old, new)'s
        // choice even for NaN and signed zeros; likewise max.
        float *l = acc.lo[axis][bin[axis]], *h = acc.hi[axis][bin[axis]];
        _mm_store_ps(l, _mm_min_ps(lo, _mm_load_ps(l)));
        _mm_store_ps(h, _mm_max_ps(hi, _mm_load_ps(h)));
        ++acc.n[axis][bin[axis]];
      }
    }
  }
#endif

  /// Binned object split over boxes[begin, end) (world boxes or scratch_).
  template <class BoxOf>
  Split object_split(uint32_t begin, uint32_t end, BoxOf box_of, Split::Kind kind, float node_cost,
                     float parent_area) const {
    Split best;
    best.kind = kind;
    const Box3f cb = reduce(
        begin, end, Box3f{},
        [&](uint32_t b, uint32_t e, Box3f& acc) {
          for (uint32_t i = b; i < e; ++i) acc.extend(box_of(i).center());
        },
        joined);
    best.centroids = cb;
    // One pass bins every axis (the boxes are read once, not once per axis);
    // the bin of a box is bin_of's, so apply() partitions by the same bins.
    float scale[3];
    bool live[3];
    for (int axis = 0; axis < 3; ++axis) {
      float ext = cb.upper[axis] - cb.lower[axis];
      live[axis] = ext > 0.0f;
      scale[axis] = live[axis] ? float(bins_) * 0.99999f / ext : 0.0f;
    }
    if (!live[0] && !live[1] && !live[2]) {
      best.kind = Split::none;
      return best;
    }
    const Bins bins = reduce(
        begin, end, Bins(bins_),
        [&](uint32_t b, uint32_t e, Bins& acc) { bin_boxes(b, e, box_of, cb, scale, live, acc); },
        [](Bins x, const Bins& y) {
          x.merge(y);
          return x;
        });
    const auto& bin_n = bins.n;
    for (int axis = 0; axis < 3; ++axis) {
      if (!live[axis]) continue;
      // Sweep: right_cost[k] = A(bins k..B−1) · N(bins k..B−1).
      std::array<float, kMaxBins> right_cost{};
      Box3f acc;
      uint32_t n = 0;
      for (int k = int(bins_) - 1; k > 0; --k) {
        acc.extend(bins.box(axis, k));
        n += bin_n[axis][k];
        right_cost[k] = acc.half_area() * float(n);
      }
      acc = Box3f{};
      n = 0;
      for (unsigned k = 1; k < bins_; ++k) {
        acc.extend(bins.box(axis, unsigned(k - 1)));
        n += bin_n[axis][k - 1];
        if (n == 0 || n == end - begin) continue;
        float cost = node_cost * parent_area + cfg_.costs.prim * (acc.half_area() * float(n) + right_cost[k]);
        if (cost < best.cost) {
          best.cost = cost;
          best.axis = axis;
          best.pos = int(k);
        }
      }
    }
    if (best.cost == kInf) best.kind = Split::none;
    return best;
  }

  /// Moves the primitives of [begin, end) for which left(i) holds to the
  /// front, keeping scratch_ beside them; returns the first of the others.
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
      std::swap(scratch_[i], scratch_[j]);
      ++i;
    }
  }

  /// Similar-orientation clustering (Woop et al. 2014): a random primitive and
  /// the one most misaligned with it seed two clusters; every primitive joins
  /// the seed it is more aligned with. Cost from each cluster's bounds in its
  /// seed's hair space.
  Split cluster_split(uint32_t begin, uint32_t end, Rng& rng, float parent_area) const {
    Split s;
    const Vec3f da = prims_[begin + rng.below(end - begin)].dir;
    // The first primitive most misaligned with da: (|cos|, index), least.
    struct Worst {
      float a = kInf;
      uint32_t i = 0;
    };
    const Worst worst = reduce(
        begin, end, Worst{kInf, begin},
        [&](uint32_t b, uint32_t e, Worst& acc) {
          for (uint32_t i = b; i < e; ++i) {
            float a = std::abs(dot(da, prims_[i].dir));
            if (a < acc.a) acc = {a, i};
          }
        },
        [](const Worst& x, const Worst& y) { return y.a < x.a ? y : x; });
    const Vec3f db = prims_[worst.i].dir;
    s.frame[0] = Frame::from_z(da);
    s.frame[1] = Frame::from_z(db);
    struct Sides {
      Box3f box[2];
      uint32_t n[2] = {0, 0};
    };
    const Sides sides = reduce(
        begin, end, Sides{},
        [&](uint32_t b, uint32_t e, Sides& acc) {
          for (uint32_t i = b; i < e; ++i) {
            int side = in_second_cluster(da, db, prims_[i].dir);
            prefetch_curve(i, e);
            acc.box[side].extend(bounds_in(prims_[i], s.frame[side]));
            ++acc.n[side];
          }
        },
        [](Sides x, const Sides& y) {
          for (int k = 0; k < 2; ++k) {
            x.box[k].extend(y.box[k]);
            x.n[k] += y.n[k];
          }
          return x;
        });
    if (sides.n[0] == 0 || sides.n[1] == 0) return s;
    s.kind = Split::cluster;
    s.side_box[0] = sides.box[0];
    s.side_box[1] = sides.box[1];
    s.cost = cfg_.costs.obb_node * parent_area +
             cfg_.costs.prim * (sides.box[0].half_area() * float(sides.n[0]) +
                                sides.box[1].half_area() * float(sides.n[1]));
    return s;
  }
  static int in_second_cluster(Vec3f da, Vec3f db, Vec3f d) {
    return std::abs(dot(db, d)) > std::abs(dot(da, d)) ? 1 : 0;
  }

  /// The best binary split of the range among the allowed candidates.
  Split find_split(const Range& r, bool oriented) {
    const float area = r.aabb.half_area();
    Split best = object_split(r.begin, r.end, [&](uint32_t i) -> const Box3f& { return prims_[i].box; }, Split::world,
                              cfg_.costs.aabb_node, area);
    if (!oriented) return best;
    Rng rng = rng_for(r.begin, r.end, 1);
    if (cfg_.policy.hair_space_split) {
      Frame f = random_hair_space(rng, r.begin, r.end);
      for_each(r.begin, r.end, [&](uint32_t i, uint32_t end) {
        prefetch_curve(i, end);
        scratch_[i] = bounds_in(prims_[i], f);
      });
      Split s = object_split(r.begin, r.end, [&](uint32_t i) -> const Box3f& { return scratch_[i]; }, Split::hair_space,
                             cfg_.costs.obb_node, area);
      s.frame[0] = s.frame[1] = f;
      if (s.cost < best.cost) best = s;
    }
    if (cfg_.policy.orientation_clustering) {
      Split s = cluster_split(r.begin, r.end, rng, area);
      if (s.cost < best.cost) best = s;
    }
    return best;
  }

  /// Splits r in two; the halves are never empty. A hair-space split reads
  /// the boxes find_split left in scratch_ for this range; its halves, like a
  /// cluster split's, take their bounds in their frame from the split.
  std::pair<Range, Range> apply(const Range& r, const Split& s) {
    uint32_t m = r.begin;
    if (s.kind == Split::world) {
      m = partition_range(r.begin, r.end, [&](uint32_t i) { return bin_of(s, prims_[i].box) < s.pos; });
    } else if (s.kind == Split::hair_space) {
      m = partition_range(r.begin, r.end, [&](uint32_t i) { return bin_of(s, scratch_[i]) < s.pos; });
    } else if (s.kind == Split::cluster) {
      m = partition_range(r.begin, r.end, [&](uint32_t i) {
        return in_second_cluster(s.frame[0].vz, s.frame[1].vz, prims_[i].dir) == 0;
      });
    }
    const bool halved = m == r.begin || m == r.end;
    if (halved) m = r.begin + r.size() / 2;  // no usable split: halve by index
    Range left{r.begin, m, world_bounds(r.begin, m), std::nullopt, {}};
    Range right{m, r.end, world_bounds(m, r.end), std::nullopt, {}};
    if (s.oriented()) {
      left.frame = s.frame[0];
      right.frame = s.frame[1];
      if (s.kind == Split::hair_space) {
        left.frame_box = union_of(left.begin, left.end, [&](uint32_t i) -> const Box3f& { return scratch_[i]; });
        right.frame_box = union_of(right.begin, right.end, [&](uint32_t i) -> const Box3f& { return scratch_[i]; });
      } else if (!halved) {
        left.frame_box = s.side_box[0];
        right.frame_box = s.side_box[1];
      } else {
        left.frame_box = frame_bounds(left.begin, left.end, *left.frame);
        right.frame_box = frame_bounds(right.begin, right.end, *right.frame);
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
        if (ranges[i].size() > cfg_.leaf_size &&
            (pick < 0 || (halving ? ranges[i].size() > ranges[pick].size()
                                  : ranges[i].aabb.half_area() > ranges[pick].aabb.half_area())))
          pick = i;
      if (pick < 0) break;
      Range chosen = ranges[pick];
      auto [left, right] = apply(chosen, halving ? Split{} : find_split(chosen, oriented));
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
    Rng rng = rng_for(r.begin, r.end, 2);
    Frame f = random_hair_space(rng, r.begin, r.end);
    consider(f, frame_bounds(r.begin, r.end, f));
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
      if (node.oriented) node.obbs = uint32_t(tree.obbs.push_back(obbs) - tree.obbs.begin());
    }
    if (r.size() >= kParallelRange) {
      tbb::task_group tasks;
      for (size_t i = 0; i < ranges.size(); ++i)
        tasks.run([&, i] { node.child[i] = build(ranges[i], depth + 1, tree); });
      tasks.wait();
    } else {
      for (size_t i = 0; i < ranges.size(); ++i) node.child[i] = build(ranges[i], depth + 1, tree);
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
  return Builder(prims, curves, cfg).run();
}

}  // namespace hb
