#pragma once
/// The pad as a printable 1:1 SVG drawing.

#include <landing/pad.hpp>

#include <string>

namespace sim_camera {

/// An SVG document of `pad` at 1:1 in millimetres (width/height attributes in
/// mm, viewBox in mm): the white square (outlined thinly in grey, for cutting),
/// one <circle> per black disc and one per white inner disc, a scale bar, and
/// the pad's name and dimensions as text below the square. The drawing shows the
/// printed face from above: pad +x to the right, +y up the page.
std::string pad_svg(const landing::Pad& pad);

}  // namespace sim_camera
