#include "harness/render.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "variants/registry.h"

namespace hb {

namespace {

struct Rgb {
  float r, g, b;
};

/// The image's camera and its rays: the coherent rays' camera.
Camera camera_of(const std::vector<Curve>& curves, const RaySetConfig& rc) {
  return rc.camera ? *rc.camera : frame_bounds(curves_bounds(curves));
}

/// Writes linear RGB pixels (row-major, top row first) below which `extra`
/// rows may be drawn by `decorate`; .png gets sRGB 8-bit, .exr half floats.
void write_image(const std::string& out, unsigned w, unsigned h, const std::vector<Rgb>& pixels,
                 const std::function<void(OIIO::ImageBuf&)>& decorate = {}) {
  std::string ext = std::filesystem::path(out).extension().string();
  if (ext != ".png" && ext != ".exr") throw Error(out + ": choose a .png or .exr file name");
  OIIO::ImageBuf buf(OIIO::ImageSpec(int(w), int(h), 3, OIIO::TypeDesc::FLOAT));
  buf.set_pixels(OIIO::ROI(0, int(w), 0, int(h), 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, pixels.data());
  if (decorate) decorate(buf);
  if (std::filesystem::path(out).has_parent_path()) std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  if (ext == ".png") {
    OIIO::ImageBuf srgb = OIIO::ImageBufAlgo::colorconvert(buf, "linear", "sRGB");
    if (!srgb.write(out, OIIO::TypeDesc::UINT8)) throw Error(out + ": " + srgb.geterror());
  } else if (!buf.write(out, OIIO::TypeDesc::HALF)) {
    throw Error(out + ": " + buf.geterror());
  }
}

/// A perceptually ordered map from dark blue over green to yellow (viridis-like).
Rgb colour_map(float x) {
  static const std::array<Rgb, 6> stops = {{{0.267f, 0.005f, 0.329f},
                                            {0.231f, 0.322f, 0.545f},
                                            {0.129f, 0.569f, 0.549f},
                                            {0.369f, 0.788f, 0.384f},
                                            {0.741f, 0.875f, 0.149f},
                                            {0.993f, 0.906f, 0.144f}}};
  x = std::clamp(x, 0.0f, 1.0f) * float(stops.size() - 1);
  size_t i = std::min(size_t(x), stops.size() - 2);
  float f = x - float(i);
  const Rgb &a = stops[i], &b = stops[i + 1];
  // The stops are sRGB; pixels are linear.
  auto lin = [](float c) { return std::pow(c, 2.2f); };
  return {lin(a.r + (b.r - a.r) * f), lin(a.g + (b.g - a.g) * f), lin(a.b + (b.b - a.b) * f)};
}

}  // namespace

void render_shaded(const Variant& v, const std::vector<Curve>& curves, const RaySetConfig& rc, const std::string& out) {
  Camera cam = camera_of(curves, rc);
  std::vector<Ray> rays = coherent_rays(cam, rc.width, rc.height);
  std::vector<Hit> hits(rays.size());
  v.trace(rays, hits);
  std::vector<uint32_t> pixel = tile_order(rc.width, rc.height);
  // Kajiya-Kay: diffuse sin(T, L), specular sin(T, H)^p, with a key light
  // above and left of the camera and a hair colour like the paper's renders.
  Vec3f view = normalize(cam.look_at - cam.eye);
  Vec3f right = normalize(cross(view, cam.up)), up = cross(right, view);
  Vec3f light = normalize(up * 0.8f - right * 0.5f - view * 0.6f);
  Vec3f half = normalize(light - view);
  const Rgb hair{0.32f, 0.18f, 0.09f}, background{0.02f, 0.02f, 0.025f};
  std::vector<Rgb> px(rays.size(), background);
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) {
    const Hit& h = hits[i];
    if (!h.valid()) return;
    Vec3f t = normalize(eval_derivative(curves[h.curve], h.u).xyz());
    float tl = dot(t, light), th = dot(t, half);
    float diffuse = std::sqrt(std::max(0.0f, 1 - tl * tl));
    float specular = std::pow(std::sqrt(std::max(0.0f, 1 - th * th)), 80.0f);
    float k = 0.15f + 0.85f * diffuse;
    px[pixel[i]] = {hair.r * k + 0.25f * specular, hair.g * k + 0.22f * specular, hair.b * k + 0.18f * specular};
  });
  write_image(out, rc.width, rc.height, px);
}

