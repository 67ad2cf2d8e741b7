#include "sim/lab_render.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"
#include "detector/bayer.h"
#include "core/spectrum.h"

namespace starsim::sim {
namespace {

constexpr double kPlanckJs = 6.62607015e-34;
constexpr double kLightMs = 299792458.0;
constexpr float kInv16 = 1.0f / 65536.0f;  // 16 random bits to [0, 1)

uint64_t SplitMix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// sin and cos on [−π/4, π/4] by Taylor polynomials (|error| < 4e-7, below
// float rounding of the aperture coordinate's use).
inline void SinCosQuarter(float x, float* s, float* c) {
  const float x2 = x * x;
  *s = x * (1.0f - x2 * (1.0f / 6 - x2 * (1.0f / 120 - x2 * (1.0f / 5040))));
  *c = 1.0f - x2 * (0.5f - x2 * (1.0f / 24 - x2 * (1.0f / 720 - x2 * (1.0f / 40320))));
}

// Shirley & Chiu (1997) concentric map of [0, 1)² onto the unit disc
// (area-preserving, keeps strata compact).
inline void ConcentricDisc(float u, float v, float* x, float* y) {
  const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
  if (a == 0.0f && b == 0.0f) {
    *x = *y = 0.0f;
    return;
  }
  float r, phi, s, c;
  if (std::fabs(a) > std::fabs(b)) {
    r = a;
    phi = 0.78539816f * (b / a);
    SinCosQuarter(phi, &s, &c);
    *x = r * c;
    *y = r * s;
  } else {
    r = b;
    phi = 0.78539816f * (a / b);  // angle measured from +y
    SinCosQuarter(phi, &s, &c);
    *x = r * s;
    *y = r * c;
  }
}

// ∫ cos⁴θ / v² dA over a disc of radius a at distance v, seen from a point
// at lateral offset h of a parallel plane: the irradiance per unit radiance
// of a Lambertian disc (exact solid-angle integral).
double DiscIrradianceFactor(double a, double v, double h) {
  const double s = v * v + h * h;
  return 0.5 * M_PI * (1.0 - (s - a * a) / std::sqrt((s + a * a) * (s + a * a) - 4.0 * h * h * a * a));
}

// The multiplier that pairs pixel stratum i with aperture stratum (i p) mod n.
int PairingStep(int n) {
  if (n <= 2) return 1;
  int p = static_cast<int>(std::lround(0.618034 * n));
  while (std::gcd(p, n) != 1) ++p;
  return p;
}

// Per LCD pixel: L = factor · |n·X| / (|n| X_z³) for a screen point X lit by it.
std::vector<float> RadianceFactors(const LabRig& rig, const Image<float>& values, bool include_black_level) {
  const ProjectorParams& p = rig.params().projector;
  const double f = p.focal_length_m;
  const double pixel_area = p.pitch_m * p.pitch_m;
  const double base = p.white_power_w / (static_cast<double>(p.width_px) * p.height_px) * f * f /
                      (pixel_area * p.fill_factor) * rig.params().screen.reflectance / M_PI;
  const bool distorted = !rig.projector_distortion().is_identity();
  std::vector<float> out(static_cast<size_t>(p.width_px) * p.height_px);
  for (int j = 0; j < p.height_px; ++j) {
    for (int i = 0; i < p.width_px; ++i) {
      const Eigen::Vector2d c(i + 0.5, j + 0.5);
      const Eigen::Vector3d d = rig.ProjectorRayDirection(c);
      const double cos_alpha = d.z() / d.norm();
      double area_ratio = 1.0;  // ideal-plane area per LCD area (the distortion's Jacobian)
      if (distorted) {
        const auto& dist = rig.projector_distortion();
        const Eigen::Vector2d gx = dist.IdealFromDistorted(c + Eigen::Vector2d(0.5, 0)) -
                                   dist.IdealFromDistorted(c - Eigen::Vector2d(0.5, 0));
        const Eigen::Vector2d gy = dist.IdealFromDistorted(c + Eigen::Vector2d(0, 0.5)) -
                                   dist.IdealFromDistorted(c - Eigen::Vector2d(0, 0.5));
        area_ratio = std::fabs(gx.x() * gy.y() - gx.y() * gy.x());
      }
      const double v = values.at(i, j);
      const double transmission = (include_black_level ? p.black_level : 0.0) + (1.0 - p.black_level) * std::pow(v, p.gamma);
      const double vignetting = p.vignetting_cos_power == 0.0 ? 1.0 : std::pow(cos_alpha, p.vignetting_cos_power);
      out[static_cast<size_t>(j) * p.width_px + i] = static_cast<float>(base * transmission * vignetting / area_ratio);
    }
  }
  return out;
}

// One sample of a pixel: a point on the pixel (offsets in [0, 1) pixels)
// and a point on the aperture (metres in the lens plane).
struct SamplePoint {
  float pixel_x, pixel_y, aperture_x, aperture_y;
};

// A table of pre-drawn stratified sample sets; each pixel uses the set a hash
// of (seed, frame, pixel) picks. In a set, pixel stratum i (a k × k grid)
// meets aperture stratum (i p + offset) mod n (p ≈ 0.618 n coprime to n, a
// per-set offset), each point jittered inside its stratum: the
// stratification of both 2-D integrals is kept and the pairing does not
// correlate with the image. Every number is a counter-based draw, so the
// frame does not depend on the thread count.
struct SampleSets {
  int n = 0, count = 0;
  std::vector<SamplePoint> points;
  const SamplePoint* Pick(uint64_t hash) const {
    return points.data() + static_cast<size_t>(hash % static_cast<uint64_t>(count)) * n;
  }
};

SampleSets MakeSampleSets(int n, uint64_t key, float aperture_r) {
  SampleSets s;
  s.n = n;
  s.count = std::max(1, std::min(256, (1 << 16) / n));  // ≤ 1 MB: stays in cache
  s.points.resize(static_cast<size_t>(s.count) * n);
  const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  const int step = PairingStep(n);
  const float inv_k = 1.0f / static_cast<float>(k);
  for (int set = 0; set < s.count; ++set) {
    const uint64_t set_key = SplitMix64(key + static_cast<uint64_t>(set) * 0xD1B54A32D192ED03ull);
    const int64_t offset = static_cast<int64_t>(set_key % static_cast<uint64_t>(n));
    for (int i = 0; i < n; ++i) {
      const int a = static_cast<int>((static_cast<int64_t>(i) * step + offset) % n);
      const uint64_t g = SplitMix64(set_key + static_cast<uint64_t>(i));
      const float jx = static_cast<float>(g & 0xFFFF) * kInv16, jy = static_cast<float>((g >> 16) & 0xFFFF) * kInv16;
      const float ax = static_cast<float>((g >> 32) & 0xFFFF) * kInv16, ay = static_cast<float>(g >> 48) * kInv16;
      SamplePoint& p = s.points[static_cast<size_t>(set) * n + i];
      p.pixel_x = (static_cast<float>(i % k) + jx) * inv_k;
      p.pixel_y = (static_cast<float>(i / k) + jy) * inv_k;
      ConcentricDisc((static_cast<float>(a % k) + ax) * inv_k, (static_cast<float>(a / k) + ay) * inv_k,
                     &p.aperture_x, &p.aperture_y);
      p.aperture_x *= aperture_r;
      p.aperture_y *= aperture_r;
    }
  }
  return s;
}


constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The camera, projector and screen constants RenderElectrons shares between
// its culling pass and its pixels (floats where the rays are traced in float).
struct RenderSetup {
  const optics::Camera* cam = nullptr;
  const optics::Distortion* projector_distortion = nullptr;
  RTCScene scene = nullptr;
  int width = 0, height = 0;
  double pitch = 0, v_m = 0, aperture_r = 0, s_f = 0;
  Eigen::Vector2d pp_px;
  bool sensor_distorted = false, projector_distorted = false;
  float open_half = 0;
  bool screen_door = false;
  float f_proj_px = 0, cx_proj = 0, cy_proj = 0;
  int proj_w = 0, proj_h = 0;
  double scale = 0;
  float v2 = 0, focus_scale = 0, pitch_f = 0;
  float r00 = 0, r01 = 0, r02 = 0, r10 = 0, r11 = 0, r12 = 0, r20 = 0, r21 = 0, r22 = 0;
  float s_px = 0, s_py = 0, s_pz = 0, s_f_f = 0;
};

RenderSetup MakeRenderSetup(const LabRig& rig, const LabRenderRequest& req) {
  const LabRigParams& rp = rig.params();
  const ProjectorParams& pp = rp.projector;
  const optics::Camera& cam = rig.camera();
  RenderSetup g;
  g.cam = &cam;
  g.projector_distortion = &rig.projector_distortion();
  g.scene = static_cast<RTCScene>(rig.embree_scene());
  g.width = cam.params().width_px, g.height = cam.params().height_px;
  g.pitch = cam.params().pitch_m;
  g.v_m = cam.params().focal_length_m;  // principal distance
  g.aperture_r = 0.5 * cam.params().aperture_diameter_m;
  g.s_f = rig.focus_distance_m();
  g.pp_px = cam.principal_point_px();
  g.sensor_distorted = !cam.distortion().is_identity();
  g.projector_distorted = !rig.projector_distortion().is_identity();
  const Eigen::Matrix3f r_ps = rig.R_projector_from_sensor().cast<float>();
  const Eigen::Vector3f s_p = rp.sensor.position_m.cast<float>();
  g.open_half = static_cast<float>(0.5 * std::sqrt(pp.fill_factor));
  g.screen_door = pp.fill_factor < 1.0;
  g.f_proj_px = static_cast<float>(rig.projector_focal_px());
  g.cx_proj = static_cast<float>(0.5 * pp.width_px), g.cy_proj = static_cast<float>(0.5 * pp.height_px);
  g.proj_w = pp.width_px, g.proj_h = pp.height_px;
  // e = t τ a_S |J| e_per_J W(h) Σ L w / Σ w, W(h) = ∫ cos⁴θ / v² dA.
  g.scale = req.exposure_s * cam.params().optics_transmission * g.pitch * g.pitch;
  g.v2 = static_cast<float>(g.v_m * g.v_m);
  g.focus_scale = static_cast<float>(g.s_f / g.v_m);
  g.pitch_f = static_cast<float>(g.pitch);
  g.r00 = r_ps(0, 0), g.r01 = r_ps(0, 1), g.r02 = r_ps(0, 2), g.r10 = r_ps(1, 0), g.r11 = r_ps(1, 1),
  g.r12 = r_ps(1, 2), g.r20 = r_ps(2, 0), g.r21 = r_ps(2, 1), g.r22 = r_ps(2, 2);
  g.s_px = s_p.x(), g.s_py = s_p.y(), g.s_pz = s_p.z(), g.s_f_f = static_cast<float>(g.s_f);
  return g;
}

// The pixels to render: those inside req.windows (all when there are none),
// less, when culling, those whose chief ray (lens centre) meets the screen
// more than `margin` projector pixels outside the projected image: margin =
// 3 × (defocus blur radius a |z − s_f| / s_f + 1.5 × the pixel's footprint
// p z / v) in projector pixels at the hit, + 2. The factor 3 covers oblique
// screens.
std::vector<uint8_t> LitPixels(const RenderSetup& g, const LabRenderRequest& req) {
  const int width = g.width, height = g.height;
  std::vector<uint8_t> lit(static_cast<size_t>(width) * height, req.windows.empty() ? 1 : 0);
  for (const auto& w : req.windows) {
    for (int y = std::max(0, w[1]); y < std::min(height, w[3]); ++y) {
      for (int x = std::max(0, w[0]); x < std::min(width, w[2]); ++x) lit[static_cast<size_t>(y) * width + x] = 1;
    }
  }
  if (!req.cull_dark_pixels || !req.windows.empty()) return lit;
  ParallelFor(height, ResolveThreadCount(req.threads), [&](int64_t row_begin, int64_t row_end) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (int64_t y = row_begin; y < row_end; ++y) {
      for (int x = 0; x < width; ++x) {
        Eigen::Vector2d centre(x + 0.5, static_cast<double>(y) + 0.5);
        if (g.sensor_distorted) centre = g.cam->distortion().IdealFromDistorted(centre);
        const float xi = static_cast<float>((centre.x() - g.pp_px.x()) * g.pitch);
        const float yi = static_cast<float>((centre.y() - g.pp_px.y()) * g.pitch);
        const float dsx = xi * g.focus_scale, dsy = yi * g.focus_scale;
        RTCRayHit rh;
        rh.ray.org_x = g.s_px, rh.ray.org_y = g.s_py, rh.ray.org_z = g.s_pz;
        rh.ray.dir_x = g.r00 * dsx + g.r01 * dsy + g.r02 * g.s_f_f;
        rh.ray.dir_y = g.r10 * dsx + g.r11 * dsy + g.r12 * g.s_f_f;
        rh.ray.dir_z = g.r20 * dsx + g.r21 * dsy + g.r22 * g.s_f_f;
        rh.ray.tnear = 0.0f, rh.ray.tfar = kInfinity, rh.ray.time = 0.0f, rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.id = 0, rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(g.scene, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;  // not culled: render it
        const float t = rh.ray.tfar;
        const float hz = rh.ray.org_z + t * rh.ray.dir_z;
        if (!(hz > 0.0f)) continue;
        const float lx = g.cx_proj + g.f_proj_px * (rh.ray.org_x + t * rh.ray.dir_x) / hz;
        const float ly = g.cy_proj + g.f_proj_px * (rh.ray.org_y + t * rh.ray.dir_y) / hz;
        const double z_sensor = static_cast<double>(t) * g.s_f;  // the direction's sensor-z is s_f
        const double blur_m = g.aperture_r * std::fabs(z_sensor - g.s_f) / g.s_f + 1.5 * g.pitch * z_sensor / g.v_m;
        const double margin = 3.0 * blur_m * g.f_proj_px / hz + 2.0;
        const bool outside = lx < -margin || ly < -margin || lx > g.proj_w + margin || ly > g.proj_h + margin;
        if (outside && !g.projector_distorted) lit[static_cast<size_t>(y) * width + x] = 0;
      }
    }
  });
  return lit;
}

// A pixel's centre in the ideal image (pixels) and the ideal-from-distorted
// Jacobian across it (metres per pixel; jacobian: its determinant, pixels²).
struct PixelFootprint {
  Eigen::Vector2d centre;
  float jxx, jxy, jyx, jyy;
  double jacobian = 1.0;
};

// Within one pixel the distortion is linear to ≈ 1e-5 px.
PixelFootprint FootprintOf(const RenderSetup& g, int x, int64_t y) {
  PixelFootprint f{Eigen::Vector2d(x + 0.5, static_cast<double>(y) + 0.5), g.pitch_f, 0.0f, 0.0f, g.pitch_f};
  if (g.sensor_distorted) {
    const auto& d = g.cam->distortion();
    const Eigen::Vector2d& centre = f.centre;
    const Eigen::Vector2d gx = d.IdealFromDistorted(centre + Eigen::Vector2d(0.5, 0)) - d.IdealFromDistorted(centre - Eigen::Vector2d(0.5, 0));
    const Eigen::Vector2d gy = d.IdealFromDistorted(centre + Eigen::Vector2d(0, 0.5)) - d.IdealFromDistorted(centre - Eigen::Vector2d(0, 0.5));
    f.jacobian = std::fabs(gx.x() * gy.y() - gx.y() * gy.x());
    f.centre = d.IdealFromDistorted(f.centre);
    f.jxx = static_cast<float>(gx.x() * g.pitch);
    f.jyx = static_cast<float>(gx.y() * g.pitch);
    f.jxy = static_cast<float>(gy.x() * g.pitch);
    f.jyy = static_cast<float>(gy.y() * g.pitch);
  }
  return f;
}

// A 16-ray packet and its per-lane weights, reused across one thread's pixels.
struct RayPacket {
  RTCIntersectContext context;
  alignas(64) RTCRayHit16 rays;
  alignas(64) int valid[16];
  float weight[16];
};

void InitPacket(RayPacket* p) {
  rtcInitIntersectContext(&p->context);
  p->context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (int l = 0; l < 16; ++l) {  // fields no intersection changes
    p->rays.ray.tnear[l] = 0.0f;
    p->rays.ray.time[l] = 0.0f;
    p->rays.ray.mask[l] = 0xFFFFFFFFu;
    p->rays.ray.id[l] = static_cast<unsigned>(l);
    p->rays.ray.flags[l] = 0;
  }
}

// The packet's rays for samples sps[0, lanes) of a pixel whose centre is
// (xc, yc) in the ideal image plane (metres from the principal point), and
// their weights cos⁴θ / v² (0 for unused lanes).
void FillPacket(const RenderSetup& g, const PixelFootprint& f, float xc, float yc, const SamplePoint* sps, int lanes,
                RayPacket* p) {
  RTCRayHit16& rays = p->rays;
  for (int l = 0; l < 16; ++l) {  // branch-free, so it vectorises
    const SamplePoint& sp = sps[l < lanes ? l : 0];
    // Point on the pixel, in the ideal image plane (metres from the principal point).
    const float ox = sp.pixel_x - 0.5f, oy = sp.pixel_y - 0.5f;
    const float xi = xc + f.jxx * ox + f.jxy * oy, yi = yc + f.jyx * ox + f.jyy * oy;
    const float qx = sp.aperture_x, qy = sp.aperture_y;
    // Thin lens: from q towards the focus-plane point conjugate to p.
    const float dsx = xi * g.focus_scale - qx, dsy = yi * g.focus_scale - qy;
    rays.ray.org_x[l] = g.s_px + g.r00 * qx + g.r01 * qy;
    rays.ray.org_y[l] = g.s_py + g.r10 * qx + g.r11 * qy;
    rays.ray.org_z[l] = g.s_pz + g.r20 * qx + g.r21 * qy;
    rays.ray.dir_x[l] = g.r00 * dsx + g.r01 * dsy + g.r02 * g.s_f_f;
    rays.ray.dir_y[l] = g.r10 * dsx + g.r11 * dsy + g.r12 * g.s_f_f;
    rays.ray.dir_z[l] = g.r20 * dsx + g.r21 * dsy + g.r22 * g.s_f_f;
    const float ex = xi + qx, ey = yi + qy;  // real image point (−xi, −yi, −v) to q
    const float dist2 = ex * ex + ey * ey + g.v2;
    p->weight[l] = l < lanes ? g.v2 / (dist2 * dist2) : 0.0f;
    rays.ray.tfar[l] = kInfinity;
    rays.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
    p->valid[l] = l < lanes ? -1 : 0;
  }
}

// Σ L w over the packet's first `lanes` traced rays: the screen radiance
// each hit sees through its LCD pixel (0 off the image, through the screen
// door or on the screen's back).
float PacketRadiance(const RenderSetup& g, const std::vector<float>& factors, const RayPacket& p, int lanes) {
  const RTCRayHit16& rays = p.rays;
  float packet_lw = 0.0f;
  for (int l = 0; l < lanes; ++l) {
    if (rays.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID) continue;
    const float t = rays.ray.tfar[l];
    const float hx = rays.ray.org_x[l] + t * rays.ray.dir_x[l];
    const float hy = rays.ray.org_y[l] + t * rays.ray.dir_y[l];
    const float hz = rays.ray.org_z[l] + t * rays.ray.dir_z[l];
    if (!(hz > 0.0f)) continue;
    const float ngx = rays.hit.Ng_x[l], ngy = rays.hit.Ng_y[l], ngz = rays.hit.Ng_z[l];
    const float n_dot_x = ngx * hx + ngy * hy + ngz * hz;
    const float n_dot_d = ngx * rays.ray.dir_x[l] + ngy * rays.ray.dir_y[l] + ngz * rays.ray.dir_z[l];
    if ((n_dot_x > 0.0f) != (n_dot_d > 0.0f)) continue;  // the sensor sees the unlit back
    const float inv_z = 1.0f / hz;
    float lx = g.cx_proj + g.f_proj_px * hx * inv_z, ly = g.cy_proj + g.f_proj_px * hy * inv_z;
    if (g.projector_distorted) {
      const Eigen::Vector2d lcd = g.projector_distortion->DistortedFromIdeal({lx, ly});
      lx = static_cast<float>(lcd.x());
      ly = static_cast<float>(lcd.y());
    }
    if (!(lx >= 0.0f && ly >= 0.0f)) continue;
    const int ix = static_cast<int>(lx), iy = static_cast<int>(ly);
    if (ix >= g.proj_w || iy >= g.proj_h) continue;
    if (g.screen_door && (std::fabs(lx - static_cast<float>(ix) - 0.5f) >= g.open_half ||
                          std::fabs(ly - static_cast<float>(iy) - 0.5f) >= g.open_half)) {
      continue;
    }
    const float ng_norm = std::sqrt(ngx * ngx + ngy * ngy + ngz * ngz);
    const float radiance = factors[static_cast<size_t>(iy) * g.proj_w + ix] * std::fabs(n_dot_x) *
                           (inv_z * inv_z * inv_z) / ng_norm;
    packet_lw += radiance * p.weight[l];
  }
  return packet_lw;
}

// Expected light electrons of pixel (x, y) from its n samples `set`, for a
// pixel of e_per_j electrons per joule.
float PixelElectrons(const RenderSetup& g, const std::vector<float>& factors, const SamplePoint* set, int n, int x,
                     int64_t y, double e_per_j, RayPacket* packet) {
  // The pixel's corner in the ideal image (metres from the principal
  // point) and the ideal-from-distorted Jacobian across the pixel.
  const PixelFootprint f = FootprintOf(g, x, y);
  // Ideal image position of the pixel's centre, metres from the principal point.
  const float xc = static_cast<float>((f.centre.x() - g.pp_px.x()) * g.pitch);
  const float yc = static_cast<float>((f.centre.y() - g.pp_px.y()) * g.pitch);
  double sum = 0.0, weight_sum = 0.0;
  for (int base = 0; base < n; base += 16) {
    const int lanes = std::min(16, n - base);
    FillPacket(g, f, xc, yc, set + base, lanes, packet);
    rtcIntersect16(packet->valid, g.scene, &packet->context, &packet->rays);
    float packet_w = 0.0f;
    for (int l = 0; l < 16; ++l) packet_w += packet->weight[l];
    const float packet_lw = PacketRadiance(g, factors, *packet, lanes);
    sum += static_cast<double>(packet_lw);
    weight_sum += static_cast<double>(packet_w);
  }
  // Ratio estimator: the aperture integral of cos⁴θ / v² is known in
  // closed form, so only the radiance is averaged (with the same weights).
  const double solid = DiscIrradianceFactor(g.aperture_r, g.v_m, (f.centre - g.pp_px).norm() * g.pitch);
  return static_cast<float>(sum / weight_sum * solid * g.scale * f.jacobian * e_per_j);
}

}  // namespace

LabRenderer::LabRenderer(const LabRig& rig, const detector::DetectorParams& detector)
    : rig_(rig), detector_(detector) {
  // Lamp photon spectrum: a blackbody in the 400–700 nm band (UV/IR filtered).
  Spectrum n = BlackbodyPhotonShape(rig.params().projector.color_temperature_k);
  Spectrum energy{};
  for (int i = 0; i < WavelengthGrid::kCount; ++i) {
    const double wl = WavelengthGrid::WavelengthNm(i);
    if (wl < 400.0 || wl > 700.0) n[i] = 0.0;
    energy[i] = kPlanckJs * kLightMs / (wl * 1e-9);
  }
  const double joules = IntegrateProduct(n, energy);
  for (int c = 0; c < 3; ++c) e_per_j_[c] = IntegrateProduct(n, detector.qe.channel[c]) / joules;
}

double LabRenderer::AnalyticScreenRadiance(const Eigen::Vector3d& x, const Eigen::Vector3d& normal) const {
  const ProjectorParams& p = rig_.params().projector;
  const double f = p.focal_length_m, a = p.pitch_m * p.pitch_m;
  const double power = p.white_power_w / (static_cast<double>(p.width_px) * p.height_px);
  const double r = x.norm(), cos_alpha = x.z() / r, cos_beta = std::fabs(normal.normalized().dot(x)) / r;
  const double intensity = power * f * f / (a * std::pow(cos_alpha, 3));  // W/sr
  const double irradiance = intensity * cos_beta / (r * r);
  return rig_.params().screen.reflectance * irradiance / M_PI;
}

Image<float> LabRenderer::RenderElectrons(const Image<float>& values, const LabRenderRequest& req) const {
  const ProjectorParams& pp = rig_.params().projector;
  if (values.width != pp.width_px || values.height != pp.height_px) {
    throw InputError("projector image", "size", "does not match the projector",
                     std::to_string(values.width) + " x " + std::to_string(values.height),
                     std::to_string(pp.width_px) + " x " + std::to_string(pp.height_px));
  }
  for (float v : values.data) {
    if (!(v >= 0.0f && v <= 1.0f)) throw InputError("projector image", "value", "out of range", FormatValue(v), "[0, 1]");
  }
  const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(req.samples_per_pixel))));
  if (req.samples_per_pixel < 1 || req.samples_per_pixel > 1024 || k * k != req.samples_per_pixel) {
    throw InputError("lab render", "samples_per_pixel", "must be a perfect square",
                     std::to_string(req.samples_per_pixel), "1, 4, 9, 16, ..., 1024");
  }
  if (!(std::isfinite(req.exposure_s) && req.exposure_s >= 0.0)) {
    throw InputError("lab render", "exposure_s", "out of range", FormatValue(req.exposure_s), "[0, inf)");
  }
  const int n = req.samples_per_pixel;
  const std::vector<float> factors = RadianceFactors(rig_, values, req.include_black_level);
  const RenderSetup g = MakeRenderSetup(rig_, req);
  const int width = g.width, height = g.height;
  const uint64_t key = SplitMix64(SplitMix64(req.seed ^ 0x1AB5EED5ull) + req.frame);
  const SampleSets sets = MakeSampleSets(n, key, static_cast<float>(g.aperture_r));
  // Culling pre-pass: one chief ray (lens centre) per pixel (LitPixels).
  const std::vector<uint8_t> lit = LitPixels(g, req);

  Image<float> out(width, height, 0.0f);
  ParallelFor(height, ResolveThreadCount(req.threads), [&](int64_t row_begin, int64_t row_end) {
    RayPacket packet;
    InitPacket(&packet);
    for (int64_t y = row_begin; y < row_end; ++y) {
      for (int x = 0; x < width; ++x) {
        const uint64_t pixel = static_cast<uint64_t>(y) * width + x;
        if (!lit[pixel]) continue;  // exactly 0, as every sample would give
        const SamplePoint* set = sets.Pick(SplitMix64(key ^ pixel));
        const auto channel = static_cast<int>(detector::ChannelAt(detector_.bayer, x, static_cast<int>(y)));
        out.data[pixel] = PixelElectrons(g, factors, set, n, x, y, e_per_j_[channel], &packet);
      }
    }
  });
  return out;
}

}  // namespace starsim::sim
