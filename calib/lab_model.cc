#include "core/units.h"
#include "calib/lab_model.h"

#include <stdexcept>

namespace starsim::calib {

namespace {

struct ParamInfo {
  const char* name;
  const char* unit;
};

constexpr ParamInfo kInfo[kLabParamCount] = {
    {"F_P", "1"},      {"F_S", "1"},       {"S_Px", "m"},   {"S_Py", "m"},   {"S_Pz", "m"},
    {"Phi_s", "rad"},  {"Theta_s", "rad"}, {"Psi_s", "rad"}, {"Phi_pl", "rad"}, {"Theta_pl", "rad"},
    {"D_pl", "m"},     {"OA_x", "px"},     {"OA_y", "px"},  {"K", "1"},
};

constexpr ParamInfo kExtInfo[kLabExtParamCount] = {{"k1_P", "1"}, {"k2_P", "1"}, {"kappa_pl", "1/m"}};

}  // namespace

const char* LabExtParamName(int index) { return (index >= 0 && index < kLabExtParamCount) ? kExtInfo[index].name : "?"; }
const char* LabExtParamUnit(int index) { return (index >= 0 && index < kLabExtParamCount) ? kExtInfo[index].unit : "?"; }

const char* LabParamName(int index) { return (index >= 0 && index < kLabParamCount) ? kInfo[index].name : "?"; }
const char* LabParamUnit(int index) { return (index >= 0 && index < kLabParamCount) ? kInfo[index].unit : "?"; }

LabParams ExampleLabParams() {
  LabParams lp{};
  lp[kFP] = 1.0;
  lp[kFS] = 1.0;
  lp[kSPx] = 0.15;
  lp[kSPy] = 0.05;
  lp[kSPz] = 0.02;
  lp[kPhiS] = 1.8 * kRadPerDeg;
  lp[kThetaS] = -5.5 * kRadPerDeg;
  lp[kPsiS] = 0.7 * kRadPerDeg;
  lp[kPhiPl] = 2.0 * kRadPerDeg;
  lp[kThetaPl] = -3.0 * kRadPerDeg;
  lp[kDPl] = 1.5;
  lp[kOAx] = 1310.0;
  lp[kOAy] = 960.0;
  lp[kK] = 0.02;
  return lp;
}

void ValidateLabParams(const LabParams& lp) {
  for (int i = 0; i < kLabParamCount; ++i) {
    if (!std::isfinite(lp[i])) throw std::invalid_argument(std::string("lab parameter ") + kInfo[i].name + " is not finite");
  }
  if (lp[kFP] <= 0.0) throw std::invalid_argument("lab parameter F_P must be > 0");
  if (lp[kFS] <= 0.0) throw std::invalid_argument("lab parameter F_S must be > 0");
  if (lp[kDPl] <= 0.0) throw std::invalid_argument("lab parameter D_pl must be > 0 (screen in front of the projector)");
  if (std::fabs(lp[kPhiPl]) >= M_PI / 2 || std::fabs(lp[kThetaPl]) >= M_PI / 2) {
    throw std::invalid_argument("lab parameters Phi_pl, Theta_pl must lie in (-90°, 90°)");
  }
}

bool ForwardSensorDirection(const LabParams& lp, const LabModelConstants& c, double u_px, double v_px,
                            Eigen::Vector3d* direction_sensor) {
  Eigen::Vector2d ideal;
  if (!ForwardIdealSensorPx(lp, c, Eigen::Vector2d(u_px, v_px), &ideal)) return false;
  const double f_px = lab_detail::SensorFocalPx(lp.data(), c);
  *direction_sensor = Eigen::Vector3d((ideal.x() - 0.5 * c.sensor_width_px) / f_px,
                                      (ideal.y() - 0.5 * c.sensor_height_px) / f_px, 1.0)
                          .normalized();
  return true;
}

bool ForwardIdealSensorPx(const LabParams& lp, const LabModelConstants& c, const Eigen::Vector2d& projector_px,
                          Eigen::Vector2d* ideal_px) {
  return ForwardIdealSensorPx<double>(lp.data(), c, projector_px.x(), projector_px.y(), ideal_px->data());
}

bool ForwardImagedSensorPx(const LabParams& lp, const LabModelConstants& c, const Eigen::Vector2d& projector_px,
                           Eigen::Vector2d* imaged_px) {
  return ForwardImagedSensorPx<double>(lp.data(), c, projector_px.x(), projector_px.y(), imaged_px->data());
}

bool InverseProjectorPx(const LabParams& lp, const LabModelConstants& c, const Eigen::Vector2d& imaged_px,
                        Eigen::Vector2d* projector_px) {
  return InverseProjectorPx<double>(lp.data(), c, imaged_px.data(), projector_px->data());
}

bool ForwardImagedSensorPx(const LabParams& lp, const LabExtParams& ext, const LabModelConstants& c,
                           const Eigen::Vector2d& projector_px, Eigen::Vector2d* imaged_px) {
  return ForwardImagedSensorPx<double>(lp.data(), c, projector_px.x(), projector_px.y(), imaged_px->data(), ext.data());
}

bool InverseProjectorPx(const LabParams& lp, const LabExtParams& ext, const LabModelConstants& c,
                        const Eigen::Vector2d& imaged_px, Eigen::Vector2d* projector_px) {
  return InverseProjectorPx<double>(lp.data(), c, imaged_px.data(), projector_px->data(), ext.data());
}

}  // namespace starsim::calib
