#include "ciscal/calib/pivot_report_html.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "ciscal/calib/pivot_report.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pose_spread.h"
#include "ciscal/solvers/pivot/recording_hygiene.h"

namespace ciscal {
namespace {

constexpr double kDeg = 180.0 / M_PI;
// The plots' size in px, and the radius above which the advice asks for a
// longer or wider recording.
constexpr int kWidth = 700;
constexpr int kHeight = 260;
constexpr double kAdviseRadiusMm = 1.0;
// pivot_live's default (LivePivotOptions::hint_ratio).
constexpr double kHintRatio = 0.5;

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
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
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Fixed(double value, int digits) {
  return StringPrintf("%.*f", digits, value);
}

std::string Triple(const Vec3& v) {
  return StringPrintf("%.4f %.4f %.4f", v.x(), v.y(), v.z());
}

// "420-421, 489-523": FormatFrameRanges without its count.
std::string Ranges(const std::vector<int>& frames) {
  const std::string text = FormatFrameRanges(frames);
  const size_t colon = text.find(": ");
  return colon == std::string::npos ? text : text.substr(colon + 2);
}

std::string Radius95Text(const PointUncertainty& u) {
  return u.valid ? StringPrintf("%.2f mm", Radius95(u)) : "not available";
}

std::string Plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// One frame of the estimate, as the plots show it.
struct Frame {
  int number = 0;  // as in the source
  Rigid3 pose;     // tool to tracker, the frame of pivot.tip
  double residual_mm = 0.0;
  bool rejected = false;
  bool still = false;  // a static frame
  bool transit = false;
};

// The estimate's frames with their source numbers and tool poses, mapped
// as EstimatePivotFromRecording numbers them: a marker model on a pose
// recording solves on the frames with markers (marker_poses), whose tool
// poses are the tracker's (the tip was moved into its tool frame).
std::vector<Frame> Frames(const PivotRecording& recording,
                          const PivotCalibration& run, bool* by_ids) {
  *by_ids = false;
  const PivotEstimate& estimate = run.estimate;
  const std::vector<double>& residuals = estimate.pivot.frame_residuals_mm;
  const bool use_markers = recording.poses.empty() ||
                           (run.method->needs == PivotInputKind::kMarkers &&
                            !recording.frames.empty());
  const std::set<int> rejected(estimate.rejected_frames.begin(),
                               estimate.rejected_frames.end());
  std::set<int> still, transit;
  if (run.hygiene) {
    still.insert(run.hygiene->static_frames.begin(),
                 run.hygiene->static_frames.end());
    transit.insert(run.hygiene->transit_frames.begin(),
                   run.hygiene->transit_frames.end());
  }
  std::vector<Frame> frames(residuals.size());
  for (size_t k = 0; k < residuals.size(); ++k) {
    Frame& frame = frames[k];
    frame.number = static_cast<int>(k);
    frame.residual_mm = residuals[k];
    if (k < estimate.poses.size()) frame.pose = estimate.poses[k];
    if (use_markers && recording.is_pose_recording()) {
      if (k < recording.marker_poses.size()) {
        const size_t pose = recording.marker_poses[k];
        if (pose < recording.poses.size()) frame.pose = recording.poses[pose];
        if (pose < recording.frame_numbers.size()) {
          frame.number = recording.frame_numbers[pose];
        }
      }
    } else {
      if (recording.is_pose_recording() && k < recording.poses.size()) {
        frame.pose = recording.poses[k];
      }
      if (k < recording.frame_numbers.size()) {
        frame.number = recording.frame_numbers[k];
      }
    }
    frame.rejected = rejected.count(frame.number) > 0;
    frame.still = still.count(frame.number) > 0;
    frame.transit = transit.count(frame.number) > 0;
  }
  // Named as the text report names them: by the source's frame ids when
  // every one is a number (ascending), else by the frame numbers.
  std::vector<int> ids;
  for (const Frame& frame : frames) {
    const auto at =
        std::lower_bound(recording.frame_numbers.begin(),
                         recording.frame_numbers.end(), frame.number);
    const size_t k = at - recording.frame_numbers.begin();
    uint64_t id = 0;
    if (at == recording.frame_numbers.end() || *at != frame.number ||
        k >= recording.frame_ids.size() ||
        !ParseUnsignedInteger(recording.frame_ids[k], &id) || id > 1000000000 ||
        (!ids.empty() && static_cast<int>(id) <= ids.back())) {
      return frames;
    }
    ids.push_back(static_cast<int>(id));
  }
  for (size_t k = 0; k < frames.size(); ++k) frames[k].number = ids[k];
  *by_ids = !frames.empty();
  return frames;
}

// The numbers of the frames that have `flag`.
std::vector<int> Numbers(const std::vector<Frame>& frames, bool Frame::*flag) {
  std::vector<int> numbers;
  for (const Frame& frame : frames) {
    if (frame.*flag) numbers.push_back(frame.number);
  }
  return numbers;
}

// About `target` ticks at 1, 2 or 5 times a power of ten covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (!(hi > lo)) hi = lo + 1.0;
  const double raw = (hi - lo) / std::max(1, target);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (const double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * power;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step;
       t <= hi + 1e-9 * step && ticks.size() < 50; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

// The digits a tick label needs at this spacing.
int TickDigits(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = ticks[1] - ticks[0];
  return std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

// A linear map of data [lo, hi] to pixels [from, to].
struct Scale {
  double lo, hi, from, to;
  double operator()(double v) const {
    return from + (v - lo) / (hi - lo) * (to - from);
  }
};

std::string Px(double v) { return StringPrintf("%.1f", v); }

std::string SvgOpen(int width, int height, const std::string& label) {
  return StringPrintf(
             "<svg width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
             "role=\"img\" aria-label=\"",
             width, height, width, height) +
         Escape(label) + "\">\n";
}

std::string Text(double x, double y, const std::string& text,
                 const char* anchor = "middle", const char* extra = "") {
  return "<text x=\"" + Px(x) + "\" y=\"" + Px(y) + "\" text-anchor=\"" +
         anchor + "\"" + extra + ">" + Escape(text) + "</text>\n";
}

std::string Line(double x1, double y1, double x2, double y2,
                 const std::string& style) {
  return "<line x1=\"" + Px(x1) + "\" y1=\"" + Px(y1) + "\" x2=\"" + Px(x2) +
         "\" y2=\"" + Px(y2) + "\" " + style + "/>\n";
}

// Frame and ticks of a plot area [x0, x1] x [y0, y1] (pixels, y down),
// with the ticks' numbers and the axes' titles.
std::string Axes(const Scale& x, const std::vector<double>& x_ticks,
                 const Scale& y, const std::vector<double>& y_ticks,
                 const std::string& x_title, const std::string& y_title) {
  std::string svg;
  const double left = x.from, right = x.to, bottom = y.from, top = y.to;
  const int x_digits = TickDigits(x_ticks), y_digits = TickDigits(y_ticks);
  for (const double t : y_ticks) {
    const double py = y(t);
    svg += Line(left, py, right, py, "class=\"grid\"");
    svg += Text(left - 5, py + 4, Fixed(t, y_digits), "end");
  }
  for (const double t : x_ticks) {
    const double px = x(t);
    svg += Line(px, bottom, px, bottom + 4, "class=\"axis\"");
    svg += Text(px, bottom + 16, Fixed(t, x_digits));
  }
  svg += "<rect class=\"frame\" x=\"" + Px(left) + "\" y=\"" + Px(top) +
         "\" width=\"" + Px(right - left) + "\" height=\"" + Px(bottom - top) +
         "\"/>\n";
  svg += Text((left + right) / 2, bottom + 32, x_title);
  const double ty = (top + bottom) / 2;
  svg += "<text x=\"0\" y=\"0\" text-anchor=\"middle\" transform=\"translate(" +
         Px(left - 44) + " " + Px(ty) + ") rotate(-90)\">" + Escape(y_title) +
         "</text>\n";
  return svg;
}

// A legend entry: the marker of `kind` (the plot's CSS class; "key" keeps
// it apart from the frames' markers) and its label.
std::string Swatch(double x, double y, const std::string& kind,
                   const std::string& label) {
  const std::string cls = "class=\"key " + kind + "\"";
  std::string svg;
  if (kind == "rejected") {
    svg += "<circle " + cls + " cx=\"" + Px(x) + "\" cy=\"" + Px(y) +
           "\" r=\"4.5\"/>\n";
  } else if (kind == "static") {
    svg += "<rect " + cls + " x=\"" + Px(x - 4) + "\" y=\"" + Px(y - 4) +
           "\" width=\"8\" height=\"8\"/>\n";
  } else if (kind == "transit") {
    svg += "<path " + cls + " d=\"M" + Px(x) + " " + Px(y - 5) + "L" +
           Px(x + 5) + " " + Px(y) + "L" + Px(x) + " " + Px(y + 5) + "L" +
           Px(x - 5) + " " + Px(y) + "Z\"/>\n";
  } else if (kind == "scale") {
    svg += Line(x - 8, y, x + 8, y, cls + " stroke-dasharray=\"5 3\"");
  } else {
    svg += "<circle " + cls + " cx=\"" + Px(x) + "\" cy=\"" + Px(y) +
           "\" r=\"2.5\"/>\n";
  }
  return svg + Text(x + 10, y + 4, label, "start");
}

// The axis the hint names, -1 when none.
int HintedAxis(const ToolAxisRotation& axes) {
  const size_t at = axes.hint.rfind(" axis");
  if (at == std::string::npos || at == 0) return -1;
  const char name = axes.hint[at - 1];
  return name >= 'x' && name <= 'z' ? name - 'x' : -1;
}

// The residual of every frame over the frames, the rejected, static and
// transit frames marked, and the robust loss's scale. Residuals far above
// the inliers' are drawn at the top edge, so that slips do not squash the
// inliers into the axis.
std::string ResidualPlot(const PivotCalibration& run,
                         const std::vector<Frame>& frames, bool by_ids) {
  const PivotEstimate& estimate = run.estimate;
  const bool robust = estimate.robust.used;
  const double scale_mm = estimate.robust.loss.scale_mm;
  double max_all = 0.0, max_kept = 0.0;
  int first = frames.empty() ? 0 : frames.front().number;
  int last = first;
  for (const Frame& frame : frames) {
    max_all = std::max(max_all, frame.residual_mm);
    if (!frame.rejected) max_kept = std::max(max_kept, frame.residual_mm);
    first = std::min(first, frame.number);
    last = std::max(last, frame.number);
  }
  double top = std::max(max_kept, robust ? scale_mm : 0.0) * 1.25;
  if (!(top > 0.0)) top = max_all > 0.0 ? max_all * 1.1 : 1.0;
  if (max_all <= 3.0 * top) top = std::max(top, max_all * 1.05);
  const std::vector<double> y_ticks = NiceTicks(0.0, top, 5);
  if (!y_ticks.empty()) top = std::max(top, y_ticks.back());
  const std::vector<double> x_ticks =
      NiceTicks(first, std::max(last, first + 1), 7);
  std::vector<double> x_int_ticks;
  for (const double t : x_ticks) {
    if (t == std::floor(t)) x_int_ticks.push_back(t);
  }
  const Scale x{static_cast<double>(first),
                static_cast<double>(std::max(last, first + 1)), 70.0,
                kWidth - 15.0};
  const Scale y{0.0, top, kHeight - 64.0, 24.0};
  std::string svg = SvgOpen(kWidth, kHeight, "residual per frame");
  svg += Axes(x, x_int_ticks, y, y_ticks,
              by_ids ? "frame (the source's frame ids)"
                     : "frame (numbered as in the source)",
              estimate.residual == PivotResidual::kMarkerDistance
                  ? "RMS marker distance (mm)"
                  : "|F_k tip - post| (mm)");
  // The residuals joined in frame order, clipped at the top.
  std::string path;
  for (const Frame& frame : frames) {
    path += (path.empty() ? "M" : "L") + Px(x(frame.number)) + " " +
            Px(y(std::min(frame.residual_mm, top)));
  }
  if (!path.empty()) svg += "<path class=\"trace\" d=\"" + path + "\"/>\n";
  if (robust && scale_mm > 0.0 && scale_mm <= top) {
    svg += Line(x.from, y(scale_mm), x.to, y(scale_mm),
                "class=\"scale\" stroke-dasharray=\"5 3\"");
  }
  int off_scale = 0;
  for (const Frame& frame : frames) {
    const bool clipped = frame.residual_mm > top;
    off_scale += clipped;
    const double px = x(frame.number);
    const double py = clipped ? y.to + 4 : y(frame.residual_mm);
    const std::string title = "<title>frame " + std::to_string(frame.number) +
                              ": " + Fixed(frame.residual_mm, 4) + " mm" +
                              (frame.rejected ? ", rejected" : "") +
                              (frame.still ? ", static" : "") +
                              (frame.transit ? ", transit" : "") + "</title>";
    const std::string data =
        " data-frame=\"" + std::to_string(frame.number) + "\"";
    if (frame.still) {
      svg += "<rect class=\"static\"" + data + " x=\"" + Px(px - 2.5) +
             "\" y=\"" + Px(py - 2.5) + "\" width=\"5\" height=\"5\">" + title +
             "</rect>\n";
    } else if (frame.transit) {
      svg += "<path class=\"transit\"" + data + " d=\"M" + Px(px) + " " +
             Px(py - 4) + "L" + Px(px + 4) + " " + Px(py) + "L" + Px(px) + " " +
             Px(py + 4) + "L" + Px(px - 4) + " " + Px(py) + "Z\">" + title +
             "</path>\n";
    } else {
      svg += "<circle class=\"used\"" + data + " cx=\"" + Px(px) + "\" cy=\"" +
             Px(py) + "\" r=\"1.8\">" + title + "</circle>\n";
    }
    if (frame.rejected) {
      svg += "<circle class=\"rejected\"" + data + " cx=\"" + Px(px) +
             "\" cy=\"" + Px(py) + "\" r=\"4.5\">" + title + "</circle>\n";
    }
  }
  // Legend, with the counts, under the axis title.
  const double ly = kHeight - 10.0;
  double lx = 20.0;
  const auto count = [&frames](bool Frame::*flag) {
    return std::count_if(frames.begin(), frames.end(),
                         [flag](const Frame& f) { return f.*flag; });
  };
  svg +=
      Swatch(lx, ly, "used", "frame (" + std::to_string(frames.size()) + ")");
  lx += 105;
  svg += Swatch(lx, ly, "rejected",
                "rejected (" + std::to_string(count(&Frame::rejected)) + ")");
  lx += 105;
  svg += Swatch(lx, ly, "static",
                "static (" + std::to_string(count(&Frame::still)) + ")");
  lx += 95;
  svg += Swatch(lx, ly, "transit",
                "transit (" + std::to_string(count(&Frame::transit)) + ")");
  lx += 100;
  if (robust) {
    svg += Swatch(lx, ly, "scale", "loss scale " + Fixed(scale_mm, 3) + " mm");
    lx += 145;
  }
  if (off_scale > 0) {
    svg += Text(x.to, 16.0,
                std::to_string(off_scale) + " above " + Fixed(top, 2) +
                    " mm, drawn on the top edge (max " + Fixed(max_all, 1) +
                    " mm)",
                "end", " class=\"small\"");
  }
  return svg + "</svg>\n";
}

// The shaft directions of the used frames (tool origin to tip, in the
// tracker frame) in Lambert's azimuthal equal-area projection about their
// mean, and the rotation about each tool axis as bars.
std::string CoveragePlot(const PivotCalibration& run,
                         const std::vector<Frame>& frames,
                         const ToolAxisRotation& axes,
                         const std::string& shaft_note) {
  const Vec3& tip = run.estimate.pivot.tip;
  std::vector<Vec3> directions;
  if (tip.norm() > 1e-9) {
    for (const Frame& frame : frames) {
      if (!frame.rejected) {
        directions.push_back((frame.pose.linear() * tip).normalized());
      }
    }
  }
  std::string svg = SvgOpen(kWidth, kHeight, "rotation coverage");
  const double cx = 130.0, cy = 125.0, radius = 105.0;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& d : directions) mean += d;
  if (directions.empty() || mean.norm() < 1e-9) {
    svg += Text(cx, cy, "no shaft directions");
  } else {
    mean.normalize();
    // Right in the plot: towards the tracker's x axis (y when the mean is
    // along x).
    Vec3 right = Vec3::UnitX() - Vec3::UnitX().dot(mean) * mean;
    if (right.norm() < 0.1)
      right = Vec3::UnitY() - Vec3::UnitY().dot(mean) * mean;
    right.normalize();
    const Vec3 up = mean.cross(right);
    double max_angle = 0.0;
    for (const Vec3& d : directions) {
      max_angle = std::max(
          max_angle, std::acos(std::clamp(d.dot(mean), -1.0, 1.0)) * kDeg);
    }
    // Rings every 10, 15 or 30 degrees out to the widest direction.
    const double ring_step = max_angle <= 40 ? 10 : (max_angle <= 75 ? 15 : 30);
    const double outer = std::min(
        180.0, ring_step * std::ceil(std::max(max_angle, 1.0) / ring_step));
    const auto lambert = [](double deg) {
      return 2.0 * std::sin(deg / kDeg / 2);
    };
    const double px_per = radius / lambert(outer);
    for (double ring = ring_step; ring <= outer + 1e-9; ring += ring_step) {
      const double r = lambert(ring) * px_per;
      svg += "<circle class=\"ring\" cx=\"" + Px(cx) + "\" cy=\"" + Px(cy) +
             "\" r=\"" + Px(r) + "\"/>\n";
      svg += Text(cx + r * 0.7071 + 2, cy - r * 0.7071 - 2,
                  Fixed(ring, 0) + "\u00b0", "start", " class=\"small halo\"");
    }
    svg += Line(cx - radius, cy, cx + radius, cy, "class=\"grid\"");
    svg += Line(cx, cy - radius, cx, cy + radius, "class=\"grid\"");
    svg +=
        Text(cx + radius + 4, cy + 4, "tracker x", "start", " class=\"small\"");
    for (const Vec3& d : directions) {
      const double angle = std::acos(std::clamp(d.dot(mean), -1.0, 1.0));
      const double azimuth = std::atan2(d.dot(up), d.dot(right));
      const double r = lambert(angle * kDeg) * px_per;
      svg += "<circle class=\"direction\" cx=\"" +
             Px(cx + r * std::cos(azimuth)) + "\" cy=\"" +
             Px(cy - r * std::sin(azimuth)) + "\" r=\"2\"/>\n";
    }
    svg += Text(10.0, kHeight - 6.0,
                "shaft directions, " +
                    Plural(directions.size(), "used frame", "used frames"),
                "start", " class=\"small\"");
  }
  // Bars: the rotation about each tool axis.
  const double bx = 330.0, bw = 300.0;
  svg += Text(bx, 30.0, "rotation about each tool axis (range, deg)", "start",
              " class=\"title\"");
  const double max_range = std::max(1.0, axes.range_deg.maxCoeff());
  const std::vector<double> ticks = NiceTicks(0.0, max_range, 5);
  const Scale bar{0.0, std::max(max_range, ticks.empty() ? 0.0 : ticks.back()),
                  bx + 20, bx + 20 + bw};
  for (int a = 0; a < 3; ++a) {
    const double by = 50.0 + 38.0 * a;
    const bool hinted = a == HintedAxis(axes);
    svg += Text(bx + 10, by + 17, std::string(1, "xyz"[a]), "end");
    svg += "<rect class=\"" + std::string(hinted ? "bar low" : "bar") +
           "\" x=\"" + Px(bar(0)) + "\" y=\"" + Px(by) + "\" width=\"" +
           Px(bar(axes.range_deg[a]) - bar(0)) + "\" height=\"24\"/>\n";
    svg += Text(bar(axes.range_deg[a]) + 5, by + 17,
                Fixed(axes.range_deg[a], 1) + "\u00b0", "start");
  }
  const double axis_y = 50.0 + 38.0 * 3 - 6;
  svg += Line(bar(0), axis_y, bar.to, axis_y, "class=\"axis\"");
  for (const double t : ticks) {
    svg += Line(bar(t), axis_y, bar(t), axis_y + 4, "class=\"axis\"");
    svg += Text(bar(t), axis_y + 16, Fixed(t, TickDigits(ticks)));
  }
  svg += Text(bx, 200.0,
              "rotation spread " +
                  Fixed(run.estimate.pivot.rotation_spread_deg, 1) +
                  "\u00b0 (largest angle between two frames)",
              "start");
  svg += Text(bx, 222.0,
              !axes.hint.empty()    ? axes.hint
              : !shaft_note.empty() ? shaft_note
                                    : "every axis turned at least half as much "
                                      "as the most turned one",
              "start", axes.hint.empty() ? "" : " class=\"warn\"");
  return svg + "</svg>\n";
}

// The quantile q of a 95% region x^T C^-1 x <= q, read back from its
// semi-axes (sqrt(q lambda)), as each uncertainty has its own.
double RegionQuantile(const PointUncertainty& u) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(u.covariance);
  const double lambda = eigen.eigenvalues().maxCoeff();
  const double axis = u.semi_axes_95_mm.maxCoeff();
  return lambda > 0.0 ? axis * axis / lambda : NAN;
}

// The 95% region of one point projected on the planes x-y, x-z and y-z:
// the shadow of the ellipsoid x^T C^-1 x <= q is the ellipse of the plane's
// 2x2 block of C with the same q. One scale for the three panels.
std::string RegionPlot(const std::string& name, const PointUncertainty& u) {
  std::string svg = SvgOpen(kWidth, kHeight, name + " 95% region");
  const double q = RegionQuantile(u);
  double extent = 0.0;
  for (int a = 0; a < 3; ++a) {
    extent = std::max(extent, std::sqrt(q * std::max(0.0, u.covariance(a, a))));
  }
  if (!u.valid || !std::isfinite(q) || !std::isfinite(extent) ||
      !(extent > 0.0)) {
    svg +=
        Text(kWidth / 2.0, kHeight / 2.0,
             "the " + name + "'s 95% region is not available (no covariance)");
    return svg + "</svg>\n";
  }
  // Symmetric about the estimate, out to the tick beyond the widest shadow.
  const std::vector<double> steps = NiceTicks(0.0, 1.1 * extent, 5);
  const double step = steps.size() > 1 ? steps[1] - steps[0] : 1.1 * extent;
  const double half = step * std::ceil(1.1 * extent / step - 1e-9);
  const std::vector<double> ticks = NiceTicks(-half, half, 4);
  static const int kPlanes[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  const char* const kNames = "xyz";
  const double size = 170.0;
  for (int p = 0; p < 3; ++p) {
    const int i = kPlanes[p][0], j = kPlanes[p][1];
    const double left = 62.0 + p * 225.0;
    const Scale x{-half, half, left, left + size};
    const Scale y{-half, half, 12.0 + size, 12.0};
    svg += Axes(x, ticks, y, ticks, std::string("d") + kNames[i] + " (mm)",
                std::string("d") + kNames[j] + " (mm)");
    Eigen::Matrix2d block;
    block << u.covariance(i, i), u.covariance(i, j), u.covariance(j, i),
        u.covariance(j, j);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(block);
    const Eigen::Vector2d semi =
        (q * eigen.eigenvalues().cwiseMax(0.0)).cwiseSqrt();
    std::string path;
    for (int s = 0; s <= 72; ++s) {
      const double t = 2 * M_PI * s / 72;
      const Eigen::Vector2d point =
          eigen.eigenvectors() *
          Eigen::Vector2d(semi(0) * std::cos(t), semi(1) * std::sin(t));
      path += (s == 0 ? "M" : "L") + Px(x(point(0))) + " " + Px(y(point(1)));
    }
    svg += "<path class=\"region\" d=\"" + path + "Z\"/>\n";
    svg += "<circle class=\"centre\" cx=\"" + Px(x(0)) + "\" cy=\"" + Px(y(0)) +
           "\" r=\"2.5\"/>\n";
  }
  svg += Text(kWidth / 2.0, kHeight - 6.0,
              "the " + name +
                  "'s 95% region on the coordinate planes, about "
                  "the estimate (q = " +
                  Fixed(q, 2) + ")",
              "middle", " class=\"small\"");
  return svg + "</svg>\n";
}

std::string Row(const std::string& name, const std::string& html) {
  return "<tr><th>" + Escape(name) + "</th><td>" + html + "</td></tr>\n";
}

std::string Semi(const PointUncertainty& u) {
  return u.valid ? "95% semi-axes " + Triple(u.semi_axes_95_mm) + " mm"
                 : "95% region not available";
}

// What to do next, from the numbers: one item per finding.
std::vector<std::string> Advice(const PivotCalibration& run,
                                const std::vector<Frame>& frames,
                                const ToolAxisRotation& axes) {
  const PivotEstimate& estimate = run.estimate;
  std::vector<std::string> items;
  if (UsableText(estimate) != "usable") {
    items.push_back("Do not use this calibration: the solver's solution is " +
                    Escape(UsableText(estimate)) + ".");
  }
  if (!axes.hint.empty()) {
    const int least = HintedAxis(axes);
    int most = 0;
    axes.range_deg.maxCoeff(&most);
    items.push_back("<b>" + Escape(axes.hint) + "</b>: it turned " +
                    Fixed(axes.range_deg[least], 1) + "&deg; about " +
                    "xyz"[least] + ", against " +
                    Fixed(axes.range_deg[most], 1) + "&deg; about " +
                    "xyz"[most] + ".");
  }
  std::vector<int> slipped, transit_rejected, still;
  for (const Frame& frame : frames) {
    if (frame.rejected && frame.transit)
      transit_rejected.push_back(frame.number);
    if (frame.rejected && !frame.transit) slipped.push_back(frame.number);
    if (frame.still) still.push_back(frame.number);
  }
  if (!slipped.empty()) {
    double worst = 0.0;
    for (const Frame& frame : frames) {
      if (frame.rejected && !frame.transit) {
        worst = std::max(worst, frame.residual_mm);
      }
    }
    std::string item =
        "The robust loss rejected " +
        Plural(slipped.size(), "frame", "frames") + " (" +
        Fixed(100.0 * slipped.size() / std::max<size_t>(1, frames.size()), 1) +
        "%): " + Ranges(slipped) + "; their residuals reach " +
        Fixed(worst, worst < 0.1 ? 4 : 2) + " mm";
    if (estimate.robust.used) {
      item += ", against the loss scale " +
              Fixed(estimate.robust.loss.scale_mm,
                    estimate.robust.loss.scale_mm < 0.1 ? 4 : 2) +
              " mm";
    }
    // Beyond a millimetre a frame is off the post, not noisy.
    item += worst > kAdviseRadiusMm
                ? ": the tip slipped on the post there (or the tracker "
                  "glitched); keep it seated in the divot."
                : ".";
    items.push_back(item);
  }
  if (!transit_rejected.empty()) {
    items.push_back("The tool was brought onto or taken off the post in " +
                    Plural(transit_rejected.size(), "frame", "frames") + ": " +
                    Ranges(transit_rejected) + " (rejected; harmless).");
  }
  if (!still.empty()) {
    items.push_back("The tool rested in " +
                    Plural(still.size(), "frame", "frames") + ": " +
                    Ranges(still) + " (they add no rotation).");
  }
  const double post_r95 = Radius95(HeadlinePost(estimate));
  const double tip_r95 = Radius95(HeadlineTip(estimate));
  if (post_r95 > kAdviseRadiusMm || tip_r95 > kAdviseRadiusMm) {
    items.push_back("The 95% radius is " +
                    Radius95Text(HeadlinePost(estimate)) +
                    " for the post and " + Radius95Text(HeadlineTip(estimate)) +
                    " for the tip (above " + Fixed(kAdviseRadiusMm, 0) +
                    " mm): record longer or pivot wider.");
  }
  return items;
}

const char kStyle[] = R"(<style>
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif;
  max-width: 740px; margin: 1.5em auto; padding: 0 1em; color: #222;
  line-height: 1.4; background: #fff; }
h1 { font-size: 1.4em; margin-bottom: 0.2em; }
h2 { font-size: 1.1em; margin: 1.4em 0 0.3em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; width: 100%; font-size: 0.92em; }
th { text-align: left; vertical-align: top; padding: 2px 10px 2px 0;
  white-space: nowrap; color: #555; font-weight: normal; }
td { padding: 2px 0; }
code, .num { font-family: "DejaVu Sans Mono", monospace; }
.verdict { padding: 0.5em 0.8em; border-left: 6px solid; margin: 0.8em 0; }
.ok { border-color: #2f855a; background: #f0fff4; }
.fix { border-color: #d69e2e; background: #fffaf0; }
.bad { border-color: #c53030; background: #fff5f5; }
.caption { font-size: 0.85em; color: #555; margin: 0.2em 0 0; }
svg { display: block; font-size: 11px; }
svg text { fill: #333; }
svg .small { font-size: 10px; fill: #555; }
svg .title { font-size: 12px; }
svg .halo { paint-order: stroke; stroke: #fff; stroke-width: 3px; }
svg .warn { fill: #c53030; font-weight: bold; }
svg .frame { fill: none; stroke: #888; }
svg .grid { stroke: #e4e4e4; }
svg .axis { stroke: #888; }
svg .trace { fill: none; stroke: #9fb7d3; stroke-width: 0.8; }
svg .scale { stroke: #555; stroke-width: 1.5; }
svg .used { fill: #2b6cb0; }
svg .rejected { fill: none; stroke: #d62728; stroke-width: 1.5; }
svg .static { fill: #e69f00; }
svg .transit { fill: #8e44ad; }
svg .ring { fill: none; stroke: #ccc; }
svg .direction { fill: #2b6cb0; fill-opacity: 0.45; }
svg .bar { fill: #2b6cb0; }
svg .bar.low { fill: #d62728; }
svg .region { fill: #2b6cb0; fill-opacity: 0.15; stroke: #2b6cb0; }
svg .centre { fill: #222; }
</style>
)";

}  // namespace

ToolAxisRotation MeasureToolAxisRotation(const std::vector<Rigid3>& poses,
                                         double hint_ratio) {
  ToolAxisRotation result;
  if (poses.empty()) return result;
  Vec3 low = Vec3::Zero(), high = Vec3::Zero();
  const Eigen::Matrix3d first = poses.front().linear();
  for (const Rigid3& pose : poses) {
    const Eigen::AngleAxisd relative(first.transpose() * pose.linear());
    const Vec3 rotation_deg = relative.axis() * relative.angle() * kDeg;
    low = low.cwiseMin(rotation_deg);
    high = high.cwiseMax(rotation_deg);
  }
  result.range_deg = high - low;
  int least = 0;
  result.range_deg.minCoeff(&least);
  if (result.range_deg[least] < hint_ratio * result.range_deg.maxCoeff()) {
    result.hint =
        std::string("rotate more about the tool's ") + "xyz"[least] + " axis";
  }
  return result;
}

std::string PivotReportHtml(const PivotRecording& recording,
                            const PivotCalibration& run) {
  const PivotEstimate& estimate = run.estimate;
  const PivotResult& pivot = estimate.pivot;
  bool by_ids = false;
  const std::vector<Frame> frames = Frames(recording, run, &by_ids);
  std::vector<Rigid3> used_poses;
  for (const Frame& frame : frames) {
    if (!frame.rejected) used_poses.push_back(frame.pose);
  }
  ToolAxisRotation axes = MeasureToolAxisRotation(used_poses, kHintRatio);
  // Spin about the shaft is not needed when the tool tilts about the other
  // two axes: the tilts alone fix every component of the tip. So when the
  // least-turned axis is the shaft's, the hint names the other axes' lesser
  // one if that turned too little, else nothing.
  std::string shaft_note;
  int least = 0;
  axes.range_deg.minCoeff(&least);
  if (!axes.hint.empty() && pivot.tip.norm() > 0.0 &&
      std::abs(pivot.tip.normalized()[least]) >= std::cos(30.0 / kDeg)) {
    const int a = (least + 1) % 3, b = (least + 2) % 3;
    const int other = axes.range_deg[a] <= axes.range_deg[b] ? a : b;
    if (axes.range_deg[other] < kHintRatio * axes.range_deg.maxCoeff()) {
      axes.hint =
          std::string("rotate more about the tool's ") + "xyz"[other] + " axis";
    } else {
      shaft_note = std::string("least about ") + "xyz"[least] +
                   ", the shaft's axis: a pivot needs no spin about it";
      axes.hint.clear();
    }
  }
  const std::vector<std::string> advice = Advice(run, frames, axes);
  const std::string usable = UsableText(estimate);
  const bool ok = usable == "usable";
  const PointUncertainty& tip = HeadlineTip(estimate);
  const PointUncertainty& post = HeadlinePost(estimate);
  const std::string label = recording.label.empty()
                                ? std::string("pivot recording")
                                : recording.label;

  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
         "charset=\"utf-8\">\n"
      << "<title>Pivot calibration: " << Escape(label) << "</title>\n"
      << kStyle << "</head>\n<body>\n";
  out << "<h1>Pivot calibration: " << Escape(label) << "</h1>\n";
  // Green only when nothing needs doing: a usable solution of a poor
  // recording is amber.
  out << "<div class=\"verdict "
      << (!ok              ? "bad"
          : advice.empty() ? "ok"
                           : "fix")
      << "\"><b>" << Escape(usable) << "</b>"
      << " &mdash; post 95% radius " << Radius95Text(post) << ", tip "
      << Radius95Text(tip)
      << (advice.empty() ? "; nothing to fix in this recording."
                         : "; see what to do next below.")
      << "</div>\n";
  out << "<table>\n";
  out << Row("recording", Escape(recording.source));
  out << Row(
      "method",
      "<b>" + Escape(PivotMethodLabel(*run.method, run.options)) +
          "</b>: " + Escape(DescribePivotMethod(*run.method, run.options)));
  out << Row("tip", "<span class=\"num\">" + Triple(pivot.tip) +
                        "</span> mm (" +
                        (recording.is_pose_recording()
                             ? "tool frame of the recording"
                             : "probe frame: first frame's marker centroid") +
                        "); " + Semi(tip));
  out << Row("post", "<span class=\"num\">" + Triple(pivot.post) +
                         "</span> mm (tracker frame); " + Semi(post));
  if (recording.true_post) {
    out << Row("true post",
               "<span class=\"num\">" + Triple(*recording.true_post) +
                   "</span> mm; error " +
                   Fixed((pivot.post - *recording.true_post).norm(), 4) +
                   " mm");
  }
  const size_t rejected = estimate.rejected_frames.size();
  out << Row(
      "frames",
      std::to_string(frames.size() - std::min(rejected, frames.size())) +
          " used of " + std::to_string(frames.size()) + ", " +
          std::to_string(rejected) + " rejected" +
          (rejected ? ": " + Ranges(Numbers(frames, &Frame::rejected)) : ""));
  if (run.hygiene) {
    out << Row("hygiene",
               "static " + FormatFrameRanges(Numbers(frames, &Frame::still)) +
                   "; transit " +
                   FormatFrameRanges(Numbers(frames, &Frame::transit)) +
                   " (motion gate " + Fixed(run.hygiene->gate_mm, 3) + " mm)");
  }
  out << Row("residual",
             std::string(estimate.residual == PivotResidual::kMarkerDistance
                             ? "marker"
                             : "tip-post") +
                 " RMS " + Fixed(pivot.rms_mm, 4) + " mm, max " +
                 Fixed(pivot.max_mm, 4) + " mm; noise sigma " +
                 Fixed(estimate.noise_sigma_mm, 4) + " mm");
  out << Row("rotation",
             "spread " + Fixed(pivot.rotation_spread_deg, 1) +
                 "&deg;; translation spread " +
                 Fixed(MaxTranslationDistanceMm(estimate.poses), 1) + " mm");
  if (estimate.robust.used) {
    out << Row("loss", Escape(LossTypeToString(estimate.robust.loss.type)) +
                           ", scale " +
                           Fixed(estimate.robust.loss.scale_mm, 4) + " mm");
  }
  if (run.spin) {
    out << Row("spin", "shaft axis " + Triple(run.spin->shaft_axis) +
                           " (tool frame) from " + Escape(run.spin->source));
  }
  out << "</table>\n";

  out << "<h2>What to do next</h2>\n";
  if (advice.empty()) {
    out << "<p>Nothing: no frame was rejected or rested, every tool axis "
           "turned, and the 95% radii of tip and post are below "
        << Fixed(kAdviseRadiusMm, 0) << " mm.</p>\n";
  } else {
    out << "<ul>\n";
    for (const std::string& item : advice) out << "<li>" << item << "</li>\n";
    out << "</ul>\n";
  }

  out << "<h2>Residual per frame</h2>\n" << ResidualPlot(run, frames, by_ids);
  out << "<p class=\"caption\">Each frame's residual over the recording; "
         "rejected frames ringed in red"
      << (estimate.robust.used ? ", the dashed line the robust loss's scale"
                               : "")
      << (run.hygiene ? ""
                      : "; static and transit frames are judged on "
                        "pose-model estimates only")
      << ".</p>\n";

  out << "<h2>Rotation coverage</h2>\n"
      << CoveragePlot(run, frames, axes, shaft_note);
  out << "<p class=\"caption\">Left: the direction from the tool's origin to "
         "the tip in the tracker frame, one dot per used frame, projected "
         "about the mean direction (rings: angle from it). Right: the range "
         "of the rotation vectors log(R<sub>0</sub><sup>T</sup>R<sub>k</sub>) "
         "about each axis of the first used frame's tool frame.</p>\n";

  out << "<h2>95% regions of tip and post</h2>\n";
  out << RegionPlot("tip", tip) << RegionPlot("post", post);
  out << "<p class=\"caption\">The tip in the tool frame, the post in the "
         "tracker frame; the headline uncertainty"
      << (estimate.honest.valid
              ? " (total: within the recording plus the tracker's error field)"
              : "")
      << ".</p>\n";

  if (!recording.notes.empty()) {
    out << "<h2>Notes</h2>\n<ul>\n";
    for (const std::string& note : recording.notes) {
      out << "<li>" << Escape(note) << "</li>\n";
    }
    out << "</ul>\n";
  }
  out << "<p class=\"caption\">Written by ciscal; lengths in mm, angles in "
         "degrees.</p>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace ciscal
