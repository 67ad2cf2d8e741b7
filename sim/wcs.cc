#include "core/units.h"
#include "sim/wcs.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

namespace starsim::sim {
namespace {


struct Term {
  int p, q;
};

std::vector<Term> SipTerms(int order, int min_total) {
  std::vector<Term> terms;
  for (int total = min_total; total <= order; ++total) {
    for (int p = total; p >= 0; --p) terms.push_back({p, total - p});
  }
  return terms;
}

// Least-squares polynomial fit of (du, dv) = F(u, v) over samples; variables
// scaled by `scale` for conditioning. Returns coefficients for unscaled u, v
// and the max residual.
double FitPolynomial(const std::vector<Eigen::Vector2d>& in, const std::vector<Eigen::Vector2d>& out,
                     const std::vector<Term>& terms, double scale, Eigen::VectorXd* coef_u,
                     Eigen::VectorXd* coef_v) {
  const int n = static_cast<int>(in.size()), m = static_cast<int>(terms.size());
  Eigen::MatrixXd A(n, m);
  Eigen::MatrixXd b(n, 2);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) {
      A(i, k) = std::pow(in[i].x() / scale, terms[k].p) * std::pow(in[i].y() / scale, terms[k].q);
    }
    b.row(i) = out[i].transpose();
  }
  const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
  const Eigen::MatrixXd residual = A * x - b;
  double max_res = 0.0;
  for (int i = 0; i < n; ++i) max_res = std::max(max_res, residual.row(i).norm());
  coef_u->resize(m);
  coef_v->resize(m);
  for (int k = 0; k < m; ++k) {
    const double s = std::pow(scale, terms[k].p + terms[k].q);
    (*coef_u)[k] = x(k, 0) / s;
    (*coef_v)[k] = x(k, 1) / s;
  }
  return max_res;
}

void AddSipCards(const std::string& prefix, int order, const std::vector<Term>& terms,
                 const Eigen::VectorXd& cu, const Eigen::VectorXd& cv,
                 std::vector<detector::FitsCard>* cards) {
  const std::string a = prefix.empty() ? "A" : "AP", b = prefix.empty() ? "B" : "BP";
  cards->push_back({a + "_ORDER", int64_t{order}, "SIP polynomial order, axis 1"});
  for (size_t k = 0; k < terms.size(); ++k) {
    cards->push_back({a + "_" + std::to_string(terms[k].p) + "_" + std::to_string(terms[k].q), cu[k], ""});
  }
  cards->push_back({b + "_ORDER", int64_t{order}, "SIP polynomial order, axis 2"});
  for (size_t k = 0; k < terms.size(); ++k) {
    cards->push_back({b + "_" + std::to_string(terms[k].p) + "_" + std::to_string(terms[k].q), cv[k], ""});
  }
}

}  // namespace

std::vector<detector::FitsCard> MakeWcsCards(const optics::Camera& camera, const Attitude& attitude,
                                             int origin_x_px, int origin_y_px, WcsSummary* summary) {
  const Eigen::Matrix3d& R = attitude.R_sensor_from_icrs();
  const Eigen::Vector2d pp = camera.principal_point_px();
  const bool sip = !camera.distortion().is_identity();
  // CRPIX: where the principal ray lands (the principal point, moved by the
  // distortion if its centre is elsewhere).
  const Eigen::Vector2d crpix_px = camera.distortion().DistortedFromIdeal(pp);
  const Eigen::Vector3d b = R.transpose() * Eigen::Vector3d::UnitZ();
  double ra, dec;
  RaDecFromUnitVector(b, &ra, &dec);
  const Eigen::Vector3d e(-std::sin(ra), std::cos(ra), 0.0);
  const Eigen::Vector3d n = b.cross(e);
  const Eigen::Vector3d xs = R.row(0).transpose(), ys = R.row(1).transpose();
  const double s = kDegPerRad / camera.focal_length_px();

  std::vector<detector::FitsCard> cards;
  cards.push_back({"WCSAXES", int64_t{2}, "two image axes"});
  cards.push_back({"CTYPE1", std::string(sip ? "RA---TAN-SIP" : "RA---TAN"), "gnomonic projection"});
  cards.push_back({"CTYPE2", std::string(sip ? "DEC--TAN-SIP" : "DEC--TAN"), "gnomonic projection"});
  cards.push_back({"RADESYS", std::string("ICRS"), "celestial reference system"});
  cards.push_back({"EQUINOX", 2000.0, "catalog epoch J2000.0"});
  cards.push_back({"CUNIT1", std::string("deg"), ""});
  cards.push_back({"CUNIT2", std::string("deg"), ""});
  cards.push_back({"CRVAL1", ra * kDegPerRad, "RA of the principal ray [deg]"});
  cards.push_back({"CRVAL2", dec * kDegPerRad, "Dec of the principal ray [deg]"});
  cards.push_back({"CRPIX1", crpix_px.x() + 0.5 - origin_x_px, "FITS pixel = starsim x_px + 0.5"});
  cards.push_back({"CRPIX2", crpix_px.y() + 0.5 - origin_y_px, "FITS pixel = starsim y_px + 0.5"});
  cards.push_back({"CD1_1", s * xs.dot(e), "[deg/px]"});
  cards.push_back({"CD1_2", s * ys.dot(e), "[deg/px]"});
  cards.push_back({"CD2_1", s * xs.dot(n), "[deg/px]"});
  cards.push_back({"CD2_2", s * ys.dot(n), "[deg/px]"});

  WcsSummary local;
  if (sip) {
    const auto& params = camera.distortion().params();
    const int order = params.model == optics::DistortionModel::kThesisRadial ? 5 : 7;
    // Samples over the detector and a margin: distorted offsets u (from
    // CRPIX) and ideal offsets U (from the principal point).
    std::vector<Eigen::Vector2d> u, du, U, dU;
    const int kGrid = 41;
    const double w = camera.params().width_px, h = camera.params().height_px;
    for (int j = 0; j < kGrid; ++j) {
      for (int i = 0; i < kGrid; ++i) {
        const Eigen::Vector2d d_px(-0.02 * w + 1.04 * w * i / (kGrid - 1), -0.02 * h + 1.04 * h * j / (kGrid - 1));
        const Eigen::Vector2d ideal = camera.distortion().IdealFromDistorted(d_px);
        u.push_back(d_px - crpix_px);
        du.push_back((ideal - pp) - (d_px - crpix_px));
        U.push_back(ideal - pp);
        dU.push_back((d_px - crpix_px) - (ideal - pp));
      }
    }
    const double scale = 0.5 * std::max(w, h);
    const auto fwd_terms = SipTerms(order, 1);
    const auto inv_terms = SipTerms(order, 0);
    Eigen::VectorXd au, av, apu, apv;
    local.sip = true;
    local.sip_order = order;
    local.max_forward_residual_px = FitPolynomial(u, du, fwd_terms, scale, &au, &av);
    local.max_inverse_residual_px = FitPolynomial(U, dU, inv_terms, scale, &apu, &apv);
    AddSipCards("", order, fwd_terms, au, av, &cards);
    AddSipCards("P", order, inv_terms, apu, apv, &cards);
    char note[80];
    std::snprintf(note, sizeof note, "SIP fit max residual fwd %.2e px inv %.2e px",
                  local.max_forward_residual_px, local.max_inverse_residual_px);
    cards.push_back({"COMMENT", std::string(note), ""});
  }
  if (summary) *summary = local;
  return cards;
}

}  // namespace starsim::sim
