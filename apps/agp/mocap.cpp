// agp mocap: motion capture import, constraint detection and segmentation (thesis 3.3).
//   agp mocap segment FILE --out segments.json      segments and attractors of a demonstration
//   agp mocap calibrate --stationary A --rotation B --translation C --out params.json
//   agp mocap plot FILE --out plot.svg               linear/angular speed with the segments
//   agp mocap frames FILE --out poses.csv            a joint's pose stream as CSV
// FILE is a BVH file (.bvh) or a CSV pose stream (t,x,y,z,qw,qx,qy,qz; anything else).

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "agp/core/error.hpp"
#include "agp/io/bvh.hpp"
#include "agp/io/mocap_json.hpp"
#include "agp/io/pose_csv.hpp"
#include "agp/mocap/calibration.hpp"
#include "agp/mocap/plot.hpp"
#include "agp/mocap/segmentation.hpp"
#include "commands.hpp"

namespace agp::cli {

namespace {

struct ClipOptions {
  std::string joint = "rHand";
  std::string relative_to;
  double scale = 0.01;
  bool drop_first_frame = false;
  bool z_up = false;
};

bool is_bvh(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".bvh";
}

// "A:B" (inclusive), "A:" (to the end) or empty (all frames).
Clip select_frames(const Clip& clip, const std::string& range, const std::string& option) {
  if (range.empty()) return clip;
  const std::size_t colon = range.find(':');
  AGP_DEMAND(colon != std::string::npos,
             option << " must be START:END (frames, inclusive), got '" << range << "'");
  const auto parse = [&](std::string_view s, long long fallback) {
    if (s.empty()) return fallback;
    long long v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    AGP_DEMAND(r.ec == std::errc() && r.ptr == s.data() + s.size() && v >= 0,
               option << ": '" << s << "' is not a frame number");
    return v;
  };
  const std::string_view text(range);
  const long long a = parse(text.substr(0, colon), 0);
  const long long b = parse(text.substr(colon + 1), static_cast<long long>(clip.size()) - 1);
  AGP_DEMAND(a <= b && b < static_cast<long long>(clip.size()),
             option << " " << range << " is not inside the clip's frames 0.." << clip.size() - 1);
  return clip.slice(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
}

Clip load_clip(const std::string& path, const ClipOptions& o, const std::string& range = {},
               const std::string& range_option = "--frames") {
  Clip clip;
  if (is_bvh(path)) {
    BvhOptions b;
    b.unit_scale = o.scale;
    b.drop_first_frame = o.drop_first_frame;
    b.z_up = o.z_up;
    clip = bvh_clip(load_bvh(path, b), o.joint, o.relative_to);
  } else {
    AGP_DEMAND(o.relative_to.empty(),
               "--relative-to needs a BVH file; '" << path << "' is a pose stream");
    clip = load_pose_csv(path);
    if (o.drop_first_frame) clip = clip.slice(1, clip.size() - 1);
  }
  clip = select_frames(clip, range, range_option);
  AGP_DEMAND(clip.size() >= 2, path << ": " << clip.size() << " frames, need at least 2");
  return clip;
}

void add_clip_options(CLI::App* sub, ClipOptions& o) {
  sub->add_option("--joint", o.joint,
                  "BVH joint used as the end effector (default rHand, the CMU right wrist)");
  sub->add_option("--relative-to", o.relative_to,
                  "express the joint's pose relative to this BVH joint");
  sub->add_option("--scale", o.scale,
                  "metres per BVH unit (default 0.01: centimetres, as in the CMU files)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--drop-first-frame", o.drop_first_frame,
                "drop frame 0 (the CMU reference T-pose)");
  sub->add_flag("--z-up", o.z_up, "re-express the BVH world (Y up) with Z up");
}

MocapParams params_or_default(const std::string& path) {
  return path.empty() ? MocapParams{} : load_mocap_params(path);
}

void print_segments(const Segmentation& s) {
  std::printf("%d frames at %.4g fps, %zu segments, %zu attractors\n", s.frames, s.fps,
              s.segments.size(), s.attractors.size());
  std::printf("%8s %8s %10s %10s  %s\n", "start", "end", "start_s", "end_s", "constraint");
  for (const Segment& g : s.segments) {
    const MotionConstraint& c = g.constraint;
    std::printf("%8d %8d %10.3f %10.3f  %s%s%s\n", g.start, g.end, g.start / s.fps, g.end / s.fps,
                std::string(to_string(c.type)).c_str(), c.along_line ? ", along a line" : "",
                c.about_axis ? ", about an axis" : "");
  }
}

}  // namespace

void add_mocap_command(CLI::App& app, Runner& run) {
  auto* mocap = app.add_subcommand(
      "mocap", "motion capture: import, constraint detection, segmentation (thesis 3.3)");
  mocap->require_subcommand(1);

  // ------------------------------------------------------------------ segment
  {
    struct Opts {
      std::string file, params, out, plot, frames;
      ClipOptions clip;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = mocap->add_subcommand(
        "segment", "segment a demonstration into constrained motions with attractors");
    sub->add_option("file", o->file, "BVH file or CSV pose stream")->required();
    add_clip_options(sub, o->clip);
    sub->add_option("--params", o->params,
                    "parameters from 'agp mocap calibrate' (default: CMU subject 62's)");
    sub->add_option("--frames", o->frames, "only frames START:END (inclusive)");
    sub->add_option("--out", o->out, "segments JSON to write")->required();
    sub->add_option("--plot", o->plot, "also write the speed plot (SVG)");
    sub->callback([o, &run] {
      run = [o]() -> int {
        const MocapParams params = params_or_default(o->params);
        const Clip clip = load_clip(o->file, o->clip, o->frames);
        const Segmentation s = segment_clip(clip, params);
        write_text_file(o->out, segmentation_to_json(s, clip, params));
        if (!o->plot.empty()) write_text_file(o->plot, speed_plot_svg(clip, &s, params));
        print_segments(s);
        return 0;
      };
    });
  }

  // ------------------------------------------------------------------ calibrate
  {
    struct Opts {
      std::string stationary, rotation, translation, out;
      std::string stationary_frames, rotation_frames, translation_frames;
      std::string rule = "mad";
      std::string base;
      double h = 5.0;
      double margin = 1.0;
      double min_buffer_s = 0.05;
      ClipOptions clip;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = mocap->add_subcommand("calibrate",
                                      "compute [S_th, R_th, T_th, R_lf, T_lf, R_bu, T_bu] from "
                                      "three template motions (thesis 3.3.3)");
    sub->add_option("--stationary", o->stationary, "template m1: the hand held still")->required();
    sub->add_option("--rotation", o->rotation,
                    "template m2: rotation about an axis without translation")
        ->required();
    sub->add_option("--translation", o->translation,
                    "template m3: translation along a line without rotation")
        ->required();
    sub->add_option("--stationary-frames", o->stationary_frames,
                    "frames START:END of the stationary template");
    sub->add_option("--rotation-frames", o->rotation_frames,
                    "frames START:END of the rotation template");
    sub->add_option("--translation-frames", o->translation_frames,
                    "frames START:END of the translation template");
    add_clip_options(sub, o->clip);
    sub->add_option("--h", o->h, "heuristic weight h of the outlier rule (default 5)");
    sub->add_option("--rule", o->rule,
                    "outlier rule: 'mad' (median absolute deviation, default) or 'thesis'")
        ->check(CLI::IsMember({"mad", "thesis"}));
    sub->add_option("--margin", o->margin,
                    "thresholds = margin x largest inlier (default 1, the thesis)");
    sub->add_option("--min-buffer", o->min_buffer_s, "shortest buffer, seconds (default 0.05)");
    sub->add_option("--base", o->base,
                    "parameter file whose other settings (length scale, interval, ...) to keep");
    sub->add_option("--out", o->out, "parameter JSON to write")->required();
    sub->callback([o, &run] {
      run = [o]() -> int {
        CalibrationSettings s;
        s.rule = o->rule == "thesis" ? OutlierRule::kThesis : OutlierRule::kMedianAbsoluteDeviation;
        s.heuristic_weight = o->h;
        s.margin = o->margin;
        s.min_buffer_s = o->min_buffer_s;
        s.base = params_or_default(o->base);
        const Clip m1 =
            load_clip(o->stationary, o->clip, o->stationary_frames, "--stationary-frames");
        const Clip m2 = load_clip(o->rotation, o->clip, o->rotation_frames, "--rotation-frames");
        const Clip m3 =
            load_clip(o->translation, o->clip, o->translation_frames, "--translation-frames");
        const Calibration cal = calibrate(m1, m2, m3, s);
        write_text_file(o->out, mocap_params_to_json(cal.params, &cal));
        const MocapParams& p = cal.params;
        std::printf(
            "S_th %.6g  R_th %.6g  T_th %.6g  R_lf %.6g  T_lf %.6g  R_bu %d  T_bu %d  (S_bu %d)\n",
            p.stationary_threshold, p.rotational_threshold, p.translational_threshold,
            p.rotation_line_fit, p.translation_line_fit, p.rotation_buffer, p.translation_buffer,
            p.stationary_buffer);
        for (const TemplateReport& r : cal.reports) {
          std::printf(
              "  %-11s %-31s %5d values, median %.4g, max %.4g, kept max %.4g, %d outliers "
              "(longest run %d)\n",
              r.name.c_str(), r.quantity.c_str(), r.values, r.result.median, r.result.max_value,
              r.result.max_inlier, r.result.outliers, r.result.longest_run);
        }
        return 0;
      };
    });
  }

  // ------------------------------------------------------------------ plot
  {
    struct Opts {
      std::string file, params, segments, out, frames, title;
      bool no_segments = false;
      int width = 1400, height = 700;
      ClipOptions clip;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = mocap->add_subcommand(
        "plot", "SVG of linear and angular speed over time with the segments coloured by type");
    sub->add_option("file", o->file, "BVH file or CSV pose stream")->required();
    add_clip_options(sub, o->clip);
    sub->add_option("--params", o->params, "parameters (default: CMU subject 62's)");
    sub->add_option("--segments", o->segments,
                    "draw this segmentation (from 'agp mocap segment') instead of computing one");
    sub->add_flag("--no-segments", o->no_segments, "speeds only");
    sub->add_option("--frames", o->frames, "only frames START:END (inclusive)");
    sub->add_option("--width", o->width, "pixels");
    sub->add_option("--height", o->height, "pixels");
    sub->add_option("--title", o->title, "plot title");
    sub->add_option("--out", o->out, "SVG to write")->required();
    sub->callback([o, &run] {
      run = [o]() -> int {
        const MocapParams params = params_or_default(o->params);
        const Clip clip = load_clip(o->file, o->clip, o->frames);
        PlotSettings ps;
        ps.width = o->width;
        ps.height = o->height;
        ps.title = o->title;
        Segmentation s;
        const Segmentation* shown = nullptr;
        if (!o->segments.empty()) {
          s = load_segmentation(o->segments);
          AGP_DEMAND(
              s.frames == static_cast<int>(clip.size()),
              o->segments << " has " << s.frames << " frames but the clip has " << clip.size());
          shown = &s;
        } else if (!o->no_segments) {
          s = segment_clip(clip, params);
          shown = &s;
        }
        write_text_file(o->out, speed_plot_svg(clip, shown, params, ps));
        return 0;
      };
    });
  }

  // ------------------------------------------------------------------ frames
  {
    struct Opts {
      std::string file, out, frames;
      ClipOptions clip;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = mocap->add_subcommand(
        "frames", "write a joint's pose stream as CSV (t,x,y,z,qw,qx,qy,qz; metres)");
    sub->add_option("file", o->file, "BVH file or CSV pose stream")->required();
    add_clip_options(sub, o->clip);
    sub->add_option("--frames", o->frames, "only frames START:END (inclusive)");
    sub->add_option("--out", o->out, "CSV to write")->required();
    sub->callback([o, &run] {
      run = [o]() -> int {
        const Clip clip = load_clip(o->file, o->clip, o->frames);
        save_pose_csv(o->out, clip);
        std::printf("%zu frames at %.4g fps\n", clip.size(), clip.fps);
        return 0;
      };
    });
  }
}

}  // namespace agp::cli
