#pragma once
// Timestamps written as SQLite writes them (strftime('%Y-%m-%dT%H:%M:%fZ')), so that
// the daemon's own and the database's compare as text.
#include <chrono>
#include <string>

namespace rotary::runs {

std::string iso_utc_ms(std::chrono::system_clock::time_point t);

}  // namespace rotary::runs
