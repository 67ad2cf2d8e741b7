// The thesis's analytic lab model (calib/lab_model.h): Dzamba (2009) section
// 2.2, the forward model eq. 2.1–2.25 (projector pixel → sensor pixel) and the
// inverse model eq. 2.26–2.29 (desired sensor pixel → projector pixel), with
// the 14 lab parameters LP = {F_P, F_S, S_P (3), Φ_s, Θ_s, Ψ_s, Φ_pl, Θ_pl,
// D_pl, OA (2), K} (eq. 2.37). Templated on the scalar so that Ceres can
// differentiate it (ceres::Jet); nothing here depends on the ray tracer in
// sim/ (calib never links sim, docs/design.md): the two are independent
// implementations of the same geometry and are compared in
// tests/sim/lab_rig_test.cc.
//
// Conventions (docs/lab.md, docs/conventions.md):
//  * Projector frame P: origin at the projector's pinhole, +z along its
//    boresight towards the screen, +x along LCD columns, +y along LCD rows.
//    A projector pixel position (u, v) is in continuous image coordinates of
//    the LCD (pixel (i, j) centred at (i + 0.5, j + 0.5)); the boresight
//    meets the LCD at its centre (W/2, H/2).
//  * Sensor frame S: +z along the boresight, +x along detector columns, +y
//    along rows; the pinhole projection is about the detector centre
//    (width/2, height/2) (docs/thesis-errata.md: OA only centres the distortion).
//  * Rotations: R1, R2, R3 are the ACTIVE elementary rotations about x, y, z,
//        R1(a) = [1 0 0; 0 c −s; 0 s c], R2(a) = [c 0 s; 0 1 0; −s 0 c],
//        R3(a) = [c −s 0; s c 0; 0 0 1].
//    This is the only choice consistent with eq. 2.6, whose normal is
//    R1(Φ_pl) R2(Θ_pl) ẑ. R_PS = R1(Φ_s) R2(Θ_s) R3(Ψ_s) (eq. 2.12) maps
//    sensor-frame coordinates to projector-frame ones (its columns are the
//    sensor axes in P); R_SP = R_PSᵀ (eq. 2.13). All angles zero: the sensor
//    looks along the projector's boresight.
//  * F_P = f_P,true / f_P,nominal and F_S = f_S,true / f_S,nominal
//    (docs/thesis-errata.md on eq. 2.18), nominal focal lengths in
//    LabModelConstants.
//  * Distortion (eq. 2.21–2.25) is the thesis's CORRECTION of an imaged
//    point: ideal = OA + s (1 + K (r² + r⁴)), s = imaged − OA, with OA in
//    detector pixels (continuous coordinates) and r = |s| / f_px normalised
//    by the true focal length in pixels f_px = F_S f_S,nominal / pitch — the
//    same as optics/distortion.h (kThesisRadial) for a camera of that focal
//    length.
//  * S_P and D_pl in metres, angles in radians.
//
// The functions are written in Cartesian form: scaling tan ρ at a fixed
// clock angle θ (eq. 2.1, 2.17) is scaling the x, y components of a
// direction, so (ρ, θ) never appear and the derivatives stay finite at the
// boresight. tests/calib/lab_model_test.cc checks them against a literal
// equation-by-equation implementation in (ρ, θ).
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>

