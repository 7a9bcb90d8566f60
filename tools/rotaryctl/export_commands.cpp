// rotaryctl export: a dataset's coefficient table, or an aircraft's component
// build-up, streamed to a file (written beside it, renamed when complete) with a
// progress line on stderr.
#include <unistd.h>

#include <boost/json.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "tools/rotaryctl/cli.hpp"

namespace json = boost::json;

namespace rotary::ctl {
namespace {

// Counts the stored points the export has covered so far, for a progress line
// against the total: a build-up row stands for its `repeats` points (CSV column or
// JSON member), a dataset row for one (CSV line or JSON "seq" member).
class PointCounter {
 public:
  PointCounter(bool csv, bool buildup) : csv_(csv), key_(buildup ? "\"repeats\":" : "\"seq\":"), weighted_(buildup) {}
  void feed(std::string_view piece) {
    pending_.append(piece);
    if (csv_) {
      std::size_t start = 0;
      for (std::size_t nl; (nl = pending_.find('\n', start)) != std::string::npos; start = nl + 1) {
        line(std::string_view(pending_).substr(start, nl - start));
      }
      pending_.erase(0, start);
      return;
    }
    std::size_t pos = 0;
    for (std::size_t at; (at = pending_.find(key_, pos)) != std::string::npos;) {
      const char* first = pending_.data() + at + key_.size();
      std::int64_t n = 0;
      const auto res = std::from_chars(first, pending_.data() + pending_.size(), n);
      if (res.ptr == pending_.data() + pending_.size()) break;  // the number goes on in the next piece
      points_ += weighted_ ? n : 1;
      pos = static_cast<std::size_t>(res.ptr - pending_.data());
    }
    // Everything before `pos` is counted; of the rest keep what may hold a key cut in
    // two by the end of this piece (a key with its number is under 64 bytes).
    const std::size_t tail_start = pending_.size() > 64 ? pending_.size() - 64 : 0;
    pending_.erase(0, std::max(pos, tail_start));
  }
  [[nodiscard]] std::int64_t points() const { return points_; }

 private:
  void line(std::string_view l) {
    if (l.empty() || l.front() == '#') return;
    std::vector<std::string_view> fields;
    for (std::size_t start = 0;;) {
      const auto comma = l.find(',', start);
      fields.push_back(l.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (!header_seen_) {
      header_seen_ = true;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "repeats") column_ = static_cast<int>(i);
      }
      return;
    }
    if (!weighted_ || column_ < 0) {
      ++points_;
      return;
    }
    if (static_cast<std::size_t>(column_) >= fields.size()) return;
    const auto f = fields[static_cast<std::size_t>(column_)];
    std::int64_t n = 0;
    std::from_chars(f.data(), f.data() + f.size(), n);
    points_ += n;
  }

