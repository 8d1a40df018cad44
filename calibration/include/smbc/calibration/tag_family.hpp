// AprilTag families as libapriltag defines them: the layout of one tag's cells, for drawing
// tags (the renderer, printable tags, tag-grid boards). The tag's size, as libapriltag's pose
// estimation and every printed label use it, is the edge of the square at width_at_border cells:
// for tag36h11 the black border (8 of its 10 cells; the outermost ring is white).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct apriltag_family;  // libapriltag's

namespace smbc::calibration {

struct TagImage {
  std::string family;
  int id = 0;
  int total_width = 0;      // cells per side of the whole pattern
  int width_at_border = 0;  // cells per side of the square whose edge is the tag's size
  std::vector<std::uint8_t> cells;  // total_width^2, row-major from the top row; 0 black, 255 white

  std::uint8_t at(int row, int col) const { return cells[static_cast<std::size_t>(row * total_width + col)]; }
};

// The families libapriltag 3.3 ships.
const std::vector<std::string>& tag_families();

// Throws std::invalid_argument for an unknown family ("unknown tag family 'x' (known: ...)") or an
// id outside [0, number of codes).
TagImage tag_image(const std::string& family, int id);

// Number of codes in a family; throws like tag_image.
int tag_family_size(const std::string& family);

// The corners of a tag lying flat at height z (m), centred at `centre`, its top row facing the
// floor direction `up_yaw` (rad), `size` the edge at width_at_border: in libapriltag's order, the
// pattern's bottom-left, bottom-right, top-right, top-left (counter-clockwise seen from above).
std::array<Eigen::Vector3d, 4> tag_corners(const Eigen::Vector2d& centre, double up_yaw, double size, double z);

// libapriltag's family object (for the detector), freed by the family's own destroy function.
using AprilTagFamilyPtr = std::unique_ptr<apriltag_family, void (*)(apriltag_family*)>;
AprilTagFamilyPtr open_apriltag_family(const std::string& family);  // throws like tag_image

}  // namespace smbc::calibration