namespace starsim::calib {

// Index of each lab parameter in a LabParams array (eq. 2.37 order).
enum LabParam : int {
  kFP = 0,      // projector focal ratio F_P (eq. 2.2)
  kFS,          // sensor focal ratio F_S (eq. 2.18)
  kSPx,         // sensor position S_P in the projector frame, m (eq. 2.11)
  kSPy,
  kSPz,
  kPhiS,        // sensor 1-2-3 Euler angles Φ_s, Θ_s, Ψ_s, rad (eq. 2.12)
  kThetaS,
  kPsiS,
  kPhiPl,       // screen tilts Φ_pl (about x), Θ_pl (about y), rad (eq. 2.6)
  kThetaPl,
  kDPl,         // screen distance along the projector boresight, m (eq. 2.5)
  kOAx,         // optical-axis point (distortion centre), detector px (eq. 2.21)
  kOAy,
  kK,           // radial distortion coefficient, normalised radius (eq. 2.23)
  kLabParamCount
};

using LabParams = std::array<double, kLabParamCount>;

// The extended model (beyond the thesis, docs/lab_calibration.md): the
// projector lens's radial distortion and a spherical bow of the screen.
//  * k1_P, k2_P: Brown–Conrady radial terms of the projector lens, about the
//    LCD centre, radii normalised by the projector's true focal length in
//    pixels F_P f_P,nominal / pitch; the LCD position is the distorted one,
//    lcd = c + f_px x (1 + k1 r² + k2 r⁴) for the ideal normalised x
//    (optics/distortion.h kBrownConrady with p1 = p2 = k3 = 0, as the rig's
//    projector in sim/lab_rig.h).
//  * kappa_pl = 1 / R: the screen is the sphere of radius R through
//    (0, 0, D_pl) with normal n there, its centre at (0, 0, D_pl) − R n
//    (concave towards the projector, sim/lab_rig.h ScreenShape::kMesh with
//    curvature_radius_m = R); 0 = the plane of eq. 2.5–2.6.
// A null ext pointer is the thesis model; all three zero gives the same
// numbers.
enum LabExtParam : int { kK1P = 0, kK2P, kKappaPl, kLabExtParamCount };
using LabExtParams = std::array<double, kLabExtParamCount>;
const char* LabExtParamName(int index);  // "k1_P", "k2_P", "kappa_pl"
const char* LabExtParamUnit(int index);  // "1", "1", "1/m"

const char* LabParamName(int index);  // "F_P", "F_S", "S_Px", ...
const char* LabParamUnit(int index);  // "1", "m", "rad", "px"

// What the model takes as known: the nominal optics and the pixel grids.
struct LabModelConstants {
  int projector_width_px = 1024;  // section 2.1.3 (NEC LT245)
  int projector_height_px = 768;
  double projector_pitch_m = 6.45e-6;
  double projector_focal_nominal_m = 22.1e-3;
  int sensor_width_px = 2592;  // optics/camera.h defaults (thesis prototype)
  int sensor_height_px = 1944;
  double sensor_pitch_m = 2.2e-6;
  double sensor_focal_nominal_m = 12e-3;
};

// Throws std::invalid_argument naming the parameter for a non-finite value,
// F_P, F_S or D_pl <= 0, or |tilt| >= 90°.
void ValidateLabParams(const LabParams& lp);

// A thesis-like rig for tests and benchmarks: the sensor 15 cm beside the
// projector, turned a few degrees to the screen 1.5 m away, tilted 2–3°,
// F_P = F_S = 1, K = 0.02.
LabParams ExampleLabParams();

namespace lab_detail {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

// R_PS = R1(Φ) R2(Θ) R3(Ψ), active elementary rotations (eq. 2.12).
template <typename T>
Mat3<T> ProjectorFromSensor(const T& phi, const T& theta, const T& psi) {
  using std::cos;
  using std::sin;
  Mat3<T> r1, r2, r3;
  const T c1 = cos(phi), s1 = sin(phi), c2 = cos(theta), s2 = sin(theta), c3 = cos(psi), s3 = sin(psi);
  const T one(1.0), zero(0.0);
  r1 << one, zero, zero, zero, c1, -s1, zero, s1, c1;
  r2 << c2, zero, s2, zero, one, zero, -s2, zero, c2;
  r3 << c3, -s3, zero, s3, c3, zero, zero, zero, one;
  return r1 * r2 * r3;
}

// Screen normal, eq. 2.6: R1(Φ_pl) R2(Θ_pl) ẑ.
template <typename T>
Vec3<T> ScreenNormal(const T& phi_pl, const T& theta_pl) {
  using std::cos;
  using std::sin;
  return Vec3<T>(sin(theta_pl), -sin(phi_pl) * cos(theta_pl), cos(phi_pl) * cos(theta_pl));
}

template <typename T>
T SensorFocalPx(const T* lp, const LabModelConstants& c) {
  return lp[kFS] * (c.sensor_focal_nominal_m / c.sensor_pitch_m);
}

// m = r_ideal / r_distorted for the radial distortion r_d = r (1 + k1 r² + k2 r⁴)
// at squared distorted radius a: Newton on m (1 + k1 m² a + k2 m⁴ a²) = 1,
// a fixed iteration count so that it stays differentiable.
template <typename T>
T RadialIdealOverDistorted(const T& k1, const T& k2, const T& a) {
  T m(1.0);
  for (int iter = 0; iter < 10; ++iter) {
    const T m2a = m * m * a;
    const T g = m * (T(1.0) + k1 * m2a + k2 * m2a * m2a) - T(1.0);
    const T dg = T(1.0) + T(3.0) * k1 * m2a + T(5.0) * k2 * m2a * m2a;
    m = m - g / dg;
  }
  return m;
}

// Ray parameter t where origin + t dir meets the screen: the plane of
// eq. 2.5–2.10 (n·X = D_pl n_z), or with kappa = 1/R != 0 the sphere of
// radius R tangent to that plane at (0, 0, D_pl), by Newton on
// w(t) − h(ρ²(t)) = 0 from the plane's t (w: height along n above the
// tangent point, h(q) = −κ q / (1 + √(1 − κ² q)), the sphere's sag).
template <typename T>
bool ScreenHitT(const Vec3<T>& origin, const Vec3<T>& dir, const Vec3<T>& n, const T& d_pl, const T& kappa,
                bool curved, T* t_out) {
  const Vec3<T> c(T(0.0), T(0.0), d_pl);
  const T dn = dir.dot(n);
  if (dn == T(0.0)) return false;
  T t = (c - origin).dot(n) / dn;  // eq. 2.7–2.10
  if (curved) {
    for (int iter = 0; iter < 6; ++iter) {
      const Vec3<T> rel = origin + t * dir - c;
      const T w = rel.dot(n);
      const T q = rel.squaredNorm() - w * w;
      using std::sqrt;
      const T root = sqrt(T(1.0) - kappa * kappa * q);
      const T h = -kappa * q / (T(1.0) + root);
      const T dh_dq = -kappa / (T(2.0) * root);
      const T dq_dt = T(2.0) * rel.dot(dir) - T(2.0) * w * dn;
      t = t - (w - h) / (dn - dh_dq * dq_dt);
    }
  }
  *t_out = t;
  return t > T(0.0);
}

}  // namespace lab_detail

// What the forward model computes once per parameter set (the rotation, the
// screen normal, ...) so that a fit over many points evaluates the
// trigonometry once (calib/lab_calibration.h).
template <typename T>
struct LabGeometry {
  LabGeometry(const T* lp_in, const LabModelConstants& c_in, const T* ext_in = nullptr)
      : lp(lp_in), ext(ext_in), c(c_in) {
    using namespace lab_detail;
    r_sp = ProjectorFromSensor(lp[kPhiS], lp[kThetaS], lp[kPsiS]).transpose();  // eq. 2.13
    n = ScreenNormal(lp[kPhiPl], lp[kThetaPl]);                                // eq. 2.6
    sp = Vec3<T>(lp[kSPx], lp[kSPy], lp[kSPz]);
    f_p_m = lp[kFP] * c.projector_focal_nominal_m;
    f_s_px = SensorFocalPx(lp, c);
    curved = ext != nullptr;  // also at kappa = 0, so that the derivative in kappa exists
  }
  const T* lp;
  const T* ext;
  const LabModelConstants& c;
  lab_detail::Mat3<T> r_sp;
  lab_detail::Vec3<T> n, sp;
  T f_p_m, f_s_px;
  bool curved = false;
};

// Forward model, eq. 2.1–2.20, on a precomputed geometry.
template <typename T>
bool ForwardIdealSensorPx(const LabGeometry<T>& g, const T& u_px, const T& v_px, T* ideal_px) {
  using namespace lab_detail;
  const LabModelConstants& c = g.c;
  // eq. 2.1–2.4: with tan ρ_P = r / f_P,nominal and tan ρ'_P = tan ρ_P / F_P
  // at fixed θ_P, the ray direction is (x, y, F_P f_P,nominal).
  T x = (u_px - T(0.5 * c.projector_width_px)) * c.projector_pitch_m;
  T y = (v_px - T(0.5 * c.projector_height_px)) * c.projector_pitch_m;
  if (g.ext != nullptr) {  // extended model: the LCD position is the distorted one
    const T m = RadialIdealOverDistorted(g.ext[kK1P], g.ext[kK2P], (x * x + y * y) / (g.f_p_m * g.f_p_m));
    x = x * m;
    y = y * m;
  }
  const Vec3<T> s_p(x, y, g.f_p_m);
  // eq. 2.5–2.10 (t = −d / (s′·n) with d = −D_pl cos Φ_pl cos Θ_pl, docs/thesis-errata.md).
  if (!(s_p.dot(g.n) > T(0.0))) return false;
  T t;
  if (!ScreenHitT(Vec3<T>::Zero().eval(), s_p, g.n, g.lp[kDPl], g.curved ? g.ext[kKappaPl] : T(0.0), g.curved, &t)) {
    return false;
  }
  const Vec3<T> int_p = t * s_p;  // eq. 2.9
  const Vec3<T> int_s = g.r_sp * (int_p - g.sp);  // eq. 2.11–2.13
  if (!(int_s.z() > T(0.0))) return false;
  // eq. 2.14–2.20: tan ρ_S = F_S tan ρ'_S at fixed θ_S, r = f_S,nominal tan ρ_S.
  ideal_px[0] = T(0.5 * c.sensor_width_px) + g.f_s_px * int_s.x() / int_s.z();
  ideal_px[1] = T(0.5 * c.sensor_height_px) + g.f_s_px * int_s.y() / int_s.z();
  return true;
}

// Forward model, eq. 2.1–2.20: the ideal (distortion-free) sensor position,
// in detector pixels, of projector pixel position (u, v). Returns false when
// the projector ray misses the screen plane (t <= 0) or the screen point is
// behind the sensor. ext: the extended model's LabExtParams (nullptr: the thesis model).
template <typename T>
bool ForwardIdealSensorPx(const T* lp, const LabModelConstants& c, const T& u_px, const T& v_px,
                          T* ideal_px, const T* ext = nullptr) {
  return ForwardIdealSensorPx(LabGeometry<T>(lp, c, ext), u_px, v_px, ideal_px);
}

// Eq. 2.21–2.25: the distortion-corrected position of an imaged point.
template <typename T>
void CorrectedFromImagedPx(const T* lp, const LabModelConstants& c, const T* imaged_px, T* corrected_px) {
  const T f_px = lab_detail::SensorFocalPx(lp, c);
  const T sx = imaged_px[0] - lp[kOAx];  // eq. 2.21
  const T sy = imaged_px[1] - lp[kOAy];
  const T r2 = (sx * sx + sy * sy) / (f_px * f_px);  // eq. 2.24 (squared)
  const T g = lp[kK] * (r2 + r2 * r2);               // eq. 2.23
  corrected_px[0] = lp[kOAx] + sx * (T(1.0) + g);    // eq. 2.22, 2.25
  corrected_px[1] = lp[kOAy] + sy * (T(1.0) + g);
}

// The exact inverse of eq. 2.21–2.25: the imaged position whose correction is
// corrected_px. With m = r_imaged / r_corrected, Newton on
// m (1 + K (m² a + m⁴ a²)) = 1, a = r_corrected²; a fixed iteration count
// keeps it differentiable. Converges to machine precision for the |K| <= 1,
// r <= 0.5 range (the mapping is monotonic there).
template <typename T>
void ImagedFromCorrectedPx(const T* lp, const LabModelConstants& c, const T* corrected_px, T* imaged_px) {
  const T f_px = lab_detail::SensorFocalPx(lp, c);
  const T ux = corrected_px[0] - lp[kOAx];
  const T uy = corrected_px[1] - lp[kOAy];
  const T a = (ux * ux + uy * uy) / (f_px * f_px);
  const T k = lp[kK];
  T m(1.0);
  for (int iter = 0; iter < 12; ++iter) {
    const T m2a = m * m * a;
    const T g = m * (T(1.0) + k * (m2a + m2a * m2a)) - T(1.0);
    const T dg = T(1.0) + k * (T(3.0) * m2a + T(5.0) * m2a * m2a);
    m = m - g / dg;
  }
  imaged_px[0] = lp[kOAx] + ux * m;
  imaged_px[1] = lp[kOAy] + uy * m;
}

// Forward model predicting the raw (distorted) centroid: eq. 2.1–2.20, then
// the exact inverse of eq. 2.21–2.25.
template <typename T>
bool ForwardImagedSensorPx(const T* lp, const LabModelConstants& c, const T& u_px, const T& v_px,
                           T* imaged_px, const T* ext = nullptr) {
  T ideal[2];
  if (!ForwardIdealSensorPx(lp, c, u_px, v_px, ideal, ext)) return false;
  ImagedFromCorrectedPx(lp, c, ideal, imaged_px);
  return true;
}

// Inverse model, eq. 2.26–2.29 with the errata (p_S = R_SP (p_pl − S_P);
// ρ_P = atan(F_P tan ρ′_P)): the projector pixel position that the sensor
// images at imaged_px (a raw, distorted position, corrected first by
// eq. 2.21–2.25 as section 2.2.2 says). Returns false when the sensor ray
// misses the screen or the screen point is behind the projector.
template <typename T>
bool InverseProjectorPx(const T* lp, const LabModelConstants& c, const T* imaged_px, T* projector_px,
                        const T* ext = nullptr) {
  using namespace lab_detail;
  T s[2];
  CorrectedFromImagedPx(lp, c, imaged_px, s);
  // eq. 2.14–2.16 with f_S,nominal, then eq. 2.26: tan ρ'_S = tan ρ_S / F_S,
  // i.e. the sensor-frame ray direction (x / f_px, y / f_px, 1).
  const T f_px = SensorFocalPx(lp, c);
  const Vec3<T> d_s((s[0] - T(0.5 * c.sensor_width_px)) / f_px, (s[1] - T(0.5 * c.sensor_height_px)) / f_px,
                    T(1.0));
  const Mat3<T> r_ps = ProjectorFromSensor(lp[kPhiS], lp[kThetaS], lp[kPsiS]);
  const Vec3<T> sp(lp[kSPx], lp[kSPy], lp[kSPz]);
  // eq. 2.27–2.28 (errata: p_S = R_SP (p_pl − S_P)) and eq. 2.7–2.10: the
  // plane in the sensor frame is the same intersection as the plane in the
  // projector frame along the sensor ray S_P + t R_PS d_S, solved there.
  const Vec3<T> d_p = r_ps * d_s;
  const Vec3<T> n = ScreenNormal(lp[kPhiPl], lp[kThetaPl]);
  const bool curved = ext != nullptr;
  T t;
  if (!ScreenHitT(sp, d_p, n, lp[kDPl], curved ? ext[kKappaPl] : T(0.0), curved, &t)) return false;
  const Vec3<T> int_p = sp + t * d_p;
  if (!(int_p.z() > T(0.0))) return false;
  // eq. 2.29 (errata) and eq. 2.3: r = f_P,nominal F_P tan ρ'_P.
  const T scale = lp[kFP] * (c.projector_focal_nominal_m / c.projector_pitch_m);
  T xn = int_p.x() / int_p.z(), yn = int_p.y() / int_p.z();
  if (ext != nullptr) {  // extended model: ideal → distorted LCD position
    const T r2 = xn * xn + yn * yn;
    const T g = T(1.0) + ext[kK1P] * r2 + ext[kK2P] * r2 * r2;
    xn = xn * g;
    yn = yn * g;
  }
  projector_px[0] = T(0.5 * c.projector_width_px) + scale * xn;
  projector_px[1] = T(0.5 * c.projector_height_px) + scale * yn;
  return true;
}

// Unit direction, in the sensor frame, of the screen point that projector
// pixel (u, v) lights (eq. 2.1–2.13): what a perfect star tracker at S_P
// measures. Returns false as ForwardIdealSensorPx does.
bool ForwardSensorDirection(const LabParams& lp, const LabModelConstants& c, double u_px, double v_px,
                            Eigen::Vector3d* direction_sensor);

// Convenience wrappers in double.
bool ForwardIdealSensorPx(const LabParams& lp, const LabModelConstants& c, const Eigen::Vector2d& projector_px,
                          Eigen::Vector2d* ideal_px);
bool ForwardImagedSensorPx(const LabParams& lp, const LabModelConstants& c, const Eigen::Vector2d& projector_px,
                           Eigen::Vector2d* imaged_px);
bool InverseProjectorPx(const LabParams& lp, const LabModelConstants& c, const Eigen::Vector2d& imaged_px,
                        Eigen::Vector2d* projector_px);
// The extended model (ext as LabExtParams).
bool ForwardImagedSensorPx(const LabParams& lp, const LabExtParams& ext, const LabModelConstants& c,
                           const Eigen::Vector2d& projector_px, Eigen::Vector2d* imaged_px);
bool InverseProjectorPx(const LabParams& lp, const LabExtParams& ext, const LabModelConstants& c,
                        const Eigen::Vector2d& imaged_px, Eigen::Vector2d* projector_px);

}  // namespace starsim::calib
