// log.csv of `smbc sim`: one row per tick per robot. The header and the row are written here and
// only here, so that a column cannot be added to one and not the other. Numbers are written with
// 9 significant digits (1 nm at 1 m: a pose survives the round trip through the log far below
// the plant's own accuracy); an empty range reads "inf".
#pragma once

#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "smbc/sim/simulation.hpp"

namespace smbc::sim {

// Significant digits of every number in a row.
inline constexpr int kTickLogPrecision = 9;

// The column names, in order: t, robot, x, y, yaw, v, omega, v_R, v_L, v_ref, phi_ref, dphi_oa,
// dphi_dtg, A, B, f_obs, min_range, clearance (SI units, radians; README.md, "Use").
const std::vector<std::string>& tick_log_columns();

// The header row: the column names joined by commas, then `extra` (columns a caller adds after
// them, such as the camera's estimate), and a newline.
void write_tick_header(std::ostream& o, std::span<const std::string> extra = {});

// One record as a row in the columns' order, then the extra cells, and a newline. The stream's
// precision is set for the row and restored after it.
void write_tick_row(std::ostream& o, const TickRecord& r, std::span<const std::string> extra = {});

}  // namespace smbc::sim
