// The `vision:` map of a configuration file (a scenario for `smbc sim --camera`; robots.yaml for
// `smbc run`) onto the pipeline's parameters: the only place that reads them from a file. Every
// key is optional and keeps the struct's default (units as in the structs):
//   vision:
//     latency: 0.03                 # s, frame capture to command at the robot
//     walls: true                   # the grid's edge is a wall
//     scan_margin: 0.01             # m, scans' hits reach the controller this much shorter
//     tags: {family: tag36h11, quad_decimate: 2, max_hamming: 1, min_decision_margin: 20,
//            max_edge_rms: 0.01, refine: true, refine_iterations: 2, refine_max_shift: 0.5}
//     roi: {enabled: true, full_frame_every: 30, lost_search_every: 10, margin: 0.02, pad_px: 2,
//           quad_decimate: 1, upsample: 2}
//     tracker: {sigma_xy: 0.001, sigma_yaw: 0.006, process_v: 0.05, process_omega: 0.3,
//               gate_chi2: 16.27, reinit_after: 3, lost_after: 0.5}
//     obstacles: {open_px: 1, close_px: 2, min_area_px: 30,
//                 classes: [{name: red, height: 0.15, hsv_min: [170, 100, 50], hsv_max: [10, 255, 255]}]}
//     grid: {resolution: 0.01}
// The grid's extent is the arena's (the caller's). Unknown keys and bad values are refused with
// the file and the key ("FILE: key 'vision.tags.max_hamming': must be 0, 1 or 2, got 3").
#pragma once

#include <string>
#include <yaml-cpp/yaml.h>

#include "smbc/vision/pipeline.hpp"

namespace smbc::vision {

// Reads `node` (the map found under `key` in `file`) over `params`, then validates the result.
void read_pipeline_params(const YAML::Node& node, const std::string& key, const std::string& file,
                          PipelineParams& params);

// Colour classes as vision.obstacles.classes holds them (what `smbc synth` writes into robots.yaml).
YAML::Node colour_classes_yaml(const std::vector<ColourClass>& classes);

}  // namespace smbc::vision
