#pragma once
/// How uncertain a fitted ellipse is: the σ_c and σ_l of the paper's equation 3.
///
/// An ellipse fitted to n edge points with independent errors of σ_p px
/// (perpendicular to the boundary) has, to first order, a centre error of
/// σ_c = g_c σ_p / √n per axis and semi-axis errors of σ_l = g_l σ_p / √n (for
/// a circle, g_c = g_l = √2). σ_p is estimated per ellipse from its own fit
/// residual (never below `min_edge_sigma`, which stands for the pixelisation
/// error that a residual under-reports); the gains and the floor were measured
/// on synthetic images (tests/vision/noise_model_test.cpp, docs/vision.md).

#include <algorithm>
#include <cmath>

namespace landing::vision {

struct NoiseModel {
  double center_gain = 1.6;      ///< g_c, measured
  double axis_gain = 2.55;       ///< g_l, measured
  double min_edge_sigma = 0.04;  ///< least σ_p [px]
  double floor = 0.004;          ///< added in quadrature: what no edge statistics show [px]

  double edge_sigma(double rms_residual, int points) const {
    const double n = std::max(points, 6);
    return std::max(min_edge_sigma, rms_residual * std::sqrt(n / (n - 5)));
  }
  double sigma_center(double rms_residual, int points) const {
    return std::hypot(
        floor, center_gain * edge_sigma(rms_residual, points) / std::sqrt(std::max(points, 1)));
  }
  double sigma_axis(double rms_residual, int points) const {
    return std::hypot(
        floor, axis_gain * edge_sigma(rms_residual, points) / std::sqrt(std::max(points, 1)));
  }
};

}  // namespace landing::vision
