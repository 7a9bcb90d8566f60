#pragma once
// The columns of test_point that hold an analysis::TestPoint, named once: the
// set-point (alpha_deg, beta_deg, omega_b_2v, de_deg, da_deg, dr_deg) and what was
// measured at it (cx, cy, cz, c_roll, c_pitch, c_yaw, c_lift, c_drag and the
// uncertainties u_cx … u_c_yaw, all NULL when not measured). Every query that
// selects, inserts or updates a point uses these lists and readers.
#include <string>
#include <string_view>

#include "analysis/aircraft/aircraft.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

// "alpha_deg, …, u_c_yaw" (20 columns), each name after `prefix` ("p." for a join).
std::string test_point_columns(std::string_view prefix = "");
// "cx = ?, …, u_c_yaw = ?": the 14 measured columns, for an UPDATE.
std::string measured_assignments();

// Reads the 20 columns in test_point_columns' order, from the row's next column on.
void read_test_point(Row& row, analysis::TestPoint& p);
// Bind the 20 (or the 14 measured) from parameter `first` on; return the next free one.
int bind_test_point(Statement& st, int first, const analysis::TestPoint& p);
int bind_measured(Statement& st, int first, const analysis::TestPoint& p);

}  // namespace rotary::store
