#include "server/api/buildup_export.hpp"

#include <algorithm>
#include <boost/json/serialize.hpp>

#include "acquisition/reduction.hpp"
#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/text/number_text.hpp"
#include "server/api/json_codec.hpp"
#include "server/json/json_text.hpp"
#include "server/runs/run_json.hpp"

namespace rotary::api {
namespace {

constexpr std::size_t piece_bytes = 64 * 1024;

const char* const csv_columns =
    "de_deg,da_deg,dr_deg,alpha_deg,beta_deg,omega_b_2v,config,components,repeats,flags,"
    "CX,CY,CZ,Cl,Cm,Cn,CL,CD,u_CX,u_CY,u_CZ,u_Cl,u_Cm,u_Cn,"
    "adds,base_config,dCX,dCY,dCZ,dCl,dCm,dCn,dCL,dCD,u_dCX,u_dCY,u_dCZ,u_dCl,u_dCm,u_dCn\n";

std::string joined(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += sep;
    s += x;
  }
  return s;
}

void append_numbers(std::string& out, std::initializer_list<double> values) {
  for (double v : values) {
    out += ',';
    analysis::append_shortest(out, v);
  }
}

void append_uncertainty(std::string& out, const std::optional<std::array<double, analysis::coefficient_count>>& u) {
  for (std::size_t k = 0; k < analysis::coefficient_count; ++k) {
    out += ',';
    if (u) analysis::append_shortest(out, (*u)[k]);
  }
}

analysis::TestPoint as_point(const analysis::BodyCoefficients& c, const analysis::LiftDrag& ld,
                             const std::optional<std::array<double, analysis::coefficient_count>>& u) {
  analysis::TestPoint p;
  p.coefficients = c;
  p.lift_drag = ld;
  p.uncertainty = u;
  return p;
}

const store::BuildupCondition::Member* member_of(const store::BuildupCondition& c, store::Id id) {
  for (const auto& m : c.members) {
    if (m.configuration_id == id) return &m;
  }
  return nullptr;
}

}  // namespace

BuildupExport::BuildupExport(BuildupExportSetup setup, std::unique_ptr<store::BuildupCursor> cursor)
    : setup_(std::move(setup)), cursor_(std::move(cursor)) {
  for (const auto& p : setup_.participants) {
    Plan plan;
    for (store::Id id : p.configuration_ids) {
      const auto it = std::find_if(setup_.configurations.begin(), setup_.configurations.end(),
                                   [id](const store::ConfigurationRecord& c) { return c.id == id; });
      if (it != setup_.configurations.end()) plan.members.push_back({it->id, it->name, it->components});
    }
    plan.links = analysis::buildup_links(plan.members);
    plan.order = analysis::buildup_order(plan.members);
    plans_.emplace(p.controls, std::move(plan));
  }
}

bool BuildupExport::next(std::string& out) {
  if (ended_) return false;
  if (!begun_) {
    write_begin(out);
    begun_ = true;
  }
  const std::size_t limit = out.size() + piece_bytes;
  while (out.size() < limit) {
    if (!cursor_->next(condition_)) {
      write_end(out);
      ended_ = true;
      return false;
    }
    const auto plan = plans_.find(condition_.controls);
    // Common to all compared there: every participant measured this condition.
    const bool common = plan != plans_.end() && std::all_of(plan->second.members.begin(), plan->second.members.end(),
                                                            [this](const analysis::BuildupMember& m) {
                                                              return member_of(condition_, m.id) != nullptr;
                                                            });
    if (!common) {
      ++left_out_;
      continue;
    }
    write_condition(condition_, plan->second, out);
    ++exported_;
  }
  return true;
}

void BuildupExport::write_begin(std::string& out) const {
  const auto& a = setup_.aircraft;
  if (setup_.format == ExportFormat::csv) {
    out += "# component build-up of aircraft " + a.name + " (id " + std::to_string(a.id) +
           "), exported by rotaryd; body axes about the MRC\n"
           "# at the conditions common to the configurations compared at each control setting; alpha and beta "
           "matched to 0.01 deg, omega_b_2v to 0.0001; d* = config - base_config, u = standard uncertainty (1 sigma)\n";
    for (const auto& [controls, plan] : plans_) {
      out += "# de " + analysis::format_shortest(controls.de_deg) + " da " +
             analysis::format_shortest(controls.da_deg) + " dr " + analysis::format_shortest(controls.dr_deg) + ":";
      for (std::size_t i : plan.order) {
        out += " " + plan.members[i].name;
        if (plan.links[i].base) out += " (" + plan.members[*plan.links[i].base].name + " + " + plan.links[i].adds + ")";
        out += ";";
      }
      out += "\n";
    }
    out += csv_columns;
    return;
  }
  boost::json::array configs;
  for (const auto& c : setup_.configurations) configs.push_back(to_json(c));
  boost::json::array settings;
  for (const auto& [controls, plan] : plans_) {
    boost::json::array members;
    for (std::size_t i : plan.order) {
      boost::json::object m{{"configuration_id", plan.members[i].id}, {"name", plan.members[i].name}};
      if (plan.links[i].base) {
        m["base_configuration_id"] = plan.members[*plan.links[i].base].id;
        m["adds"] = plan.links[i].adds;
      } else {
        m["base_configuration_id"] = nullptr;
        m["adds"] = nullptr;
      }
      members.push_back(std::move(m));
    }
    settings.push_back({{"controls", json::to_json(controls)}, {"configurations", std::move(members)}});
  }
  const boost::json::object matching{{"alpha_beta_step_deg", 1.0 / store::alpha_beta_steps_per_deg},
                                     {"omega_b_2v_step", 1.0 / store::omega_steps_per_unit}};
  out += "{\"aircraft\":" + json::to_json_text(to_json(a)) + ",\"matching\":" + json::to_json_text(matching) +
         ",\"configurations\":" + json::to_json_text(configs) +
         ",\"control_settings\":" + json::to_json_text(settings) + ",\"conditions\":[";
}

