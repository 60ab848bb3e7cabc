#include <landing/angles.hpp>
#include <landing/pad.hpp>

#include <landing/data_paths.hpp>

#include <alight/checks.hpp>

#include <tinyxml2.h>

#include <cmath>
#include <numbers>
#include <sstream>

namespace landing {
namespace {

std::optional<std::vector<double>> numbers(const char* text) {
  std::vector<double> v;
  std::istringstream in(text ? text : "");
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    double x = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
  }
  return v;
}

std::string at(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

bool check_attributes(const tinyxml2::XMLElement& e, const std::vector<std::string>& allowed, const std::string& path,
                      std::string& error) {
  for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
    bool ok = false;
    for (const std::string& n : allowed) ok = ok || n == a->Name();
    if (!ok) {
      std::string list;
      for (const std::string& n : allowed) list += (list.empty() ? "" : ", ") + n;
      error = at(path, e.GetLineNum()) + "<" + e.Name() + ">: unknown attribute '" + a->Name() + "' (allowed: " + list + ")";
      return false;
    }
  }
  for (const std::string& n : allowed)
    if (!e.Attribute(n.c_str())) {
      error = at(path, e.GetLineNum()) + "<" + e.Name() + ">: missing attribute '" + n + "'";
      return false;
    }
  return true;
}

/// One number of `attr` within `bounds` [m].
bool length(const tinyxml2::XMLElement& e, const char* attr, const alight::Bounds& bounds, double& out,
            const std::string& path, std::string& error) {
  auto v = numbers(e.Attribute(attr));
  if (!v || v->size() != 1) {
    error = at(path, e.GetLineNum()) + "<" + e.Name() + ">: " + attr + " must be one number, not '" +
            (e.Attribute(attr) ? e.Attribute(attr) : "") + "'";
    return false;
  }
  if (auto err = bounds.check((*v)[0])) {
    error = at(path, e.GetLineNum()) + "<" + e.Name() + ">: " + attr + ": " + *err + " m";
    return false;
  }
  out = (*v)[0];
  return true;
}

std::array<int, 3> rotated(const std::array<int, 3>& c, int by) { return {c[by % 3], c[(by + 1) % 3], c[(by + 2) % 3]}; }

}  // namespace

