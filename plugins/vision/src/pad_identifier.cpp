#include <vision/pad_identifier.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace landing::vision {
namespace {

struct Disc {
  int ellipse = -1;
  Ellipse geometry;       // of the black disc (scaled from the hole for stand-ins)
  bool stand_in = false;  // a hole seen without its disc
  int hole = -1;          // attached hole ellipse
  double ratio = 0;       // √(area of hole / area of disc)
  uint32_t codes = 0;     // bit c: code c is possible
  bool certain = false;
};

struct Triple {
  std::array<int, 3> disc;  // indices into `discs`, in the pad's counter-clockwise order
  double size = 0;
};

bool resolvable(double ratio, double semi_minor, const IdentifierOptions& o) {
  return ratio * semi_minor >= o.min_hole_px && (1 - ratio) * semi_minor >= o.min_ring_px;
}

double ratio_tolerance(double semi_minor) {
  return 0.07 + 0.5 / std::max(semi_minor, 1.0);
}

/// The codes a disc may carry given what is seen inside it.
void read_codes(Disc& d, const Pad& pad, const IdentifierOptions& o) {
  const Ellipse& e = d.geometry;
  const auto& ratios = pad.inner_ratios();
  if (d.stand_in) return;
  d.codes = 0;
  if (d.hole >= 0) {
    for (size_t c = 1; c < ratios.size(); ++c)
      if (std::abs(d.ratio - ratios[c]) <= ratio_tolerance(e.b)) d.codes |= 1u << c;
  } else {
    d.codes = 1;  // solid
    for (size_t c = 1; c < ratios.size(); ++c)
      if (!resolvable(ratios[c], e.b, o)) d.codes |= 1u << c;
  }
  d.certain = d.codes != 0 && (d.codes & (d.codes - 1)) == 0;
}

/// Whether the pad circle (c, r) appears entirely inside the image.
bool in_image(const CameraModel& cam, const PadPose& pose, const Eigen::Matrix3d& R,
              const Eigen::Vector2d& c, double r, int margin) {
  for (int i = 0; i < 12; ++i) {
    const double a = i * std::numbers::pi / 6;
    const Eigen::Vector3d p =
        R * Eigen::Vector3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), 0) + pose.t;
    const auto px = cam.project(p);
    if (!px || px->x() < margin || px->y() < margin || px->x() > cam.width() - 1 - margin ||
        px->y() > cam.height() - 1 - margin)
      return false;
  }
  return true;
}

struct Evaluation {
  bool valid = false;
  double score = 0;
  int expected = 0, matched = 0, missed = 0, contradictions = 0;
  std::vector<PadMatch> matches;
};

}  // namespace

CircleObservation observation(const Pad& pad, const PadMatch& m, const MeasuredEllipse& e) {
  const PadDisc& d = pad.triplets()[m.triplet].discs[m.disc];
  CircleObservation o;
  o.center_p = d.center;
  o.radius = m.inner ? d.inner_radius : d.radius;
  o.measured = e.fit.ellipse;
  o.sigma_center = e.sigma_center;
  o.sigma_axis = e.sigma_axis;
  return o;
}

