// Pictures through OpenImageIO (.png 8-bit sRGB, .exr float linear), from the
// camera of the coherent rays: a shaded image of the hair (Kajiya-Kay shading
// from the curve tangent at the hit), and a heatmap of traversal cost per
// pixel (nodes + leaves visited) with a colour legend.
#pragma once

#include <string>
#include <vector>

#include "core/curve/bezier.h"
#include "harness/ray_sets.h"
#include "variants/variant.h"

namespace hb {

/// Shaded image of the variant's hits. Writes `out`; an hb::Error if it cannot.
void render_shaded(const Variant& v, const std::vector<Curve>& curves, const RaySetConfig& rc, const std::string& out);

/// The same, through a woop-b built here (what a sweep's renders/ use).
void render_shaded(const std::vector<Curve>& curves, const RaySetConfig& rc, const std::string& out);

/// Heatmap of nodes + leaves visited per primary ray, scaled 0 … max_cost
/// (0: the image's largest cost), with a legend bar. Returns the largest
/// cost. An hb::Error for variants without counters (Embree).
uint64_t render_heatmap(const Variant& v, const std::vector<Curve>& curves, const RaySetConfig& rc, uint64_t max_cost,
                        const std::string& out);

}  // namespace hb