void BuildupExport::write_condition(const store::BuildupCondition& c, const Plan& plan, std::string& out) {
  // Combined once per member: the increments read the bases' combined points.
  std::vector<analysis::CombinedPoint> combined(plan.members.size());
  std::vector<const store::BuildupCondition::Member*> measured(plan.members.size());
  for (std::size_t i = 0; i < plan.members.size(); ++i) {
    measured[i] = member_of(c, plan.members[i].id);
    combined[i] = analysis::combine_repeats(measured[i]->points);
  }
  const bool csv = setup_.format == ExportFormat::csv;
  boost::json::array rows;
  for (std::size_t i : plan.order) {
    const auto& m = plan.members[i];
    const auto& link = plan.links[i];
    const auto& cp = combined[i];
    std::optional<analysis::ComponentIncrement> inc;
    if (link.base) inc = analysis::increment_over(cp, combined[*link.base]);
    if (csv) {
      out.append(analysis::format_shortest(c.controls.de_deg));
      append_numbers(out, {c.controls.da_deg, c.controls.dr_deg, c.alpha_deg, c.beta_deg, c.omega_b_2v});
      out += ',';
      analysis::append_csv_field(out, m.name);
      out += ',' + joined(m.components, ' ') + ',' + std::to_string(cp.repeats) + ',';
      std::string flags = acquisition::flag_names(measured[i]->flags);
      std::replace(flags.begin(), flags.end(), ',', ' ');
      out += flags;
      const auto& k = cp.coefficients;
      append_numbers(out, {k.cx, k.cy, k.cz, k.cl, k.cm, k.cn, cp.lift_drag.c_lift, cp.lift_drag.c_drag});
      append_uncertainty(out, cp.uncertainty);
      out += ',' + link.adds + ',';
      if (link.base) analysis::append_csv_field(out, plan.members[*link.base].name);
      if (inc) {
        const auto& d = inc->coefficients;
        append_numbers(out, {d.cx, d.cy, d.cz, d.cl, d.cm, d.cn, inc->lift_drag.c_lift, inc->lift_drag.c_drag});
        append_uncertainty(out, inc->uncertainty);
      } else {
        out += ",,,,,,,,,,,,,,";
      }
      out += '\n';
      continue;
    }
    boost::json::object o{{"configuration_id", m.id},
                          {"name", m.name},
                          {"repeats", cp.repeats},
                          {"flags", runs::flag_list(measured[i]->flags)}};
    runs::add_coefficients(o, as_point(cp.coefficients, cp.lift_drag, cp.uncertainty));
    if (inc) {
      boost::json::object d;
      runs::add_coefficients(d, as_point(inc->coefficients, inc->lift_drag, inc->uncertainty));
      o["adds"] = link.adds;
      o["base_configuration_id"] = plan.members[*link.base].id;
      o["increment"] = std::move(d);
    } else {
      o["adds"] = nullptr;
      o["base_configuration_id"] = nullptr;
      o["increment"] = nullptr;
    }
    rows.push_back(std::move(o));
  }
  if (csv) return;
  const boost::json::object cond{{"controls", json::to_json(c.controls)},
                                 {"alpha_deg", c.alpha_deg},
                                 {"beta_deg", c.beta_deg},
                                 {"omega_b_2v", c.omega_b_2v},
                                 {"configurations", std::move(rows)}};
  if (exported_ > 0) out += ',';
  out += json::to_json_text(cond);
}

void BuildupExport::write_end(std::string& out) const {
  if (setup_.format == ExportFormat::csv) {
    out += "# " + std::to_string(exported_) + " conditions exported; " + std::to_string(left_out_) +
           " left out, not measured on every configuration compared at their control setting\n";
    return;
  }
  out += "],\"conditions_exported\":" + std::to_string(exported_) +
         ",\"conditions_left_out\":" + std::to_string(left_out_) + "}";
}

}  // namespace rotary::api
