#include "smbc/vision/pipeline_config.hpp"

#include <array>

#include "smbc/core/format.hpp"
#include "smbc/core/yaml_reader.hpp"

namespace smbc::vision {

namespace {

std::array<double, 3> read_triple(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsSequence() || n.size() != 3) core::fail_key(file, key, "must be a list of three numbers [H, S, V]");
  return {core::as_number(n[0], file, key + "[0]"), core::as_number(n[1], file, key + "[1]"),
          core::as_number(n[2], file, key + "[2]")};
}

void read_classes(const YAML::Node& list, const std::string& key, const std::string& file, ObstacleParams& o) {
  if (!list.IsSequence() || list.size() == 0) core::fail_key(file, key, "must be a non-empty list");
  o.classes.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    core::MapReader r(list[i], core::index_key(key, i), file);
    ColourClass c;
    c.name = r.string("name", c.name);
    c.height = r.positive("height", c.height);
    if (YAML::Node n = r.optional_node("hsv_min")) c.hsv_min = read_triple(n, file, r.key_path("hsv_min"));
    if (YAML::Node n = r.optional_node("hsv_max")) c.hsv_max = read_triple(n, file, r.key_path("hsv_max"));
    r.done();
    o.classes.push_back(c);
  }
}

}  // namespace

void read_pipeline_params(const YAML::Node& node, const std::string& key, const std::string& file,
                          PipelineParams& p) {
  core::MapReader top(node, key, file);
  p.latency = top.non_negative("latency", p.latency);
  p.walls = top.boolean("walls", p.walls);
  p.scan_margin = top.non_negative("scan_margin", p.scan_margin);
  if (YAML::Node n = top.optional_node("tags")) {
    core::MapReader r(n, top.key_path("tags"), file);
    p.detector.family = r.string("family", p.detector.family);
    p.detector.quad_decimate = r.positive("quad_decimate", p.detector.quad_decimate);
    p.tags.max_hamming = r.integer("max_hamming", p.tags.max_hamming);
    p.detector.max_hamming = p.tags.max_hamming;  // libapriltag corrects as many bits as are accepted
    p.tags.min_decision_margin = r.non_negative("min_decision_margin", p.tags.min_decision_margin);
    p.tags.max_edge_rms = r.positive("max_edge_rms", p.tags.max_edge_rms);
    p.refine.enabled = r.boolean("refine", p.refine.enabled);
    p.refine.max_iterations = r.integer("refine_iterations", p.refine.max_iterations);
    p.refine.max_shift = r.positive("refine_max_shift", p.refine.max_shift);
    r.done();
  }
  if (YAML::Node n = top.optional_node("roi")) {
    core::MapReader r(n, top.key_path("roi"), file);
    p.roi.enabled = r.boolean("enabled", p.roi.enabled);
    p.roi.full_frame_every = r.integer("full_frame_every", p.roi.full_frame_every);
    p.roi.lost_search_every = r.integer("lost_search_every", p.roi.lost_search_every);
    p.roi.margin = r.non_negative("margin", p.roi.margin);
    p.roi.pad_px = r.integer("pad_px", p.roi.pad_px);
    p.roi.quad_decimate = r.positive("quad_decimate", p.roi.quad_decimate);
    p.roi.upsample = r.integer("upsample", p.roi.upsample);
    r.done();
  }
  if (YAML::Node n = top.optional_node("tracker")) {
    core::MapReader r(n, top.key_path("tracker"), file);
    auto& t = p.tracker;
    t.sigma_xy = r.positive("sigma_xy", t.sigma_xy);
    t.sigma_yaw = r.positive("sigma_yaw", t.sigma_yaw);
    t.process_v = r.non_negative("process_v", t.process_v);
    t.process_omega = r.non_negative("process_omega", t.process_omega);
    t.gate_chi2 = r.positive("gate_chi2", t.gate_chi2);
    t.reinit_after = r.integer("reinit_after", t.reinit_after);
    t.lost_after = r.positive("lost_after", t.lost_after);
    r.done();
  }
  if (YAML::Node n = top.optional_node("obstacles")) {
    core::MapReader r(n, top.key_path("obstacles"), file);
    p.obstacles.open_px = r.integer("open_px", p.obstacles.open_px);
    p.obstacles.close_px = r.integer("close_px", p.obstacles.close_px);
    p.obstacles.min_area_px = r.non_negative("min_area_px", p.obstacles.min_area_px);
    if (YAML::Node c = r.optional_node("classes")) read_classes(c, r.key_path("classes"), file, p.obstacles);
    r.done();
  }
  if (YAML::Node n = top.optional_node("grid")) {
    core::MapReader r(n, top.key_path("grid"), file);
    p.grid.resolution = r.positive("resolution", p.grid.resolution);
    r.done();
  }
  top.done();
  try {
    validate(p);
    // The detector's own checks (family, decimation) run when it is made.
    calibration::TagDetector{p.detector};
  } catch (const core::InputError& e) {
    // The detector names its fields "detector.*"; this file has them under "tags".
    const std::string field = e.key().rfind("detector.", 0) == 0 ? "tags." + e.key().substr(9) : e.key();
    throw e.located(file, key + "." + field);
  }
}

YAML::Node colour_classes_yaml(const std::vector<ColourClass>& classes) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const ColourClass& c : classes) {
    YAML::Node n;
    n["name"] = c.name;
    n["height"] = core::format_exact(c.height);
    for (const auto& [key, v] : {std::pair{"hsv_min", c.hsv_min}, std::pair{"hsv_max", c.hsv_max}}) {
      YAML::Node t(YAML::NodeType::Sequence);
      for (double x : v) t.push_back(core::format_exact(x));
      t.SetStyle(YAML::EmitterStyle::Flow);
      n[key] = t;
    }
    n.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(n);
  }
  return list;
}

}  // namespace smbc::vision
