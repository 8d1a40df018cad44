// log.csv's header and rows come from one place: as many fields in a row as in the header, in the
// columns' order, at 9 significant digits.
#include "smbc/sim/tick_log.hpp"

#include <gtest/gtest.h>

#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace smbc::sim;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TickRecord record() {
  TickRecord r;
  r.t = 1.5;
  r.robot = 2;
  r.pose = {0.123456789012, -2.0, 3.0};
  r.velocity = {0.25, -0.5};
  r.command = {0.3, 0.2};
  r.trace.v_ref = 0.3;
  r.trace.phi_ref = 0.1;
  r.trace.dphi_oa = -0.2;
  r.trace.dphi_dtg = 0.05;
  r.trace.a = 0.75;
  r.trace.b = 0.25;
  r.trace.f_obs = 4.0;
  r.trace.min_range = std::numeric_limits<double>::infinity();  // no ray hit
  r.clearance = 0.07;
  return r;
}

}  // namespace

TEST(TickLog, HeaderIsTheColumns) {
  std::ostringstream o;
  write_tick_header(o);
  EXPECT_EQ(o.str(), "t,robot,x,y,yaw,v,omega,v_R,v_L,v_ref,phi_ref,dphi_oa,dphi_dtg,A,B,f_obs,min_range,clearance\n");
  EXPECT_EQ(tick_log_columns().size(), 18u);
}

TEST(TickLog, RowHasAsManyFieldsAsTheHeader) {
  std::ostringstream h, r;
  write_tick_header(h);
  write_tick_row(r, record());
  std::string header = h.str(), row = r.str();
  ASSERT_EQ(row.back(), '\n');
  ASSERT_EQ(row.find('\n'), row.size() - 1);  // one line
  header.pop_back();
  row.pop_back();
  EXPECT_EQ(split(row).size(), split(header).size());
  EXPECT_EQ(split(row).size(), tick_log_columns().size());
}

TEST(TickLog, RowIsInTheColumnsOrder) {
  std::ostringstream o;
  write_tick_row(o, record());
  // x = 0.123456789012 at 9 significant digits is 0.123456789; an empty range reads inf.
  EXPECT_EQ(o.str(), "1.5,2,0.123456789,-2,3,0.25,-0.5,0.3,0.2,0.3,0.1,-0.2,0.05,0.75,0.25,4,inf,0.07\n");
}

TEST(TickLog, RowSetsItsPrecisionAndRestoresTheStreams) {
  std::ostringstream o;
  o << std::setprecision(3);
  write_tick_row(o, record());
  EXPECT_NE(o.str().find("0.123456789"), std::string::npos) << o.str();
  EXPECT_EQ(o.precision(), 3);
}
