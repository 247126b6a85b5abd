// Gauss–Schreiber oblique stereographic projection (EPSG 9809); see the header.
#include "ssrbias/geo/oblique_stereographic.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Math.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ssrbias::geo {

namespace {

// Longitude difference λ − λ0 reduced to [−180, 180], in radians.
double DeltaLonRad(double lon_deg, double lon0_deg) {
  return GeographicLib::Math::AngDiff(lon0_deg, lon_deg) * kDegToRad;
}

}  // namespace

ObliqueStereographic::ObliqueStereographic(double lat0_deg, double lon0_deg)
    : ObliqueStereographic(GeographicLib::Constants::WGS84_a(), GeographicLib::Constants::WGS84_f(),
                           lat0_deg, lon0_deg) {}

ObliqueStereographic::ObliqueStereographic(double a, double f, double lat0_deg, double lon0_deg)
    : a_(a), f_(f), e2_(f * (2.0 - f)), e_(std::sqrt(f * (2.0 - f))), lat0_deg_(lat0_deg), lon0_deg_(lon0_deg) {
  if (!(std::abs(lat0_deg) < 90.0) || !std::isfinite(lon0_deg))
    throw std::invalid_argument("system.origin = (" + std::to_string(lat0_deg) + ", " +
                                std::to_string(lon0_deg) + "): latitude must be in (-90, 90), longitude finite");
  if (!(a > 0.0) || !(f >= 0.0 && f < 1.0)) throw std::invalid_argument("ObliqueStereographic: bad ellipsoid");
  const double phi0 = lat0_deg * kDegToRad;
  const double s0 = std::sin(phi0);
  const double c0 = std::cos(phi0);
  const double w2 = 1.0 - e2_ * s0 * s0;
  // IOGP GN 7-2, method 9809: n, R = sqrt(ρ0 ν0), χ0 with sin χ0 = sin φ0 / n.
  n_ = std::sqrt(1.0 + e2_ * c0 * c0 * c0 * c0 / (1.0 - e2_));
  R_ = a_ * std::sqrt(1.0 - e2_) / w2;
  sin_chi0_ = s0 / n_;
  cos_chi0_ = std::sqrt((1.0 - sin_chi0_) * (1.0 + sin_chi0_));
  // asinh(tan χ0) = n ψ(φ0) + ln(c)/2  ⇒  ln(c)/2.
  half_ln_c_ = std::atanh(sin_chi0_) - n_ * Psi(lat0_deg);
}

double ObliqueStereographic::Psi(double lat_deg) const {
  if (e2_ == 0.0) return std::asinh(std::tan(lat_deg * kDegToRad));
  // A GeographicLib::Ellipsoid per call would be wasteful; WGS-84's is static.
  if (a_ == GeographicLib::Constants::WGS84_a() && f_ == GeographicLib::Constants::WGS84_f())
    return GeographicLib::Ellipsoid::WGS84().IsometricLatitude(lat_deg) * kDegToRad;
  const GeographicLib::Ellipsoid ell(a_, f_);
  return ell.IsometricLatitude(lat_deg) * kDegToRad;
}

Vec2 ObliqueStereographic::Forward(double lat_deg, double lon_deg) const {
  return ForwardWithDerivatives(lat_deg, lon_deg).p;
}

