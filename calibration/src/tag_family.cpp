#include "smbc/calibration/tag_family.hpp"

#include <apriltag.h>
#include <tag16h5.h>
#include <tag25h9.h>
#include <tag36h11.h>
#include <tagCircle21h7.h>
#include <tagCircle49h12.h>
#include <tagCustom48h12.h>
#include <tagStandard41h12.h>
#include <tagStandard52h13.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace smbc::calibration {

namespace {

struct FamilyFns {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

const FamilyFns kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
};

const FamilyFns& find(const std::string& family) {
  for (const auto& f : kFamilies)
    if (family == f.name) return f;
  std::string known;
  for (const auto& f : kFamilies) known += std::string(known.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument("unknown tag family '" + family + "' (known: " + known + ")");
}

}  // namespace

AprilTagFamilyPtr open_apriltag_family(const std::string& family) {
  const FamilyFns& f = find(family);
  return AprilTagFamilyPtr(f.create(), f.destroy);
}

const std::vector<std::string>& tag_families() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kFamilies) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

int tag_family_size(const std::string& family) { return static_cast<int>(open_apriltag_family(family)->ncodes); }

TagImage tag_image(const std::string& family, int id) {
  AprilTagFamilyPtr fam = open_apriltag_family(family);
  if (id < 0 || id >= static_cast<int>(fam->ncodes))
    throw std::invalid_argument("tag id " + std::to_string(id) + " is not in " + family + " (ids 0.." +
                                std::to_string(fam->ncodes - 1) + ")");
  image_u8_t* img = apriltag_to_image(fam.get(), id);
  TagImage t;
  t.family = family;
  t.id = id;
  t.total_width = fam->total_width;
  t.width_at_border = fam->width_at_border;
  t.cells.resize(static_cast<std::size_t>(img->width * img->height));
  for (int r = 0; r < img->height; ++r)
    for (int c = 0; c < img->width; ++c) t.cells[static_cast<std::size_t>(r * img->width + c)] = img->buf[r * img->stride + c];
  image_u8_destroy(img);
  return t;
}

std::array<Eigen::Vector3d, 4> tag_corners(const Eigen::Vector2d& centre, double up_yaw, double size, double z) {
  const Eigen::Vector2d up(std::cos(up_yaw), std::sin(up_yaw));
  const Eigen::Vector2d right(std::sin(up_yaw), -std::cos(up_yaw));
  const double h = size / 2.0;
  auto at = [&](double r, double u) {
    const Eigen::Vector2d p = centre + h * (r * right + u * up);
    return Eigen::Vector3d(p.x(), p.y(), z);
  };
  return {at(-1, -1), at(1, -1), at(1, 1), at(-1, 1)};
}

}  // namespace smbc::calibration