std::optional<Pad> Pad::parse(const std::string& xml, const std::string& path, std::string& error) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    error = at(path, doc.ErrorLineNum()) + "malformed XML: " + doc.ErrorName();
    return std::nullopt;
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "pad") {
    error = at(path, root ? root->GetLineNum() : 1) + "the root element must be <pad>";
    return std::nullopt;
  }
  if (!check_attributes(*root, {"name", "size_m", "inner_ratios"}, path, error)) return std::nullopt;
  Pad pad;
  pad.name_ = root->Attribute("name");
  if (!length(*root, "size_m", alight::Bounds::above(0, Pad::kMaxSize), pad.size_, path, error)) return std::nullopt;
  auto ratios = numbers(root->Attribute("inner_ratios"));
  if (!ratios || ratios->empty() || (*ratios)[0] != 0) {
    error = at(path, root->GetLineNum()) + "inner_ratios must be numbers starting with 0 (code 0: solid disc)";
    return std::nullopt;
  }
  for (size_t i = 1; i < ratios->size(); ++i)
    if (!((*ratios)[i] > (*ratios)[i - 1]) || (*ratios)[i] >= 0.9) {
      error = at(path, root->GetLineNum()) + "inner_ratios must increase and stay below 0.9 (a ring must remain)";
      return std::nullopt;
    }
  pad.inner_ratios_ = *ratios;

  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) != "triplet") {
      error = at(path, e->GetLineNum()) + "unknown element <" + e->Name() + "> (allowed in <pad>: triplet)";
      return std::nullopt;
    }
    if (!check_attributes(*e, {"disc_radius_m", "side_m", "rotation_deg", "codes"}, path, error)) return std::nullopt;
    PadTriplet t;
    t.id = static_cast<int>(pad.triplets_.size());
    double rotation_deg = 0;
    if (pad.triplets_.size() == kMaxTriplets) {
      error = at(path, e->GetLineNum()) + "a pad has at most " + std::to_string(kMaxTriplets) + " triplets";
      return std::nullopt;
    }
    const alight::Bounds lengths = alight::Bounds::above(0, Pad::kMaxSize);
    if (!length(*e, "disc_radius_m", lengths, t.disc_radius, path, error) ||
        !length(*e, "side_m", lengths, t.side, path, error))
      return std::nullopt;
    auto rot = numbers(e->Attribute("rotation_deg"));
    if (!rot || rot->size() != 1) {
      error = at(path, e->GetLineNum()) + "<triplet>: rotation_deg must be one number";
      return std::nullopt;
    }
    rotation_deg = (*rot)[0];
    auto codes = numbers(e->Attribute("codes"));
    if (!codes || codes->size() != 3) {
      error = at(path, e->GetLineNum()) + "<triplet>: codes must be three integers";
      return std::nullopt;
    }
    for (int j = 0; j < 3; ++j) {
      double c = (*codes)[j];
      if (c != std::floor(c) || c < 0 || c >= static_cast<double>(pad.inner_ratios_.size())) {
        error = at(path, e->GetLineNum()) + "<triplet>: code " + alight::short_number(c) + " is not an index into inner_ratios";
        return std::nullopt;
      }
      t.codes[j] = static_cast<int>(c);
    }
    t.circumradius = t.side / std::sqrt(3.0);
    t.rotation = rotation_deg * landing::kDeg;
    for (int j = 0; j < 3; ++j) {
      double phi = std::numbers::pi / 2 + j * 2 * std::numbers::pi / 3 + t.rotation;
      PadDisc& d = t.discs[j];
      d.triplet = t.id;
      d.index = j;
      d.center = {t.circumradius * std::cos(phi), t.circumradius * std::sin(phi)};
      d.radius = t.disc_radius;
      d.code = t.codes[j];
      d.inner_radius = pad.inner_ratios_[t.codes[j]] * t.disc_radius;
    }
    // The code read counter-clockwise must fix which disc is disc 0.
    for (int by = 1; by < 3; ++by)
      if (rotated(t.codes, by) == t.codes) {
        error = at(path, e->GetLineNum()) + "<triplet>: codes " + std::to_string(t.codes[0]) + " " +
                std::to_string(t.codes[1]) + " " + std::to_string(t.codes[2]) +
                " read the same after a rotation: disc 0 could not be told apart";
        return std::nullopt;
      }
    for (const PadTriplet& other : pad.triplets_)
      for (int by = 0; by < 3; ++by)
        if (rotated(t.codes, by) == other.codes) {
          error = at(path, e->GetLineNum()) + "<triplet>: its codes are those of triplet " + std::to_string(other.id) +
                  " up to rotation: the two could not be told apart";
          return std::nullopt;
        }
    pad.triplets_.push_back(t);
  }
  if (pad.triplets_.empty()) {
    error = at(path, root->GetLineNum()) + "a pad needs at least one <triplet>";
    return std::nullopt;
  }
  std::vector<PadDisc> all = pad.discs();
  for (size_t a = 0; a < all.size(); ++a)
    for (size_t b = a + 1; b < all.size(); ++b) {
      double gap = (all[a].center - all[b].center).norm() - all[a].radius - all[b].radius;
      if (gap <= 0) {
        error = path + ": disc " + std::to_string(all[a].index) + " of triplet " + std::to_string(all[a].triplet) +
                " overlaps disc " + std::to_string(all[b].index) + " of triplet " + std::to_string(all[b].triplet);
        return std::nullopt;
      }
    }
  if (pad.extent() > pad.size_ / 2) {
    error = path + ": the discs reach " + alight::short_number(pad.extent()) + " m from the centre, beyond the " +
            alight::short_number(pad.size_) + " m square";
    return std::nullopt;
  }
  return pad;
}

std::optional<Pad> Pad::load(const std::string& path, std::string& error) {
  std::string reason;
  const std::optional<std::string> text = alight::read_file(path, alight::kMaxTextFileBytes, reason);
  if (!text) {
    error = path + ": cannot read pad file: " + reason;
    return std::nullopt;
  }
  return parse(*text, path, error);
}

std::string Pad::default_path() { return data_file("pads", "witas5.xml"); }

std::vector<PadDisc> Pad::discs() const {
  std::vector<PadDisc> v;
  for (const PadTriplet& t : triplets_) v.insert(v.end(), t.discs.begin(), t.discs.end());
  return v;
}

double Pad::extent() const {
  double r = 0;
  for (const PadDisc& d : discs()) r = std::max(r, d.center.norm() + d.radius);
  return r;
}

}  // namespace landing