PlanePoint ObliqueStereographic::ForwardWithDerivatives(double lat_deg, double lon_deg) const {
  const double phi = lat_deg * kDegToRad;
  // (1) ellipsoid → Gauss sphere.
  const double psi_s = n_ * Psi(lat_deg) + half_ln_c_;  // isometric latitude on the sphere
  const double sin_chi = std::tanh(psi_s);
  const double cos_chi = 1.0 / std::cosh(psi_s);
  const double lam = n_ * DeltaLonRad(lon_deg, lon0_deg_);
  const double sl = std::sin(lam);
  const double cl = std::cos(lam);
  // (2) oblique stereographic on the sphere, k0 = 1.
  const double B = 1.0 + sin_chi * sin_chi0_ + cos_chi * cos_chi0_ * cl;
  const double nx = cos_chi * sl;
  const double ny = sin_chi * cos_chi0_ - cos_chi * sin_chi0_ * cl;
  const double k = 2.0 * R_ / B;
  PlanePoint out;
  out.p = Vec2(k * nx, k * ny);

  // Derivatives. dχ/dφ = cos χ · n · dψ/dφ, dψ/dφ = M/(N cos φ) = (1 − e²)/((1 − e² sin²φ) cos φ).
  const double sphi = std::sin(phi);
  const double dpsi_dphi = (1.0 - e2_) / ((1.0 - e2_ * sphi * sphi) * std::cos(phi));
  const double dchi_dphi = cos_chi * n_ * dpsi_dphi;
  const double B_chi = cos_chi * sin_chi0_ - sin_chi * cos_chi0_ * cl;
  const double B_lam = -cos_chi * cos_chi0_ * sl;
  const double nx_chi = -sin_chi * sl;
  const double nx_lam = cos_chi * cl;
  const double ny_chi = cos_chi * cos_chi0_ + sin_chi * sin_chi0_ * cl;
  const double ny_lam = cos_chi * sin_chi0_ * sl;
  const double q = 2.0 * R_ / (B * B);
  const Vec2 p_chi(q * (nx_chi * B - nx * B_chi), q * (ny_chi * B - ny * B_chi));
  const Vec2 p_lam(q * (nx_lam * B - nx * B_lam), q * (ny_lam * B - ny * B_lam));
  out.dp_dlat = p_chi * dchi_dphi;
  out.dp_dlon = p_lam * n_;
  return out;
}

void ObliqueStereographic::Reverse(const Vec2& p, double* lat_deg, double* lon_deg) const {
  const double rho = p.norm();
  double sin_chi, lam;
  if (rho == 0.0) {
    sin_chi = sin_chi0_;
    lam = 0.0;
  } else {
    // Inverse stereographic on the sphere (Snyder eqs 20-14, 20-15, 21-15).
    const double c = 2.0 * std::atan2(rho, 2.0 * R_);
    const double sc = std::sin(c);
    const double cc = std::cos(c);
    sin_chi = cc * sin_chi0_ + p.y() * sc * cos_chi0_ / rho;
    lam = std::atan2(p.x() * sc, rho * cos_chi0_ * cc - p.y() * sin_chi0_ * sc);
  }
  sin_chi = std::clamp(sin_chi, -1.0, 1.0);
  const double psi = (std::atanh(sin_chi) - half_ln_c_) / n_;
  double lat;
  if (e2_ == 0.0) {
    lat = std::atan(std::sinh(psi)) * kRadToDeg;
  } else if (a_ == GeographicLib::Constants::WGS84_a() && f_ == GeographicLib::Constants::WGS84_f()) {
    lat = GeographicLib::Ellipsoid::WGS84().InverseIsometricLatitude(psi * kRadToDeg);
  } else {
    lat = GeographicLib::Ellipsoid(a_, f_).InverseIsometricLatitude(psi * kRadToDeg);
  }
  *lat_deg = lat;
  *lon_deg = GeographicLib::Math::AngNormalize(lon0_deg_ + lam / n_ * kRadToDeg);
}

double ObliqueStereographic::Scale(double lat_deg, double lon_deg) const {
  // |∂p/∂φ| / M: plane length per ellipsoid length along the meridian.
  const PlanePoint d = ForwardWithDerivatives(lat_deg, lon_deg);
  const double s = std::sin(lat_deg * kDegToRad);
  const double w = std::sqrt(1.0 - e2_ * s * s);
  const double M = a_ * (1.0 - e2_) / (w * w * w);
  return d.dp_dlat.norm() / M;
}

double ObliqueStereographic::Convergence(double lat_deg, double lon_deg) const {
  // True north is the direction of ∂p/∂φ; its grid bearing is atan2(x, y) = −γ.
  const PlanePoint d = ForwardWithDerivatives(lat_deg, lon_deg);
  return -std::atan2(d.dp_dlat.x(), d.dp_dlat.y());
}

}  // namespace ssrbias::geo