  bool csv_;
  std::string key_;
  bool weighted_;
  std::string pending_;
  bool header_seen_ = false;
  int column_ = -1;
  std::int64_t points_ = 0;
};

struct Download {
  std::string target;
  std::optional<std::string> out;  // stdout when absent
  bool csv = true;
  std::int64_t total_points = 0;  // for the progress line; 0: unknown
  std::string what;
  std::string end_marker;  // what the last bytes of a whole export hold ("": not checked)
  bool buildup = false;
};

void show_progress(const Download& d, const PointCounter& c, std::size_t bytes, bool final) {
  std::fprintf(stderr, "\r%s: %lld", d.what.c_str(), static_cast<long long>(c.points()));
  if (d.total_points > 0) {
    std::fprintf(stderr, " of %lld points (%3.0f %%)", static_cast<long long>(d.total_points),
                 100.0 * static_cast<double>(c.points()) / static_cast<double>(d.total_points));
  } else {
    std::fprintf(stderr, " points");
  }
  std::fprintf(stderr, ", %.1f MB%s", static_cast<double>(bytes) / 1e6, final ? "\n" : "");
}

int download(Session& s, const Download& d) {
  const std::filesystem::path final_path = d.out.value_or("");
  const std::filesystem::path part = d.out ? final_path.string() + ".part" : "";
  std::ofstream file;
  if (d.out) {
    file.open(part, std::ios::binary | std::ios::trunc);
    if (!file) throw CliError(exit_usage, "cannot write " + part.string());
  }
  std::ostream& out = d.out ? static_cast<std::ostream&>(file) : std::cout;
  PointCounter counter(d.csv, d.buildup);
  std::size_t bytes = 0;
  std::string error_body;  // a problem instead of the export
  std::string tail;        // the last bytes, to see that the export ended as it should
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last = std::chrono::steady_clock::now();
  int status = 0;
  s.http().stream(
      d.target,
      [&](std::string_view piece) {
        if (status != 200) {
          error_body.append(piece);
          return error_body.size() < 64 * 1024;
        }
        out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
        bytes += piece.size();
        counter.feed(piece);
        tail.append(piece);
        if (tail.size() > 512) tail.erase(0, tail.size() - 512);
        const auto now = std::chrono::steady_clock::now();
        if (tty && now - last > std::chrono::milliseconds(200)) {
          show_progress(d, counter, bytes, false);
          last = now;
        }
        return static_cast<bool>(out);
      },
      [&](int code) { status = code; });
  if (status != 200) {
    if (d.out) std::filesystem::remove(part);
    client::HttpResponse r;
    r.status = status;
    r.body = error_body;
    throw api_error(r);
  }
  out.flush();
  if (!out) throw CliError(exit_usage, "cannot write " + (d.out ? part.string() : std::string("stdout")));
  if (tail.find(d.end_marker) == std::string::npos) {
    if (d.out) std::filesystem::remove(part);
    throw CliError(exit_connection, d.what + ": the server stopped before the end of the export");
  }
  if (d.out) {
    file.close();
    std::filesystem::rename(part, final_path);
  }
  show_progress(d, counter, bytes, true);
  if (d.out) std::cerr << "wrote " << bytes << " bytes to " << final_path.string() << "\n";
  return 0;
}

struct BuildupSelection {
  std::optional<std::string> de, da, dr, configurations;
};

// The stored points the build-up export will read: those of the datasets it selects.
std::int64_t points_selected(Session& s, const std::string& aircraft, const BuildupSelection& sel) {
  std::set<std::int64_t> configs;
  if (sel.configurations) {
    std::string_view rest = *sel.configurations;
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      configs.insert(std::atoll(std::string(rest.substr(0, comma)).c_str()));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  const auto matches = [](const json::value& v, const std::optional<std::string>& want) {
    return !want || std::abs(v.to_number<double>() - std::atof(want->c_str())) < 1e-9;
  };
  std::int64_t total = 0;
  const auto v = s.call("GET", "/api/v1/datasets?aircraft=" + url_encode(aircraft));
  for (const auto& d : v.at("datasets").as_array()) {
    const auto& c = d.at("controls");
    if (!configs.empty() && configs.count(d.at("configuration_id").to_number<std::int64_t>()) == 0) continue;
    if (!matches(c.at("de_deg"), sel.de) || !matches(c.at("da_deg"), sel.da) || !matches(c.at("dr_deg"), sel.dr)) {
      continue;
    }
    total += d.at("points").to_number<std::int64_t>();
  }
  return total;
}

}  // namespace

int export_cmd(Session& s, Args& a) {
  // Flags first: their values would otherwise pass for the positional.
  Download d;
  const std::string format = a.take_flag("--format").value_or("csv");
  if (format != "csv" && format != "json") throw CliError(exit_usage, "--format is csv or json");
  d.csv = format == "csv";
  d.out = a.take_flag("-o");
  const auto dataset = a.take_flag("--dataset");
  const auto aircraft = a.take_flag("--aircraft");
  BuildupSelection sel;
  sel.de = a.take_flag("--de");
  sel.da = a.take_flag("--da");
  sel.dr = a.take_flag("--dr");
  sel.configurations = a.take_flag("--configurations");
  std::string filter;
  if (sel.de) filter += "&de_deg=" + url_encode(*sel.de);
  if (sel.da) filter += "&da_deg=" + url_encode(*sel.da);
  if (sel.dr) filter += "&dr_deg=" + url_encode(*sel.dr);
  if (sel.configurations) filter += "&configurations=" + url_encode(*sel.configurations);
  const std::string what = a.take_optional_positional().value_or("dataset");
  a.finish();
  if (what == "dataset") {
    if (!dataset) throw CliError(exit_usage, "export dataset needs --dataset ID");
    if (aircraft || !filter.empty())
      throw CliError(exit_usage, "--aircraft, --de/--da/--dr and --configurations are for export buildup");
    d.target = "/api/v1/datasets/" + url_encode(*dataset) + "/points?format=" + format;
    d.what = "dataset " + *dataset;
    d.end_marker = d.csv ? "# end of dataset " : "]}";
    d.total_points = s.call("GET", "/api/v1/datasets/" + url_encode(*dataset)).at("points").to_number<std::int64_t>();
    return download(s, d);
  }
  if (what != "buildup") throw CliError(exit_usage, "export dataset --dataset ID | export buildup --aircraft ID");
  if (!aircraft) throw CliError(exit_usage, "export buildup needs --aircraft ID");
  d.target = "/api/v1/aircraft/" + url_encode(*aircraft) + "/buildup?format=" + format + filter;
  d.what = "build-up of aircraft " + *aircraft;
  d.end_marker = d.csv ? " conditions exported; " : "\"conditions_left_out\":";
  d.buildup = true;
  d.total_points = points_selected(s, *aircraft, sel);
  return download(s, d);
}

}  // namespace rotary::ctl
