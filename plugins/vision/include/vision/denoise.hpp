#pragma once
/// A frame's noise, and a smoothing for frames too noisy to trace: in a dim
/// or noisy frame (a camera's gain up, dusk) the threshold cuts through the
/// noise of flat regions, and the discs' outlines fray into hundreds of
/// pieces that no ellipse fits.

#include <vision/image_view.hpp>

#include <cstdint>
#include <vector>

namespace landing::vision {

/// The noise's σ [grey levels]: from neighbouring pixels' differences d over
/// a regular subsample, σ = 1.4826 median|d| / √2 (the median ignores the few
/// differences that cross edges). A noise-free frame reads about 0.
double noise_sigma(const GreyView& image);

/// `image` smoothed by the binomial kernel [1 4 6 4 1]/16 across and down
/// (a Gaussian of σ = 1 px) into `out` (resized; its view returned). The edges'
/// blur grows by the same σ, which the detector measures with the rest.
GreyView smooth(const GreyView& image, std::vector<uint8_t>& out, std::vector<uint16_t>& scratch);

}  // namespace landing::vision
