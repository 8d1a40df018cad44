#include "smbc/sim/tick_log.hpp"

namespace smbc::sim {

const std::vector<std::string>& tick_log_columns() {
  static const std::vector<std::string> columns{"t",        "robot", "x",   "y",     "yaw",       "v",
                                                "omega",    "v_R",   "v_L", "v_ref", "phi_ref",   "dphi_oa",
                                                "dphi_dtg", "A",     "B",   "f_obs", "min_range", "clearance"};
  return columns;
}

void write_tick_header(std::ostream& o, std::span<const std::string> extra) {
  const auto& columns = tick_log_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) o << (i > 0 ? "," : "") << columns[i];
  for (const auto& c : extra) o << ',' << c;
  o << '\n';
}

void write_tick_row(std::ostream& o, const TickRecord& r, std::span<const std::string> extra) {
  const std::streamsize precision = o.precision(kTickLogPrecision);
  const auto& tr = r.trace;
  o << r.t << ',' << r.robot << ',' << r.pose.x << ',' << r.pose.y << ',' << r.pose.yaw << ',' << r.velocity.v << ','
    << r.velocity.omega << ',' << r.command.right << ',' << r.command.left << ',' << tr.v_ref << ',' << tr.phi_ref
    << ',' << tr.dphi_oa << ',' << tr.dphi_dtg << ',' << tr.a << ',' << tr.b << ',' << tr.f_obs << ',' << tr.min_range
    << ',' << r.clearance;
  for (const auto& c : extra) o << ',' << c;
  o << '\n';
  o.precision(precision);
}

}  // namespace smbc::sim
