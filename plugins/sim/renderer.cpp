// Software renderer: a frame's passes (see renderer.h); the parts are in
// render/, the choices in docs/algorithms.md ("Simulator rendering").
#include "renderer.h"

#include <algorithm>
#include <cstdio>
#include <ctime>

#include <Eigen/Geometry>

#include "render/anti_aliasing.h"
#include "render/camera_scene.h"
#include "render/frame_output.h"
#include "render/hit_kernels.h"
#include "render/render_scratch.h"
#include "render/sensor_noise.h"
#include "render/shading.h"
#include "render/tile_culling.h"
#include "vgrasp/error.h"

namespace vgrasp::sim {
namespace {

using render::CameraPrimitive;
using render::FrameShading;
using render::RenderScratch;
constexpr int kTile = RayTable::kTile;

// Thread CPU time (ms), for RenderStats only.
double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// One tile of the centre pass over its pixels in R: candidates, nearest hit per
// pixel centre, shading in runs of one primitive along each row. Returns
// whether every pixel of it is in one region.
bool RenderTile(const std::vector<CameraPrimitive>& prims, const RayTable& table, int tx, int ty,
                const ImageRect& R, FrameShading& shading, RenderScratch& s, RayVector& rgb, RenderStats* stats) {
  const int tile = ty * table.tiles_x + tx;
  std::vector<int>& cand = s.tile_cands[tile];
  render::CollectCandidates(prims, &table.tile_bounds[tile * 4], &cand);
  const ImageRect T = table.TileRect(tx, ty, R);
  const int W = table.width;
  const double t_visibility = stats ? ThreadCpuMs() : 0;
  // Visibility: nearest primitive per pixel centre, one primitive at a time
  // over the tile's rows (tight loops the compiler can vectorise).
  std::fill(s.depth.begin(), s.depth.end(), render::kInf);
  std::fill(s.who.begin(), s.who.end(), -1);
  for (int c : cand)
    for (int v = T.y; v < T.y2(); ++v) {
      const size_t row = static_cast<size_t>(v) * W + T.x;
      render::NearestHits<render::CylinderRoots::kTimesHalfInverseA>(
          prims[c], c, T.width, &table.cx[row], &table.cy[row], &s.depth[(v - T.y) * kTile],
          &s.who[(v - T.y) * kTile]);
    }
  const double t_shading = stats ? ThreadCpuMs() : 0;
  for (int v = T.y; v < T.y2(); ++v) {
    const int* who = &s.who[(v - T.y) * kTile];
    const size_t p0 = static_cast<size_t>(v) * W + T.x;
    for (int a = 0, e = 0; a < T.width; a = e) {
      for (e = a + 1; e < T.width && who[e] == who[a]; ++e) {
      }
      shading.ShadeRun(who[a], &table.cx[p0], &table.cy[p0], &s.depth[(v - T.y) * kTile], a, e, &rgb[p0 * 3],
                       &s.region[p0]);
    }
  }
  const int r0 = s.region[static_cast<size_t>(T.y) * W + T.x];
  bool uniform = true;
  for (int v = T.y; v < T.y2() && uniform; ++v)
    for (int u = T.x; u < T.x2(); ++u)
      if (s.region[static_cast<size_t>(v) * W + u] != r0) {
        uniform = false;
        break;
      }
  if (stats) {
    stats->visibility_ms += t_shading - t_visibility;
    stats->shading_ms += ThreadCpuMs() - t_shading;
  }
  return uniform;
}

void RecordCandidates(const Scene& scene, const std::vector<CameraPrimitive>& prims,
                      const std::vector<std::vector<int>>& tile_cands, size_t n_tiles, RenderStats* stats) {
  std::vector<int> per_prim(prims.size(), 0);
  stats->candidates = 0;
  for (size_t t = 0; t < n_tiles; ++t) {
    stats->candidates += tile_cands[t].size();
    for (int i : tile_cands[t]) per_prim[i]++;
  }
  stats->primitives = prims.size();
  stats->tiles = n_tiles;
  stats->wide_primitives.clear();
  for (size_t i = 0; i < prims.size(); ++i)
    if (per_prim[i] > static_cast<int>(n_tiles / 4))
      stats->wide_primitives.emplace_back(scene.primitives()[prims[i].index].name, per_prim[i]);
}

// One noiseless linear-light render (BGR floats, 0..1 nominal) into `rgb`, of
// the pixels in `R` only (a tracking window; the whole image for a full frame).
// Pixels of `rgb` outside R are left as they were.
void RenderLinear(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                  const RenderOptions& opt, RayVector& rgb, const ImageRect& R) {
  RenderScratch& s = render::ThreadScratch();
  RenderStats* stats = opt.stats;
  const double t_start = stats ? ThreadCpuMs() : 0;
  const std::vector<CameraPrimitive> prims = render::PrepareScene(scene, T_world_cam);
  FrameShading shading(prims, scene, T_world_cam, &s.noise_colours, &s.noise_colours_aa);
  // Every pixel of R is written below, so buffers only grow.
  const size_t n = static_cast<size_t>(table.width) * table.height;
  if (rgb.size() < n * 3) rgb.resize(n * 3);
  if (s.region.size() < n) s.region.resize(n);
  const size_t n_tiles = static_cast<size_t>(table.tiles_x) * table.tiles_y;
  if (s.tile_cands.size() < n_tiles) s.tile_cands.resize(n_tiles);
  for (size_t i = 0; i < n_tiles; ++i) s.tile_cands[i].clear();
  s.tile_uniform.assign(n_tiles, 0);
  s.depth.resize(kTile * kTile);
  s.who.resize(kTile * kTile);
  // Tiles that meet R; each tile's pixel range is clipped to R.
  const int tx0 = R.x / kTile, tx1 = (R.x2() - 1) / kTile;
  const int ty0 = R.y / kTile, ty1 = (R.y2() - 1) / kTile;
  table.PrepareCentres(tx0, ty0, tx1, ty1);  // lazy tables: the rays of these tiles
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx)
      s.tile_uniform[ty * table.tiles_x + tx] = RenderTile(prims, table, tx, ty, R, shading, s, rgb, stats);
  if (stats) {
    ++stats->passes;
    stats->tiles_ms += ThreadCpuMs() - t_start;
    RecordCandidates(scene, prims, s.tile_cands, n_tiles, stats);
  }
  if (!opt.antialias || table.samples <= 1) return;

