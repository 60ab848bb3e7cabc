#include <sim_camera/pad_svg.hpp>

#include <cmath>
#include <cstdio>

namespace sim_camera {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string mm(double v) {
  char buf[320];  // the longest "%.3f" of a double: 309 digits, sign, point, 3 decimals
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

std::string pad_svg(const landing::Pad& pad) {
  const double size = pad.size() * 1000;  // [mm]
  const double margin = std::max(20.0, 0.03 * size);
  const double band = std::max(40.0, 0.06 * size);  // below the square: scale bar and text
  const double width = size + 2 * margin, height = size + 2 * margin + band;
  // Pad frame [m] → drawing [mm]: x to the right, y up the page.
  auto X = [&](double x) { return margin + size / 2 + 1000 * x; };
  auto Y = [&](double y) { return margin + size / 2 - 1000 * y; };

  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + mm(width) +
       "mm\" height=\"" + mm(height) + "mm\" viewBox=\"0 0 " + mm(width) + " " + mm(height) +
       "\">\n";
  s += "  <title>" + xml_escape(pad.name()) + " landing pad, 1:1</title>\n";
  s += "  <desc>Units: millimetres. Print at 100 % (no scaling); check the scale bar. The printed "
       "face seen from "
       "above: pad +x to the right, +y up.</desc>\n";
  s += "  <rect id=\"square\" x=\"" + mm(margin) + "\" y=\"" + mm(margin) + "\" width=\"" +
       mm(size) + "\" height=\"" + mm(size) +
       "\" fill=\"#ffffff\" stroke=\"#a0a0a0\" stroke-width=\"0.3\"/>\n";
  s += "  <g id=\"discs\" fill=\"#000000\">\n";
  for (const landing::PadDisc& d : pad.discs())
    s += "    <circle id=\"disc_" + std::to_string(d.triplet) + "_" + std::to_string(d.index) +
         "\" cx=\"" + mm(X(d.center.x())) + "\" cy=\"" + mm(Y(d.center.y())) + "\" r=\"" +
         mm(1000 * d.radius) + "\"/>\n";
  s += "  </g>\n  <g id=\"codes\" fill=\"#ffffff\">\n";
  for (const landing::PadDisc& d : pad.discs())
    if (d.inner_radius > 0)
      s += "    <circle id=\"code_" + std::to_string(d.triplet) + "_" + std::to_string(d.index) +
           "\" cx=\"" + mm(X(d.center.x())) + "\" cy=\"" + mm(Y(d.center.y())) + "\" r=\"" +
           mm(1000 * d.inner_radius) + "\"/>\n";
  s += "  </g>\n";

  // Scale bar: the longest of 1-2-5 steps within 40 % of the square, in five
  // alternating black and white segments.
  double bar = 1;
  for (double decade = 1; decade <= 1e6; decade *= 10)
    for (double step : {1.0, 2.0, 5.0})
      if (step * decade <= 0.4 * size) bar = step * decade;
  const double bar_h = std::max(2.0, band * 0.12), bar_y = margin + size + margin * 0.5,
               x0 = margin;
  s += "  <g id=\"scale_bar\" stroke=\"#000000\" stroke-width=\"0.3\">\n";
  for (int i = 0; i < 5; ++i)
    s += "    <rect x=\"" + mm(x0 + i * bar / 5) + "\" y=\"" + mm(bar_y) + "\" width=\"" +
         mm(bar / 5) + "\" height=\"" + mm(bar_h) + "\" fill=\"" + (i % 2 ? "#ffffff" : "#000000") +
         "\"/>\n";
  s += "  </g>\n";
  const double font = std::max(3.0, band * 0.16);
  s += "  <text x=\"" + mm(x0) + "\" y=\"" + mm(bar_y + bar_h + 1.2 * font) +
       "\" font-family=\"sans-serif\" font-size=\"" + mm(font) + "\">0 — " + mm(bar) +
       " mm</text>\n";
  double r_min = 1e9, r_max = 0;
  for (const landing::PadDisc& d : pad.discs()) {
    r_min = std::min(r_min, d.radius);
    r_max = std::max(r_max, d.radius);
  }
  s += "  <text id=\"label\" x=\"" + mm(x0 + bar + 3 * font) + "\" y=\"" + mm(bar_y + bar_h) +
       "\" font-family=\"sans-serif\" font-size=\"" + mm(font) + "\">pad " +
       xml_escape(pad.name()) + ": " + mm(size) + " mm × " + mm(size) + " mm, " +
       std::to_string(pad.triplets().size()) + " triplets, " + std::to_string(pad.discs().size()) +
       " discs of radius " + mm(1000 * r_min) + "–" + mm(1000 * r_max) +
       " mm. Print at 1:1.</text>\n";
  s += "</svg>\n";
  return s;
}

}  // namespace sim_camera