void render_shaded(const std::vector<Curve>& curves, const RaySetConfig& rc, const std::string& out) {
  std::unique_ptr<Variant> v = find_variant("woop-b").make();
  VariantParams p;
  p.levels = rc.levels;
  v->build(std::make_shared<const std::vector<Curve>>(curves), p);
  render_shaded(*v, curves, rc, out);
}

uint64_t render_heatmap(const Variant& v, const std::vector<Curve>& curves, const RaySetConfig& rc, uint64_t max_cost,
                        const std::string& out) {
  std::vector<Ray> rays = coherent_rays(camera_of(curves, rc), rc.width, rc.height);
  std::vector<uint64_t> cost(rays.size());
  std::vector<Hit> hits(rays.size());
  std::atomic<bool> counted{true};
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) {
    auto c = v.trace_counted(std::span<const Ray>(&rays[i], 1), std::span<Hit>(&hits[i], 1));
    if (!c) {
      counted = false;
      return;
    }
    cost[i] = c->visits_aabb + c->visits_quant + c->visits_obb + c->visits_leaf;
  });
  if (!counted) throw Error("a heatmap needs traversal counters, which this variant does not have");
  uint64_t top = *std::max_element(cost.begin(), cost.end());
  uint64_t scale = max_cost ? max_cost : std::max<uint64_t>(top, 1);

  // The image, then a legend strip below it: the colour bar and its range.
  const unsigned w = rc.width, h = rc.height, strip = std::max(28u, h / 10);
  std::vector<uint32_t> pixel = tile_order(w, h);
  std::vector<Rgb> px(size_t(w) * (h + strip), Rgb{1, 1, 1});
  for (size_t i = 0; i < rays.size(); ++i) px[pixel[i]] = colour_map(float(cost[i]) / float(scale));
  unsigned bar_y0 = h + strip / 8, bar_y1 = h + strip / 2, bar_x0 = w / 10, bar_x1 = w - w / 10;
  for (unsigned y = bar_y0; y < bar_y1; ++y)
    for (unsigned x = bar_x0; x < bar_x1; ++x) px[size_t(y) * w + x] = colour_map(float(x - bar_x0) / float(bar_x1 - bar_x0));
  write_image(out, w, h + strip, px, [&](OIIO::ImageBuf& buf) {
    // Labels need a font; without one the legend keeps its bar and the range
    // is still in the file's metadata and on stderr.
    int size = int(strip) / 3;
    float black[3] = {0, 0, 0};
    int y = int(h + strip - strip / 10);
    OIIO::ImageBufAlgo::render_text(buf, int(bar_x0), y, "0", size, "DejaVuSans", black);
    OIIO::ImageBufAlgo::render_text(buf, int(bar_x1), y, std::to_string(scale) + (top > scale ? "+" : ""), size,
                                    "DejaVuSans", black, OIIO::ImageBufAlgo::TextAlignX::Right);
    OIIO::ImageBufAlgo::render_text(buf, int(w / 2), y, "nodes + leaves visited per ray", size, "DejaVuSans", black,
                                    OIIO::ImageBufAlgo::TextAlignX::Center);
    buf.specmod().attribute("ImageDescription", "hairbench heatmap: nodes + leaves visited per primary ray, scale 0-" +
                                                    std::to_string(scale));
  });
  return top;
}

}  // namespace hb