  const double t_antialias = stats ? ThreadCpuMs() : 0;
  if (s.edge.size() < n) s.edge.resize(n, 0);
  s.edge_list.clear();
  render::FindEdgePixels(table, R, s.region.data(), s.tile_uniform.data(), s.edge.data(), &s.edge_list);
  render::ResolveEdgePixels(table, s.edge_list, prims, s.tile_cands, shading, rgb.data());
  for (const uint32_t pix : s.edge_list) s.edge[pix] = 0;  // all 0 again for the next frame
  if (stats) {
    stats->antialias_ms += ThreadCpuMs() - t_antialias;
    stats->edge_pixels += s.edge_list.size();
  }
}

// The exposure's linear light in s.rgb: one render, or the mean of blur_steps
// renders along the camera's motion to T_world_cam_end (slerp and lerp).
void RenderExposure(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                    const RenderOptions& opt, const Transform* T_world_cam_end, const ImageRect& R,
                    RenderScratch& s) {
  RayVector& rgb = s.rgb;  // reused: no page faults per frame
  const int steps = (T_world_cam_end && opt.blur_steps > 1) ? opt.blur_steps : 1;
  if (steps == 1) {
    RenderLinear(scene, table, T_world_cam, opt, rgb, R);
    return;
  }
  const int W = table.width;
  RayVector& one = s.blur_one;
  const Eigen::Quaterniond q0(T_world_cam.linear()), q1(T_world_cam_end->linear());
  if (rgb.size() < static_cast<size_t>(W) * table.height * 3) rgb.resize(static_cast<size_t>(W) * table.height * 3);
  for (int k = 0; k < steps; ++k) {
    const double a = static_cast<double>(k) / (steps - 1);
    Transform T = Transform::Identity();
    T.linear() = q0.slerp(a, q1).toRotationMatrix();
    T.translation() = (1 - a) * T_world_cam.translation() + a * T_world_cam_end->translation();
    RenderLinear(scene, table, T, opt, one, R);
    for (int v = R.y; v < R.y2(); ++v) {
      const size_t i0 = (static_cast<size_t>(v) * W + R.x) * 3, i1 = (static_cast<size_t>(v) * W + R.x2()) * 3;
      if (k == 0) std::fill(rgb.begin() + i0, rgb.begin() + i1, 0.f);
      for (size_t i = i0; i < i1; ++i) rgb[i] += one[i] / steps;
    }
  }
}

}  // namespace

std::string RenderStats::Summary() const {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "render: %d pass(es): prep+tiles %.2f ms (visibility %.2f, shading %.2f)\n",
                passes, tiles_ms, visibility_ms, shading_ms);
  out += line;
  std::snprintf(line, sizeof line, "render: %zu prims, %.2f candidates per tile\n", primitives,
                tiles ? static_cast<double>(candidates) / tiles : 0.0);
  out += line;
  for (const auto& [name, n] : wide_primitives) {
    std::snprintf(line, sizeof line, "  %s in %d tiles\n", name.c_str(), n);
    out += line;
  }
  std::snprintf(line, sizeof line, "render: anti-aliasing %.2f ms for %zu edge pixels\n", antialias_ms, edge_pixels);
  return out + line;
}

Image Render(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
             const RenderOptions& opt, const Transform* T_world_cam_end) {
  Image img;
  RenderInto(scene, table, T_world_cam, opt, &img, T_world_cam_end);
  return img;
}

void RenderInto(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                const RenderOptions& opt, Image* image, const Transform* T_world_cam_end) {
  VGRASP_CHECK(!table.empty());
  VGRASP_CHECK(image != nullptr);
  const int W = table.width, H = table.height;
  const ImageRect all{0, 0, W, H};
  // The window to deliver; rendering covers it plus a one-pixel ring, so the
  // anti-aliasing edge test sees the same neighbours as in a whole frame.
  ImageRect win = opt.window.empty() ? all : opt.window.Intersect(all);
  if (win.empty()) win = all;  // a window off the image: deliver the whole frame
  const bool whole = win == all;
  const ImageRect R = whole ? all : win.Grow(1).Intersect(all);
  RenderScratch& s = render::ThreadScratch();
  RenderExposure(scene, table, T_world_cam, opt, T_world_cam_end, R, s);
  const int C = opt.grayscale ? 1 : 3;
  render::PrepareOutputImage(W, H, C, win, whole, image);
  const float gain = static_cast<float>(255.0 * opt.exposure);
  const float sigma = opt.noise_sigma > 0 ? static_cast<float>(opt.noise_sigma) : 0.f;
  const float* noise = render::SensorNoise(opt.seed, opt.frame_index, static_cast<size_t>(W) * H * C);
  render::QuantizeFrame(s.rgb.data(), gain, sigma, noise, win, whole, image);
}

}  // namespace vgrasp::sim