std::optional<Identification> identify_pad(std::span<const MeasuredEllipse> ellipses,
                                           const Pad& pad, const CameraModel& camera,
                                           const IdentifierOptions& options, double blur_px,
                                           IdentifyStats* stats_out, bool list_triples) {
  IdentifierOptions o = options;
  o.min_hole_px = std::max(o.min_hole_px, o.min_hole_blurs * blur_px);
  o.min_ring_px = std::max(o.min_ring_px, o.min_ring_blurs * blur_px);
  o.min_disc_px = std::max(o.min_disc_px, o.min_disc_blurs * blur_px);
  o.max_rms_px += o.max_rms_blurs * blur_px;
  IdentifyStats unused;
  IdentifyStats& stats = stats_out ? *stats_out : unused;
  stats = IdentifyStats{};
  // Dark discs, largest first, each with its concentric hole if any.
  const auto& ratios = pad.inner_ratios();
  std::vector<Disc> discs;
  for (size_t i = 0; i < ellipses.size(); ++i)
    if (!ellipses[i].hole) {
      Disc d;
      d.ellipse = static_cast<int>(i);
      d.geometry = ellipses[i].fit.ellipse;
      discs.push_back(d);
    }
  std::vector<char> attached(ellipses.size(), 0);
  for (size_t i = 0; i < ellipses.size(); ++i) {
    if (!ellipses[i].hole) continue;
    const Ellipse& h = ellipses[i].fit.ellipse;
    for (Disc& d : discs) {
      const Ellipse& e = d.geometry;
      if ((h.center - e.center).norm() > 0.6 + 0.15 * e.b || h.a > 0.9 * e.a) continue;
      const double ratio = std::sqrt(h.a * h.b / (e.a * e.b));
      attached[i] = 1;
      if (d.hole < 0 || ratio > d.ratio) {
        d.hole = static_cast<int>(i);
        d.ratio = ratio;
      }
    }
  }
  for (Disc& d : discs) read_codes(d, pad, o);
  // Holes without a disc stand in for the disc of each code they may carry.
  for (size_t i = 0; i < ellipses.size(); ++i) {
    if (!ellipses[i].hole || attached[i]) continue;
    for (size_t c = 1; c < ratios.size(); ++c) {
      Disc d;
      d.ellipse = static_cast<int>(i);
      d.stand_in = true;
      d.geometry = ellipses[i].fit.ellipse;
      d.geometry.a /= ratios[c];
      d.geometry.b /= ratios[c];
      d.codes = 1u << c;
      d.certain = true;
      discs.push_back(d);
    }
  }
  std::sort(discs.begin(), discs.end(),
            [](const Disc& a, const Disc& b) { return a.geometry.a > b.geometry.a; });
  if (static_cast<int>(discs.size()) > o.max_candidates) discs.resize(o.max_candidates);
  stats.discs = static_cast<int>(discs.size());
  if (discs.size() < 3) return std::nullopt;
  uint32_t all_codes = 0;
  for (const PadTriplet& t : pad.triplets())
    for (int c : t.codes) all_codes |= 1u << c;

  // The normalised circumradii R_k / r_k of the pad's triplets.
  std::vector<double> shapes;
  for (const PadTriplet& t : pad.triplets()) {
    const double s = t.circumradius / t.disc_radius;
    if (std::none_of(shapes.begin(), shapes.end(),
                     [&](double x) { return std::abs(x - s) < 1e-6; }))
      shapes.push_back(s);
  }

  // Candidate triples.
  std::vector<Triple> triples;
  const auto& E = [&](int d) -> const Ellipse& { return discs[d].geometry; };
  const int n = static_cast<int>(discs.size());
  for (int i = 0; i < n; ++i) {
    if (!(discs[i].codes & all_codes)) continue;
    for (int j = i + 1; j < n && E(i).a <= o.max_size_ratio * E(j).a; ++j) {
      if (!(discs[j].codes & all_codes)) continue;
      const double dij = (E(i).center - E(j).center).norm() / (0.5 * (E(i).a + E(j).a));
      if (dij < 1.2 || dij > 6) continue;
      if (discs[i].ellipse == discs[j].ellipse) continue;
      for (int k = j + 1; k < n && E(i).a <= o.max_size_ratio * E(k).a; ++k) {
        if (!(discs[k].codes & all_codes)) continue;
        if (discs[k].ellipse == discs[i].ellipse || discs[k].ellipse == discs[j].ellipse) continue;
        const std::array<int, 3> idx{i, j, k};
        const Eigen::Matrix2d S = (E(i).shape() + E(j).shape() + E(k).shape()) / 3;
        const Eigen::Matrix2d Si = S.inverse();
        const Eigen::Vector2d cm = (E(i).center + E(j).center + E(k).center) / 3;
        std::array<Eigen::Vector2d, 3> p;
        bool ok = true;
        for (int m = 0; m < 3 && ok; ++m) {
          p[m] = Si * (E(idx[m]).center - cm);
          ok = (Si * E(idx[m]).shape() - Eigen::Matrix2d::Identity()).norm() <= o.shape_tolerance;
        }
        if (!ok) continue;
        bool shape_ok = false;
        for (double s : shapes) {
          bool all = true;
          for (int m = 0; m < 3; ++m)
            all = all && std::abs(p[m].norm() / s - 1) <= o.triangle_tolerance;
          shape_ok = shape_ok || all;
        }
        if (!shape_ok) continue;
        for (int m = 0; m < 3 && ok; ++m) {
          const Eigen::Vector2d& a = p[m];
          const Eigen::Vector2d& b = p[(m + 1) % 3];
          const double ang = std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0));
          ok = std::abs(ang - 2 * std::numbers::pi / 3) <= o.angle_tolerance;
        }
        if (!ok) continue;
        Triple t;
        t.disc = idx;
        // Counter-clockwise on the pad ⇔ negative cross product in (u, v).
        const Eigen::Vector2d u = E(j).center - E(i).center, v = E(k).center - E(i).center;
        if (u.x() * v.y() - u.y() * v.x() > 0) std::swap(t.disc[1], t.disc[2]);
        t.size = E(i).a + E(j).a + E(k).a;
        triples.push_back(t);
      }
    }
  }
  std::stable_sort(triples.begin(), triples.end(),
                   [](const Triple& a, const Triple& b) { return a.size > b.size; });
  stats.triples = static_cast<int>(triples.size());
  if (list_triples)
    for (const Triple& t : triples)
      stats.triple_ellipses.push_back({discs[t.disc[0]].ellipse, discs[t.disc[1]].ellipse,
                                       discs[t.disc[2]].ellipse});

  const Eigen::Matrix3d K = camera.K();
  int hypotheses = 0;

  // Checks a pose against every other circle of the pad.
  auto evaluate = [&](const PadPose& pose, int triplet, int rotation, const Triple& tr,
                      bool certain) {
    Evaluation ev;
    const Eigen::Matrix3d R = pose.R();
    std::vector<char> used(ellipses.size(), 0);
    for (int m = 0; m < 3; ++m) {
      const Disc& d = discs[tr.disc[m]];
      used[d.ellipse] = 1;
      ev.matches.push_back(PadMatch{triplet, (m + rotation) % 3, d.stand_in, d.ellipse});
    }
    auto find = [&](const Ellipse& p, bool hole) {
      int best = -1;
      double best_d = 0;
      for (size_t i = 0; i < ellipses.size(); ++i) {
        if (used[i] || ellipses[i].hole != hole) continue;
        const Ellipse& q = ellipses[i].fit.ellipse;
        const double d = (q.center - p.center).norm();
        if (d > 0.6 + o.match_center * p.b) continue;
        if (std::abs(q.a - p.a) > 0.6 + o.match_size * p.a ||
            std::abs(q.b - p.b) > 0.6 + o.match_size * p.b)
          continue;
        if (best < 0 || d < best_d) {
          best = static_cast<int>(i);
          best_d = d;
        }
      }
      return best;
    };
    for (const PadTriplet& t : pad.triplets())
      for (const PadDisc& d : t.discs) {
        const bool base = t.id == triplet;
        int outer = -1;
        bool counted = false;  // expected: whole in the image and large enough to be seen
        std::optional<Ellipse> pe;
        if (base) {
          for (const PadMatch& m : ev.matches)
            if (m.triplet == t.id && m.disc == d.index && !m.inner) outer = m.ellipse;
          if (outer < 0) continue;  // only its inner disc was seen, and it is matched
          pe = ellipses[outer].fit.ellipse;
        } else {
          pe = predict_ellipse(K, pose, d.center, d.radius);
          if (!pe) continue;
          // A coded disc's darkness is its ring: one too thin for the frame's
          // blur shows as a grey blob, traced or not.
          const double ring = d.code == 0 ? pe->b : (1 - ratios[d.code]) * pe->b;
          counted = pe->b >= o.min_disc_px && ring >= o.min_ring_px &&
                    in_image(camera, pose, R, d.center, d.radius, o.border_margin);
          if (counted) ++ev.expected;
          // Circles not expected (cut by the border, tiny) are still claimed if
          // seen, so that they count as explained.
          outer = find(*pe, false);
          if (outer < 0) {
            if (counted) ++ev.missed;
            continue;
          }
          if (counted) ++ev.matched;
          used[outer] = 1;
          ev.matches.push_back(PadMatch{t.id, d.index, false, outer});
        }
        // What is inside the disc must be what the pad has there.
        int seen_hole = -1;
        for (const Disc& x : discs)
          if (x.ellipse == outer) seen_hole = x.hole;
        if (d.code == 0) {
          if (seen_hole >= 0) ++ev.contradictions;
          continue;
        }
        const double ratio = ratios[d.code];
        if (seen_hole >= 0) {
          const Ellipse& h = ellipses[seen_hole].fit.ellipse;
          const Ellipse& e = ellipses[outer].fit.ellipse;
          if (std::abs(std::sqrt(h.a * h.b / (e.a * e.b)) - ratio) > ratio_tolerance(e.b)) {
            ++ev.contradictions;
            continue;
          }
        }
        const auto pi = predict_ellipse(K, pose, d.center, d.inner_radius);
        if (!pi) continue;
        const bool visible = resolvable(ratio, pe->b, o);
        const bool inner_counted = counted && visible;
        if (inner_counted) ++ev.expected;
        const int inner = seen_hole >= 0 && !used[seen_hole] ? seen_hole : find(*pi, true);
        if (inner < 0) {
          // A disc seen whole without the hole it must have: unless the hole is
          // near the limit of what can be seen, that is no occlusion.
          if (ratio * pe->b >= 1.5 * o.min_hole_px && (1 - ratio) * pe->b >= 1.5 * o.min_ring_px)
            ++ev.contradictions;
          else if (inner_counted)
            ++ev.missed;
          continue;
        }
        if (inner_counted) ++ev.matched;
        used[inner] = 1;
        ev.matches.push_back(PadMatch{t.id, d.index, true, inner});
      }
    // A coded disc as large as the triple's own, near the pad and not part of
    // it: the pad has none such (the triple must be a smaller triplet than
    // supposed, seen closer).
    if (const auto extent = predict_ellipse(K, pose, Eigen::Vector2d::Zero(), pad.extent())) {
      const Eigen::Matrix2d Si = extent->shape().inverse();
      double smallest = 1e30;
      for (int m = 0; m < 3; ++m) smallest = std::min(smallest, discs[tr.disc[m]].geometry.a);
      for (const Disc& x : discs) {
        if (x.stand_in || x.hole < 0 || used[x.ellipse] || x.geometry.a < 0.8 * smallest) continue;
        if ((x.codes & ~1u) == 0) continue;  // its hole is no code of the pad
        if ((Si * (x.geometry.center - extent->center)).norm() <= 3) ++ev.contradictions;
      }
    }
    // Some misses are occlusion (the landing gear, a shadow); one is always allowed.
    const double allowed =
        std::max(1.0, (certain ? o.max_missed_certain : o.max_missed) * ev.expected);
    ev.valid = ev.contradictions == 0 && ev.missed <= allowed;
    ev.score = ev.matched - 2.0 * ev.missed;
    return ev;
  };

  PoseOptions paper;
  paper.residuals = PoseResiduals::kPaper;
  // Centres of larger triples that fit the pad's geometry but contradicted its
  // codes under every hypothesis: evidence against a smaller triple that would
  // put the pad around them (a mirror image, a look-alike).
  std::vector<Eigen::Vector2d> conflicts;
  for (const Triple& tr : triples) {
    if (hypotheses >= o.max_hypotheses) break;
    const bool certain =
        discs[tr.disc[0]].certain && discs[tr.disc[1]].certain && discs[tr.disc[2]].certain;
    struct Candidate {
      int triplet, rotation;
      PoseResult pose;
      Evaluation ev;
    };
    std::vector<Candidate> survivors;
    bool contradicted = false;
    for (const PadTriplet& t : pad.triplets()) {
      for (int rot = 0; rot < 3; ++rot) {
        bool fits = true;
        for (int m = 0; m < 3; ++m)
          fits = fits && (discs[tr.disc[m]].codes >> t.codes[(m + rot) % 3]) & 1u;
        if (!fits) continue;
        if (hypotheses >= o.max_hypotheses) break;
        ++hypotheses;
        std::array<CircleObservation, 3> obs;
        for (int m = 0; m < 3; ++m) {
          const Disc& d = discs[tr.disc[m]];
          obs[m] = observation(pad, PadMatch{t.id, (m + rot) % 3, d.stand_in, d.ellipse},
                               ellipses[d.ellipse]);
        }
        const auto coarse = coarse_pose(K, obs);
        if (!coarse) {
          ++stats.bad_fits;
          continue;
        }
        // Both tilts of a distant target: the coarse pose's may be the wrong one.
        std::optional<PoseResult> best;
        for (const PadPose& init : {*coarse, mirrored_tilt(*coarse)}) {
          auto r = refine_pose(K, obs, init, paper);
          if (r && r->pose.t.z() > 0 && (!best || r->cost < best->cost)) best = r;
          if (best && best->rms_whitened < o.unambiguous_rms) break;
        }
        if (getenv("ALIGHT_DEBUG_ID") && best) { fprintf(stderr, "HYP k=%d rot=%d rms_w=%.2f rms_px=%.3f face=%.3f\n", t.id, rot, best->rms_whitened, best->rms_px, best->pose.R().col(2).dot(best->pose.t)); for (int m=0;m<3;++m){const auto&e=ellipses[discs[tr.disc[m]].ellipse]; fprintf(stderr,"   e c=(%.2f,%.2f) a=%.2f b=%.2f sc=%.4f sa=%.4f pts=%d res=%.3f\n", e.fit.ellipse.center.x(), e.fit.ellipse.center.y(), e.fit.ellipse.a, e.fit.ellipse.b, e.sigma_center, e.sigma_axis, e.fit.points, e.fit.rms_residual);} }
        // The printed face must be towards the camera.
        if (!best || (best->rms_whitened > o.max_rms_whitened && best->rms_px > o.max_rms_px) ||
            best->pose.R().col(2).dot(best->pose.t) >= 0) {
          ++stats.bad_fits;
          continue;
        }
        Evaluation ev = evaluate(best->pose, t.id, rot, tr, certain);
        contradicted = contradicted || ev.contradictions > 0;
        if (ev.contradictions > 0)
          ++stats.contradicted;
        else if (!ev.valid)
          ++stats.missed;
        if (ev.valid) survivors.push_back(Candidate{t.id, rot, *best, std::move(ev)});
      }
    }
    const Eigen::Vector2d centre =
        (E(tr.disc[0]).center + E(tr.disc[1]).center + E(tr.disc[2]).center) / 3;
    if (survivors.empty()) {
      if (contradicted) conflicts.push_back(centre);
      continue;
    }
    std::sort(survivors.begin(), survivors.end(),
              [](const Candidate& a, const Candidate& b) { return a.ev.score > b.ev.score; });
    if (survivors.size() > 1 && survivors[1].ev.score > survivors[0].ev.score - o.ambiguity_margin) {
      ++stats.ambiguous;
      continue;
    }
    const Candidate& c = survivors[0];
    if (!conflicts.empty()) {
      const auto extent = predict_ellipse(K, c.pose.pose, Eigen::Vector2d::Zero(), pad.extent());
      bool conflict = !extent;
      for (const Eigen::Vector2d& p : conflicts) {
        if (conflict) break;
        const Eigen::Vector2d q = extent->shape().inverse() * (p - extent->center);
        conflict = q.norm() <= 1;
      }
      if (conflict) {
        ++stats.conflicts;
        stats.hypotheses = hypotheses;
        return std::nullopt;
      }
    }
    Identification id;
    id.triplet = c.triplet;
    for (int m = 0; m < 3; ++m) {
      const Disc& d = discs[tr.disc[m]];
      id.base[(m + c.rotation) % 3] =
          PadMatch{c.triplet, (m + c.rotation) % 3, d.stand_in, d.ellipse};
    }
    id.pose = c.pose;
    id.matches = c.ev.matches;
    id.expected = c.ev.expected;
    id.matched = c.ev.matched;
    id.missed = c.ev.missed;
    id.hypotheses = hypotheses;
    stats.hypotheses = hypotheses;
    return id;
  }
  stats.hypotheses = hypotheses;
  return std::nullopt;
}

}  // namespace landing::vision
